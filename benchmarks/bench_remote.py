"""Remote components on loopback (issue 13 §2): round trip per step and the Section 3.4 hover served vs in-process.

Measured in one run, the servers in processes of their own on 127.0.0.1:

* transport_floor: a 36-byte request (a DO_STEP with one input) and a 32-byte reply between a ZeroMQ REQ socket
  and a ROUTER process that echoes without decoding: what any remote step costs before the protocol and the FMU;
* kernel_alone: the AttitudeController served by `orchestrator serve`, stepped through the master's step kernel
  by a RemoteInstance in a bare loop (15 inputs that change every step, tau[1..3] back): p50/p99/max round trip
  (send to reply) and the microseconds per step the loop takes, against the same FMU in-process;
* hover: the Section 3.4 hover (reference, outer loop, inner loop and plant at 1 ms) with the inner loop
  `remote:` against `fmu:`, interleaved, best of the repeats: wall time, real-time factor, the added cost per
  step, the round trip the run measured (summary.json's figures) and whether the two recordings are the same
  bits (they must be: the benchmark exits 1 otherwise).

Run: python benchmarks/bench_remote.py [--stop 10] [--repeats 3] [--steps 5000] [--json out.json]
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks.bench_native_twin import H, INPUTS, input_rows  # noqa: E402
from benchmarks.report import check_step_kernel, emit, seconds_per_step  # noqa: E402
from orchestrator.fmi.build import builtin_fmu_path  # noqa: E402
from orchestrator.fmi.fmu import FmuInstance, RealPort, StepKernel, load_model  # noqa: E402
from orchestrator.fmi.remote import RemoteEndpoint, RemoteInstance, RoundTripStats, fetch_model  # noqa: E402
from orchestrator.scenario.schema import load_scenario  # noqa: E402
from orchestrator.engine.simulation import simulate  # noqa: E402
from orchestrator.scenario.system import resolve  # noqa: E402

SCENARIO = HERE.parent / "scenarios" / "chapter3" / "section_3_4_hover.yaml"

ECHO = """
import sys, zmq
ctx = zmq.Context(); s = ctx.socket(zmq.ROUTER); port = s.bind_to_random_port("tcp://127.0.0.1")
print(port, flush=True)
reply = bytes(32)
while True:
    frames = s.recv_multipart()
    if frames[-1] == b"stop":
        break
    s.send_multipart(frames[:-1] + [reply])
"""


def start(args: list[str], pattern: str) -> tuple[subprocess.Popen, str]:
    """A server process and the address it prints on its first line."""
    env = {**os.environ, "PYTHONPATH": str(HERE.parent) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            env=env)
    line = proc.stdout.readline()
    m = re.search(pattern, line)
    if m is None:
        proc.kill()
        proc.wait()
        proc.stdout.close()
        raise RuntimeError(f"the server did not start: {line!r}")
    return proc, m.group(1)


def stop(proc: subprocess.Popen) -> None:
    """End a server started by ``start``: SIGTERM, SIGKILL if it has not ended within 10 s; its pipe closed."""
    proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    proc.stdout.close()


def stats_report(stats: RoundTripStats) -> dict:
    r = stats.report()
    return {"steps": r["steps"], **{f"{k}_us": round(r[f"{k}_s"] * 1e6, 1) for k in ("p50", "p99", "max", "mean")}}


def bench_transport(address: str, steps: int) -> dict:
    import zmq

    ctx = zmq.Context()
    sock = ctx.socket(zmq.REQ)
    sock.connect(address)
    message = bytes(36)
    stats = RoundTripStats()
    for i in range(steps + 200):
        t0 = time.perf_counter()
        sock.send(message)
        sock.recv()
        if i >= 200:  # after the connection has settled
            stats.add(time.perf_counter() - t0)
    sock.send(b"stop")
    sock.close(linger=0)
    ctx.term()
    return stats_report(stats)


def bench_kernel(inst, model, steps: int) -> float:
    """Seconds per step of ``inst`` (AttitudeController, local or remote) stepped through the step kernel."""
    inst.setup_experiment(0.0, 1e9)
    inst.enter_initialization_mode()
    inst.exit_initialization_mode()
    vr_in = [model.variables[f"{n}[{i}]"].vr for n in INPUTS for i in (1, 2, 3)]
    vr_out = RealPort([model.variables[f"tau[{i}]"].vr for i in (1, 2, 3)])
    inst.read(vr_out)  # as the master does after initialization: a remote instance declares its outputs here
    ring = input_rows()
    kernel = StepKernel(inst, RealPort(vr_in), vr_out, H, ring, np.zeros(15), np.arange(15), np.arange(15, 18),
                        np.zeros(15), np.zeros(15, bool))
    return seconds_per_step(kernel, inst, steps, H)


def hover_file(folder: Path, stop: float, address: str | None) -> Path:
    raw = yaml.safe_load(SCENARIO.read_text())
    raw["stop_time"] = stop
    if address is not None:
        del raw["components"]["inner"]["fmu"]
        raw["components"]["inner"]["remote"] = address
    path = folder / f"hover_{'remote' if address else 'local'}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def run_hover(path: Path):
    """(wall time of the master's run, the recorded rows, base steps, the master), in this process."""
    system = resolve(load_scenario(path))
    t0 = time.perf_counter()
    master, recorder, outcome = simulate(system)
    wall = time.perf_counter() - t0
    if outcome.status != "completed":
        raise RuntimeError(f"{path.name}: {outcome.status}: {outcome.reason}")
    return wall, recorder.data[:recorder.count].copy(), system.n_steps, master


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=10.0, help="hover length [s] (default 10)")
    p.add_argument("--repeats", type=int, default=3, help="hover runs of each kind (default 3)")
    p.add_argument("--steps", type=int, default=5000, help="round trips of the transport and kernel loops")
    p.add_argument("--json", type=Path)
    args = p.parse_args()
    kernel_info = check_step_kernel("bench_remote.py")
    echo, echo_port = start(["-c", ECHO], r"^(\d+)")
    server, address = start(["-m", "orchestrator.cli", "serve", "AttitudeController", "--bind", "127.0.0.1:0"],
                            r" at (tcp://\S+)")
    try:
        transport = bench_transport(f"tcp://127.0.0.1:{echo_port}", args.steps)
        endpoint = RemoteEndpoint(address)
        remote_model = fetch_model(endpoint)
        local_model = load_model(builtin_fmu_path("AttitudeController"))
        for steps in (500, args.steps):  # a warm-up, then the measured loop
            local = FmuInstance(local_model, "inner")
            try:
                local_step = bench_kernel(local, local_model, steps)
            finally:
                local.close()
        remote = RemoteInstance(remote_model, "inner", endpoint)
        try:
            remote_step = bench_kernel(remote, remote_model, args.steps)
        finally:
            remote.close()
        walls: dict[str, list[float]] = {"in_process": [], "remote": []}
        rows: dict[str, np.ndarray] = {}
        hover_rtt = None
        with tempfile.TemporaryDirectory() as tmp:
            paths = {"in_process": hover_file(Path(tmp), args.stop, None),
                     "remote": hover_file(Path(tmp), args.stop, address)}
            for _ in range(args.repeats):
                for kind, path in paths.items():
                    wall, rows[kind], n_steps, master = run_hover(path)
                    walls[kind].append(wall)
                    if kind == "remote":
                        stats = master.instances["inner"].stats
                        if hover_rtt is None or stats.percentile(50) < hover_rtt.percentile(50):
                            hover_rtt = stats
    finally:
        for proc in (server, echo):
            stop(proc)
    same = rows["in_process"].tobytes() == rows["remote"].tobytes()
    best = {k: min(v) for k, v in walls.items()}
    report = {
        "transport_floor": transport,
        "kernel_alone": {
            "steps": args.steps, "us_per_step": {"in_process": round(local_step * 1e6, 2),
                                                 "remote": round(remote_step * 1e6, 2)},
            "round_trip": stats_report(remote.stats)},
        "hover_section_3_4": {
            "stop_time_s": args.stop, "base_step_s": H, "steps": n_steps, "repeats": args.repeats,
            "wall_s": {k: round(v, 3) for k, v in best.items()},
            "real_time_factor": {k: round(args.stop / v, 2) for k, v in best.items()},
            "remote_over_in_process": round(best["remote"] / best["in_process"], 2),
            "added_us_per_step": round((best["remote"] - best["in_process"]) / n_steps * 1e6, 1),
            "round_trip": stats_report(hover_rtt),
            "results_bit_identical": same},
        "step_kernel": kernel_info,
    }
    if not same:
        print("bench_remote.py: the served and the in-process hover differ", file=sys.stderr)
    emit(report, args.json)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
