"""Fly the hover with two outer-loop gains k1 and draw both runs into one set of figures.

    python examples/02_compare_gains.py [FOLDER]        (default: results/examples/02_compare_gains)

QCS_EXAMPLE_STOP_TIME=S flies S seconds instead of 20.
"""
import os
import sys
from pathlib import Path

import numpy as np

import orchestrator
from orchestrator.analysis.plots import plot_overlays

HOVER = Path(__file__).resolve().parent.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/examples/02_compare_gains")
common = {"stop_time": float(os.environ["QCS_EXAMPLE_STOP_TIME"])} if "QCS_EXAMPLE_STOP_TIME" in os.environ else {}

folders, labels = [], []
for k1 in (0.9, 0.5):  # the thesis' Table 3.3 gain, and a softer one
    folder = out / f"k1_{k1}"
    result = orchestrator.run(HOVER, set={**common, "outer.k1": [k1, k1, k1]}, out=folder, force=True)
    # the distance to the hover point half-way through shows which loop is faster (the end values are both ~0)
    error = np.linalg.norm([result[f"plant.p[{i}]"] - result[f"ref.p_d[{i}]"] for i in (1, 2, 3)], axis=0)
    half = len(error) // 2
    print(f"k1 = {k1}: {result.outcome.status}, error at t = {result.time[half]:.2f} s: {error[half]:.4g} m")
    folders.append(folder)
    labels.append(f"k1 = {k1}")

# overlays need the runs' folders, not the in-memory results: they read what `orchestrator run` wrote
figures = plot_overlays(folders, out / "overlay", labels=labels, only=["positions", "tracking_error"])
print("overlay figures:", ", ".join(str(f) for f in figures))
