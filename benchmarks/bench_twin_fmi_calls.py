"""Nanoseconds per fmi2SetReal / fmi2DoStep / fmi2GetReal of the native twins OuterLoopC and QuadrotorPlantC (the
master's per-step calls with native FMUs), the sources of a baseline git revision against the working tree, in
one run: both binaries compiled as the FMU build compiles them, timed by the bare C driver
bench_twin_fmi_calls.c (no Python in the loop) in interleaved rounds, the best of each kept. Both must end on the
same outputs, bit for bit, before anything is reported.

Run: python benchmarks/bench_twin_fmi_calls.py [--baseline main] [--calls 20000] [--repeats 5] [--rounds 3]
     [--json out.json]
(--baseline: a revision whose fmus/native holds the sources to compare with, e.g. the commit before a change.)
"""
from __future__ import annotations

import argparse
import io
import subprocess
import sys
import tarfile
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from benchmarks.report import emit  # noqa: E402

DRIVER = HERE / "bench_twin_fmi_calls.c"
#: twin folder -> (its consecutive input value references, first and count; its Real outputs; input values)
TWINS = {
    "outer_loop": ((50, 26), (76, 10), []),  # every input 0: the hover at the origin
    "quadrotor_plant": ((32, 4), (52, 19), [1.6 * 9.8]),  # T = m g, tau = 0: hovering
}
_LIBRARY_ONLY = ("-shared", "-fPIC", "-fvisibility=hidden")


def sources_at(revision: str, target: Path) -> Path:
    """fmus/native of `revision` (git archive) under target; the folder that holds the twins."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", revision, "fmus/native"],
                             capture_output=True, check=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(target, filter="data")
    return target / "fmus" / "native"


def compile_twin(native: Path, name: str, library: Path) -> None:
    """The twin's .so from native/<name>, with the FMU build's compiler, flags and headers."""
    from orchestrator.fmi import build

    sources = sorted((native / name).glob("*.c"))
    problem = build._compile_shared_library(sources, library, build.NATIVE_DEFINES + build.NATIVE_LIBRARIES,
                                            include=(native / "common",))
    if problem:
        raise RuntimeError(f"compiling {native / name} failed: {problem}")


def compile_driver(target: Path) -> None:
    import fmpy

    from orchestrator.fmi import build

    flags = [f for f in build.C_FLAGS if f not in _LIBRARY_ONLY]
    cmd = [*build._compiler(), *flags, "-Wall", "-Wextra", "-Werror", "-I", str(Path(fmpy.__file__).parent / "c-code"),
           str(DRIVER), "-o", str(target), "-ldl"]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120)


def run_driver(driver: Path, library: Path, guid: str, name: str, calls: int, repeats: int) -> dict:
    (first_in, n_in), (first_out, n_out), values = TWINS[name]
    proc = subprocess.run([str(driver), str(library), guid, str(calls), str(repeats), "0.001", str(first_in),
                           str(n_in), str(first_out), str(n_out), *map(repr, values)],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"{driver.name} on {library}: {proc.stderr}")
    result = {}
    for line in proc.stdout.splitlines():
        key, *rest = line.split()
        result[key] = rest if key == "outputs" else float(rest[0])
    return result


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--baseline", default="main", help="the git revision to compare with (default main)")
    p.add_argument("--calls", type=int, default=20000, help="calls per timed loop")
    p.add_argument("--repeats", type=int, default=5, help="timed loops per driver run (the best is kept)")
    p.add_argument("--rounds", type=int, default=3, help="interleaved driver runs per binary")
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    report = {"baseline": args.baseline, "calls": args.calls, "repeats": args.repeats, "rounds": args.rounds,
              "twins": {}}
    with tempfile.TemporaryDirectory(prefix="qcs_bench_twin_calls_") as tmp:
        tmp = Path(tmp)
        trees = {"before": sources_at(args.baseline, tmp / "before"), "after": ROOT / "fmus" / "native"}
        driver = tmp / "driver"
        compile_driver(driver)
        for name in TWINS:
            guid = ET.parse(trees["after"] / name / "modelDescription.xml").getroot().get("guid")
            libraries = {}
            for version, native in trees.items():
                libraries[version] = tmp / f"{name}_{version}.so"
                compile_twin(native, name, libraries[version])
            best: dict[str, dict] = {version: {} for version in trees}
            outputs = {}
            for _ in range(args.rounds):
                for version in trees:
                    result = run_driver(driver, libraries[version], guid, name, args.calls, args.repeats)
                    outputs[version] = result.pop("outputs")
                    for key, ns in result.items():
                        best[version][key] = min(ns, best[version].get(key, ns))
            if outputs["before"] != outputs["after"]:
                raise SystemExit(f"{name}: the outputs differ between {args.baseline} and the working tree")
            report["twins"][name] = {
                "ns_per_call": best,
                "after_over_before": {key: round(best["after"][key] / best["before"][key], 3)
                                      for key in best["after"]},
            }
    return emit(report, args.json)


if __name__ == "__main__":
    raise SystemExit(main())
