"""Read a results folder (timeseries.csv and summary.json) with nothing but the standard library.

    python examples/05_read_results.py [RESULTS_FOLDER]     (default: results/examples/01_hover, from 01_run_scenario.py)

The folder format is what other tools read, so this needs no orchestrator import.
"""
import csv
import json
import sys
from pathlib import Path

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/examples/01_hover")
summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
outcome = summary["outcome"]
print(f"{summary['scenario']['name']}: {outcome['status']} at t = {outcome['time_s']} s, "
      f"wall {summary['wall_time_s']:.3f} s, scenario sha256 {summary['scenario']['sha256'][:12]}")

with open(folder / "timeseries.csv", newline="", encoding="utf-8") as handle:
    rows = list(csv.DictReader(handle))
# values are written with 17 significant digits, so float() gives back the simulated numbers bit for bit
last = rows[-1]
p = [float(last[f"plant.p[{i}]"]) for i in (1, 2, 3)]
print(f"{len(rows)} rows of {len(rows[0])} columns; at t = {float(last['time']):g} s p = {p} m")
