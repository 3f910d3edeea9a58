"""CPU seconds of the test suite, per file and per test phase: what the suite's budget (issue 19) counts.

pytest's --durations gives wall time, which on a shared machine says more about the neighbours than the tests.
This measures CPU time instead: the process's own (user + system, every thread) and that of the child processes
it waited for (servers, campaign workers, compilers), per setup, call and teardown of every test, in every
pytest-xdist worker. Reported, never asserted.

    python benchmarks/suite_cpu.py -m "not slow" -n 2          # any pytest arguments; prints the table
    python benchmarks/suite_cpu.py --top 60 -m "slow and not exhaustive" -n 2

The figures still move with the load: two processes on the hyperthreads of one core each run slower per CPU
second. Compare two versions in the same conditions (one after the other, or interleaved), not against a figure
measured another day.
"""
from __future__ import annotations

import collections
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LOG_DIR = "QCS_SUITE_CPU_DIR"

_records: list[tuple[str, str, float, float, float]] = []


def _cpu() -> tuple[float, float]:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, children.ru_utime + children.ru_stime


def _measured(phase: str):
    @pytest.hookimpl(hookwrapper=True)
    def hook(item, *args, **kwargs):
        (own0, children0), wall0 = _cpu(), time.perf_counter()
        yield
        (own1, children1), wall1 = _cpu(), time.perf_counter()
        _records.append((item.nodeid, phase, own1 - own0, children1 - children0, wall1 - wall0))
    return hook


pytest_runtest_setup = _measured("setup")
pytest_runtest_call = _measured("call")
pytest_runtest_teardown = _measured("teardown")


def pytest_sessionfinish(session):
    folder = os.environ.get(LOG_DIR)
    if folder:
        own, children = _cpu()
        name = os.environ.get("PYTEST_XDIST_WORKER", "main")
        Path(folder, f"{name}.json").write_text(json.dumps(
            {"records": _records, "process_cpu": own + children}))


def report(folder: Path, top: int) -> str:
    records, processes = [], 0.0
    for path in sorted(folder.glob("*.json")):
        data = json.loads(path.read_text())
        records += data["records"]
        processes += data["process_cpu"]  # the controller's too: it collects the tests as well
    per_file, per_phase, tests = collections.defaultdict(float), collections.defaultdict(float), set()
    for nodeid, phase, own, children, _ in records:
        per_file[nodeid.split("::")[0]] += own + children
        per_phase[(phase, nodeid)] += own + children
        tests.add(nodeid)
    lines = [f"{len(tests)} tests; CPU in the tests {sum(per_file.values()):.1f} s; in every pytest process "
             f"(collection, start-up and the children they waited for included) {processes:.1f} s", "", "per file:"]
    lines += [f"{cpu:8.2f} s  {name}" for name, cpu in sorted(per_file.items(), key=lambda x: -x[1])[:top]]
    lines += ["", "per test phase:"]
    lines += [f"{cpu:8.2f} s  {phase:8s} {nodeid}"
              for (phase, nodeid), cpu in sorted(per_phase.items(), key=lambda x: -x[1])[:top]]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    top = 40
    if argv[:1] == ["--top"]:
        top, argv = int(argv[1]), argv[2:]
    with tempfile.TemporaryDirectory(prefix="qcs_suite_cpu_") as folder:
        env = {**os.environ, LOG_DIR: folder,
               "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
        code = subprocess.call([sys.executable, "-m", "pytest", "-p", "benchmarks.suite_cpu", "-q", *argv],
                               cwd=ROOT, env=env)
        print(report(Path(folder), top))
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
