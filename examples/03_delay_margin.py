"""Run the delay-margin campaign of the lossy Vicon hover from Python and read its margin.

    python examples/03_delay_margin.py [FOLDER]     (default: results/examples/03_delay_margin)

Seven 20 s flights, 11 to 14 s on 2 cores. Running it again with the same folder resumes: nothing stored runs again.
"""
import sys
from pathlib import Path

from orchestrator.campaign.engine import run_campaign

CAMPAIGN = Path(__file__).resolve().parent / "hover_lossy_vicon_margin.yaml"

# the workers are spawned processes that import this file again: the campaign must only start in the parent
if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/examples/03_delay_margin")
    outcome = run_campaign(CAMPAIGN, out=out, progress=False)
    (row,) = outcome.rows  # one variation: the campaign has no grid
    print(f"status {row['status']}, margin {row['margin_s']} s, bracket {row['bracket_lo_s']} .. "
          f"{row['bracket_hi_s']} s, {row['runs']} runs")
    # margins.md is the report a person reads; runs.csv holds every flight's verdict
    print(f"report: {out / 'report' / 'margins.md'}")
    sys.exit(outcome.exit_code)
