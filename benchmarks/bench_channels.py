"""Channel models and events cost nothing where they are not used (issue 14): constant-delay runs against the
master as it was before them, and what a link costs where it is used.

Measured in one run, interleaved (baseline, current, current with links), best of ``--repeats``:

* baseline: the Section 5.4 hover (scenarios/chapter5/section_5_4_hover_delay_025.yaml: constant 25 ms delays on
  the Vicon links) with the orchestrator of ``--baseline`` (default: the commit before channel models landed),
  checked out into a temporary git worktree;
* current: the same scenario with this checkout's orchestrator; both use the same FMU files (built once from
  this checkout and named by path), so only the master differs;
* links: the same scenario with the two Vicon connections as constant channels (`channel: {delay: 0.025}`),
  which step the Python link runner every base step: bit for bit the same recording, and the cost per base step
  of the two links.

Each run is a fresh Python process (``orchestrator.run`` in memory) and the time is its summary's wall_time_s
(the stepping, not the import). The recordings of the three are compared bit for bit before anything is
reported.

Run: python benchmarks/bench_channels.py [--stop 10] [--repeats 5] [--baseline REV] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from benchmarks.report import check_step_kernel, emit  # noqa: E402
from orchestrator.fmi.build import builtin_fmu_path  # noqa: E402

SCENARIO = ROOT / "scenarios" / "chapter5" / "section_5_4_hover_delay_025.yaml"
#: the commit before "Channel models on connections" (2b33324)
DEFAULT_BASELINE = "2b33324^"

_CHILD = """
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import orchestrator
try:
    from orchestrator.fmi import fmu
except ImportError:
    from orchestrator import fmu  # a baseline from before the subpackages (orchestrator/fmu.py)
r = orchestrator.run(sys.argv[2])
assert r.outcome.status == "completed", r.outcome.reason
np.save(sys.argv[3], r.rows)
print(json.dumps({"wall": r.summary["wall_time_s"], "steps": r.outcome.steps,
                  "kernel": fmu.step_kernel_implementation(), "orchestrator": orchestrator.__file__}))
"""


def scenario_files(tmp: Path, stop: float) -> tuple[Path, Path]:
    raw = yaml.safe_load(SCENARIO.read_text())
    raw["stop_time"] = stop
    for comp in raw["components"].values():
        comp["fmu"] = str(builtin_fmu_path(comp["fmu"]))  # the same FMU files for every master
    plain = tmp / "plain.yaml"
    plain.write_text(yaml.safe_dump(raw))
    for conn in raw["connections"]:
        if conn.get("delay"):
            conn["channel"] = {"delay": conn.pop("delay")}
    linked = tmp / "links.yaml"
    linked.write_text(yaml.safe_dump(raw))
    return plain, linked


def baseline_tree(rev: str, tmp: Path) -> Path:
    tree = tmp / "baseline"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(tree), rev], check=True)
    kernel = ROOT / "orchestrator" / "fmi" / "_fmi_step.c"
    # the baseline's kernel source where its layout keeps it (before the subpackages: orchestrator/_fmi_step.c)
    theirs = next((p for p in (tree / kernel.relative_to(ROOT), tree / "orchestrator" / kernel.name) if p.is_file()),
                  None)
    same_kernel = theirs is not None and theirs.read_bytes() == kernel.read_bytes()
    built = sorted(kernel.parent.glob("_fmi_step*.so"))
    if not same_kernel or not built:
        raise SystemExit(f"bench_channels: the baseline {rev} has another _fmi_step.c (or this checkout has no "
                         "compiled kernel): build it there by hand and pass that tree's commit")
    shutil.copy(built[0], theirs.parent / built[0].name)
    return tree


def one_run(tree: Path, scenario: Path, out: Path) -> dict:
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(tree), str(scenario), str(out)], capture_output=True,
                          text=True)
    if proc.returncode:
        raise SystemExit(f"bench_channels: a run failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stop", type=float, default=10.0, help="simulated seconds per run (default 10)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--baseline", default=DEFAULT_BASELINE, help="git revision of the baseline orchestrator")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    kernel = check_step_kernel("bench_channels")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        plain, linked = scenario_files(tmp, args.stop)
        tree = baseline_tree(args.baseline, tmp)
        try:
            walls: dict[str, list[float]] = {"baseline": [], "current": [], "links": []}
            kernels = {}
            for i in range(args.repeats):
                for name, where, scenario in (("baseline", tree, plain), ("current", ROOT, plain),
                                              ("links", ROOT, linked)):
                    got = one_run(where, scenario, tmp / f"{name}.npy")
                    walls[name].append(got["wall"])
                    kernels[name] = got["kernel"]
                    steps = got["steps"]
            rows = {name: np.load(tmp / f"{name}.npy") for name in walls}
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=False)
    same = all(np.array_equal(rows["baseline"], rows[n]) for n in ("current", "links"))
    if not same:
        print("bench_channels: the three recordings differ; not reporting timings", file=sys.stderr)
        return 1
    best = {name: min(w) for name, w in walls.items()}
    report = {
        "scenario": str(SCENARIO.relative_to(ROOT)), "stop_time_s": args.stop, "base_steps": steps,
        "baseline": args.baseline, "repeats": args.repeats, "kernels": kernels, "recordings_identical": same,
        "wall_s": {name: {"best": best[name], "all": walls[name]} for name in walls},
        "current_over_baseline": best["current"] / best["baseline"],
        "links_over_plain": best["links"] / best["current"],
        "link_cost_us_per_base_step": (best["links"] - best["current"]) / steps * 1e6 / 2,
        "step_kernel": kernel,
    }
    return emit(report, args.json)


if __name__ == "__main__":
    sys.exit(main())
