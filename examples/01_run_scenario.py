"""Load the Section 3.4 hover, run it and keep its results folder.

    python examples/01_run_scenario.py [RESULTS_FOLDER]        (default: results/examples/01_hover)

QCS_EXAMPLE_STOP_TIME=S flies S seconds instead of the scenario's 20 (the tests use it).
"""
import os
import sys
from pathlib import Path

import numpy as np

import orchestrator

HOVER = Path(__file__).resolve().parent.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/examples/01_hover")
overrides = {"stop_time": float(os.environ["QCS_EXAMPLE_STOP_TIME"])} if "QCS_EXAMPLE_STOP_TIME" in os.environ else {}

try:
    # load() checks the file and the overrides without running anything: a typo fails here, naming file, line and key
    scenario = orchestrator.load(HOVER, set=overrides)
    print(f"{scenario.name}: {scenario.spec.stop_time} s at a {scenario.spec.base_step} s step, "
          f"{len(scenario.spec.components)} components")
    # out= streams the run into the folder as `orchestrator run` does; force=True may replace a folder this tool
    # wrote before, never one holding anything else
    result = orchestrator.run(scenario, out=out, force=True)
except orchestrator.UserError as exc:  # bad input: the CLI's one-paragraph message and exit code, no traceback
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(2)

p = np.array([result[f"plant.p[{i}]"][-1] for i in (1, 2, 3)])
p_d = np.array([result[f"ref.p_d[{i}]"][-1] for i in (1, 2, 3)])
print(f"status {result.outcome.status}, final position {p.round(4).tolist()} m, "
      f"final error {np.linalg.norm(p - p_d):.3g} m")
print(f"results in {result.out_dir}: {sorted(f.name for f in result.out_dir.iterdir())}")
