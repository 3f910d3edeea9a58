"""Plot recorded signals of a run with matplotlib: the height against its reference and the thrust against m g.

    python examples/04_plot_signals.py [PNG_FILE]       (default: results/examples/04_height_thrust.png)

QCS_EXAMPLE_STOP_TIME=S flies S seconds instead of 20.
"""
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: the script runs where there is no display, too
import matplotlib.pyplot as plt

import orchestrator

HOVER = Path(__file__).resolve().parent.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"
png = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/examples/04_height_thrust.png")
overrides = {"stop_time": float(os.environ["QCS_EXAMPLE_STOP_TIME"])} if "QCS_EXAMPLE_STOP_TIME" in os.environ else {}

scenario = orchestrator.load(HOVER, set=overrides)
result = orchestrator.run(scenario)  # in memory: only the figure is written
plant = scenario.raw["components"]["plant"]["parameters"]
mg = plant["mass"] * scenario.raw["components"]["outer"]["parameters"]["g"]

fig, (height, thrust) = plt.subplots(2, 1, sharex=True, figsize=(8, 5), constrained_layout=True)
# p3 points down (north-east-down frame): the height is -p3
height.plot(result.time, -result["ref.p_d[3]"], "-.", label="desired")
height.plot(result.time, -result["plant.p[3]"], label="actual")
height.set_ylabel("height -p3 (m)")
height.legend()
thrust.plot(result.time, result["outer.T"], label="T")
thrust.axhline(mg, color="gray", linestyle=":", label="m g")
thrust.set_ylabel("thrust (N)")
thrust.set_xlabel("time (s)")
thrust.legend()
png.parent.mkdir(parents=True, exist_ok=True)
fig.savefig(png, dpi=100)
print(f"final thrust {result['outer.T'][-1]:.4f} N, m g = {mg:.4f} N; figure {png}")
