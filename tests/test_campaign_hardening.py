"""Campaign hardening (issue 11): per-run timeout, crashing FMUs, local and Dask reports alike for failed runs,
clear errors for bad scheduler addresses and a lost scheduler, TLS, damaged stores and a full disk.

The failing runs come from tests/fmu_sources/misbehaving_fmu.py, put in the loop of the Section 4.2.2 scalar
system between the plant and the feedback (y = u, so the margin stays 1.2 s) and told when and how to misbehave.
"""
import csv
import os
import random
import re
import shutil
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.helpers import scalar_loop_with

SCALAR = ROOT / "scenarios" / "validation" / "scalar_delay_stable.yaml"
MISBEHAVING_SOURCE = ROOT / "tests" / "fmu_sources" / "misbehaving_fmu.py"
#: generous, so that no healthy run of 20 s times out on a loaded machine (the hanging FMUs hang forever)
RUN_TIMEOUT = 20.0


def campaign_cli(*args, timeout=300, env=None):
    return subprocess.run([sys.executable, "-m", "orchestrator.cli.campaign", *map(str, args)], capture_output=True,
                          text=True, env=env or os.environ.copy(), timeout=timeout)


def report_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "report").iterdir())}


def margins(folder: Path) -> dict[str, dict]:
    with open(folder / "report" / "margins.csv", newline="") as f:
        return {row["case"]: row for row in csv.DictReader(f)}


def stored(folder: Path) -> dict[tuple[int, int], tuple]:
    conn = sqlite3.connect(f"file:{folder / 'campaign.sqlite'}?mode=ro", uri=True)
    try:
        return {(v, u): (verdict, status, reason) for v, u, verdict, status, reason in
                conn.execute("SELECT variation, delay_units, verdict, status, reason FROM runs")}
    finally:
        conn.close()


def one_paragraph_error(stderr: str, prefix: str = "orchestrator campaign run: error: ") -> str:
    """The whole of stderr: one line, the tool's own error, no traceback."""
    assert stderr.startswith(prefix), stderr
    assert stderr.count("\n") == 1 and stderr.endswith("\n"), stderr
    assert "Traceback" not in stderr and "Exception" not in stderr
    return stderr


@pytest.fixture(scope="session")
def misbehaving_fmu(fmu_cache):
    from orchestrator.fmi.build import build_fmu

    return build_fmu(MISBEHAVING_SOURCE).path


@pytest.fixture(scope="module")
def loop_scenario(misbehaving_fmu, tmp_path_factory):
    """x' = -x - 2 x(t - D) with the misbehaving FMU between plant and feedback, 20 s."""
    path = tmp_path_factory.mktemp("scenario") / "misbehaving_loop.yaml"
    path.write_text(scalar_loop_with(SCALAR.read_text(), "odd", misbehaving_fmu))
    return path


def write_campaign(folder: Path, scenario: Path, cases: dict[str, dict], run_timeout: float | None = RUN_TIMEOUT,
                   name: str = "campaign.yaml") -> Path:
    lines = "\n".join(f"    - {{name: {case}, set: {{{', '.join(f'odd.{k}: {v}' for k, v in values.items())}}}}}"
                      for case, values in cases.items())
    path = folder / name
    path.write_text(f"""
name: hardening
scenario: {scenario}
set: {{stop_time: 20.0}}
delay: {{links: ["feedback.y[1] -> plant.u[1]"], range: [0.0, 2.0], tolerance: 0.05}}
variations:
  cases:
{lines}
stability: {{signals: ["plant.x[1]"], diverge_above: 100.0, window: 5.0, bound: 1.0}}
""" + (f"run_timeout: {run_timeout}\n" if run_timeout is not None else ""))
    return path


HEALTHY = {"at": -1.0}


# ------------------------------------------------------------------------------------------ per-run timeout
@pytest.mark.slow
def test_hanging_fmus_time_out_and_the_rerun_is_instant(loop_scenario, tmp_path):
    """Three FMUs that hang at t = 3 s (sleeping, spinning in Python, stuck in C holding the GIL) beside a healthy
    variation, on 2 workers: the campaign ends, each hanging run is stored as timeout and stops its search
    (on_error: stop, exit 1), the healthy margin is found; the rerun runs nothing."""
    campaign = write_campaign(tmp_path, loop_scenario, {
        "healthy": HEALTHY, "sleep": {"at": 3.0, "how": "sleep"}, "spin": {"at": 3.0, "how": "spin"},
        "regex": {"at": 3.0, "how": "regex"}})
    out = tmp_path / "out"
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 2, "--no-progress", timeout=300)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "3 variation(s) stopped by a failed run" in res.stderr
    rows = margins(out)
    assert rows["healthy"]["status"] == "found" and abs(float(rows["healthy"]["margin_s"]) - 1.2) <= 0.06
    assert rows["healthy"]["n_timeout"] == "0"
    runs = stored(out)
    for case in ("sleep", "spin", "regex"):
        row = rows[case]
        assert row["status"] == "error" and row["n_timeout"] == "1" and row["runs"] == "1", row
        assert "no result within run_timeout = 20 s" in row["error_text"]
        verdict, status, reason = runs[(int(row["variation"]), 100)]  # the first bisection point, 1.0 s
        assert (verdict, status) == ("timeout", "timeout") and "killed" in reason
        # where it hung: the last stability check (every 0.5 s) before the step that reaches 3 s
        reached = float(re.search(r"\(simulated time reached: t = ([\d.]+) s\)", reason).group(1))
        assert 2.5 <= reached < 3.0, reason
    md = (out / "report" / "margins.md").read_text()
    assert "3 run(s) had no result within run_timeout and were killed" in md
    assert md.count("no result within run_timeout = 20 s") == 3
    runs_csv = (out / "report" / "runs.csv").read_text()
    assert runs_csv.count(",timeout,timeout,") == 3
    before, runs_before = report_files(out), stored(out)
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 2, "--no-progress", timeout=300)
    assert res.returncode == 1, res.stdout + res.stderr
    assert "0 run(s) this time" in res.stdout  # no hang runs again: the rerun waits for none
    assert stored(out) == runs_before and report_files(out) == before


@pytest.mark.slow
def test_a_larger_run_timeout_runs_the_timed_out_runs_again(loop_scenario, tmp_path):
    """In process, on 1 worker: a run that timed out under run_timeout 1 s is run again when the campaign file
    then allows more (and only then)."""
    from orchestrator.campaign.engine import run_campaign

    campaign = write_campaign(tmp_path, loop_scenario, {"sleep": {"at": 3.0, "how": "sleep"}}, run_timeout=1.0)
    out = tmp_path / "out"
    said: list[str] = []
    first = run_campaign(campaign, out=out, workers=1, progress=False, echo=said.append)
    assert first.exit_code == 1 and first.ran == 1
    assert list(stored(out).values())[0][0] == "timeout"
    again = run_campaign(campaign, out=out, workers=1, progress=False, echo=said.append)
    assert again.ran == 0
    campaign.write_text(campaign.read_text().replace("run_timeout: 1.0", "run_timeout: 2.0"))
    said.clear()
    third = run_campaign(campaign, out=out, workers=1, progress=False, echo=said.append)
    assert "1 run(s) that timed out under a smaller run_timeout will run again" in said
    assert third.ran == 1 and third.exit_code == 1
    assert "run_timeout = 2 s" in list(stored(out).values())[0][2]


def test_on_error_unstable_counts_a_timeout_as_unstable():
    from orchestrator.campaign.search import as_search

    assert as_search("timeout") == "error"
    assert as_search("timeout", on_error="unstable") == "unstable"


def test_run_timeout_is_validated_and_defaults_from_the_scenario(loop_scenario, tmp_path, capsys):
    from orchestrator.cli.campaign import main
    from orchestrator.campaign.spec import default_run_timeout, load_campaign, prepare

    for bad, expected in (("0", "greater than 0"), ("-5", "greater than 0"), (".inf", "finite number"),
                          ("soon", "valid number")):
        path = write_campaign(tmp_path, loop_scenario, {"healthy": HEALTHY}, run_timeout=None, name="bad.yaml")
        path.write_text(path.read_text() + f"run_timeout: {bad}\n")
        assert main(["campaign", "run", str(path), "--out", str(tmp_path / "never")]) == 2
        err = capsys.readouterr().err
        assert re.search(r"bad\.yaml:\d+: run_timeout: .*" + expected, err), err
        assert not (tmp_path / "never").exists()
    path = write_campaign(tmp_path, loop_scenario, {"healthy": HEALTHY}, run_timeout=None, name="default.yaml")
    v = prepare(load_campaign(path)).variations[0]
    # 20 s at the 10 ms base step, three components stepped every base step: 6000 FMU steps
    assert v.run_timeout == default_run_timeout(6000) == 60.0 + 0.005 * 6000


@pytest.mark.slow
def test_crashing_fmus_are_that_runs_error_and_the_worker_survives(loop_scenario, tmp_path):
    """A segfault, an abort and os._exit in do_step: the simulation process dies, the run is tried once more in
    a fresh one and stored as an error naming the signal; the worker goes on with the other runs."""
    from orchestrator.campaign.spec import load_campaign, prepare
    from orchestrator.campaign.worker import _simulation_process, execute

    campaign = write_campaign(tmp_path, loop_scenario, {
        "segfault": {"at": 3.0, "how": "segfault"}, "abort": {"at": 3.0, "how": "abort"},
        "exit": {"at": 3.0, "how": "exit"}, "healthy": HEALTHY})
    prepared = prepare(load_campaign(campaign))

    def job(v):
        return {"campaign": prepared.hash, "variation": v.index, "units": 100, "delay_s": 1.0, "base": v.base,
                "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus, "timeout_s": v.run_timeout}

    results = [execute(job(v)) for v in prepared.variations]
    expected = ["killed by signal SIGSEGV", "killed by signal SIGABRT", "exit status 3"]
    for result, what in zip(results, expected):
        assert result["verdict"] == "error", result
        assert result["reason"] == (f"the simulation process died while running this delay ({what}), and again "
                                    f"in a fresh process ({what}): a crashing FMU")
    assert results[3]["verdict"] == "stable"
    assert _simulation_process.proc is not None and _simulation_process.proc.poll() is None  # reused next time


# ------------------------------------------------------------------------------------------ local and Dask alike
FAILING_CASES = {"healthy": HEALTHY, "segfault": {"at": 3.0, "how": "segfault"}, "raise": {"at": 3.0, "how": "raise"},
                 "sleep": {"at": 3.0, "how": "sleep"}}


@pytest.mark.slow
def test_local_and_dask_reports_are_identical_with_failed_runs(loop_scenario, tmp_path):
    """A crashing FMU, a raising one and a hanging one beside a healthy variation: the process pool and a Dask
    cluster (processes, 1 thread per worker) store the same verdicts and write byte-identical reports (no task
    key, worker address or time in them), the hang killed by run_timeout on Dask as well."""
    from distributed import LocalCluster

    campaign = write_campaign(tmp_path, loop_scenario, FAILING_CASES)
    local = tmp_path / "local"
    res = campaign_cli("campaign", "run", campaign, "--out", local, "--workers", 2, "--no-progress", timeout=300)
    assert res.returncode == 1, res.stdout + res.stderr
    dask = tmp_path / "dask"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        res = campaign_cli("campaign", "run", campaign, "--out", dask, "--scheduler", cluster.scheduler_address,
                           "--no-progress", timeout=300)
        workers_after = len(cluster.scheduler_info["workers"])
    assert res.returncode == 1, res.stdout + res.stderr
    assert "on 2 worker(s) (Dask)" in res.stdout
    assert workers_after == 2  # the segfault took down a simulation process, not a Dask worker
    verdicts = {case: row["n_error"] + "/" + row["n_timeout"] for case, row in margins(dask).items()}
    assert verdicts == {"healthy": "0/0", "segfault": "1/0", "raise": "1/0", "sleep": "0/1"}
    assert "misbehaving FMU asked to raise at t=3.0" in margins(dask)["raise"]["error_text"]
    assert "killed by signal SIGSEGV" in margins(dask)["segfault"]["error_text"]
    assert stored(local) .keys() == stored(dask).keys()
    assert report_files(local) == report_files(dask)


# ------------------------------------------------------------------------------------------ scheduler errors
def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def silent_server():
    """A port that accepts connections and never says anything."""
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    held = []

    def serve():
        while True:
            try:
                held.append(srv.accept()[0])
            except OSError:
                return

    threading.Thread(target=serve, daemon=True).start()
    yield f"127.0.0.1:{srv.getsockname()[1]}"
    srv.close()


@pytest.mark.slow
@pytest.mark.parametrize("address,expected", [
    ("nonsense", "expected tcp://HOST:PORT with a port from 1 to 65535"),
    ("tcp://", "expected tcp://HOST:PORT"),
    ("tcp://localhost:99999", "expected tcp://HOST:PORT"),
    ("tcp://256.1.1.1:1", "unknown host '256.1.1.1'"),
    ("tcp://127.0.0.1:{free}", "connection refused (nothing listens on 127.0.0.1 port {free})"),
    ("inproc://x", "unsupported protocol 'inproc://'"),
    ("ucx://localhost:1", "unsupported protocol 'ucx://'"),
    ("tls://localhost:1", "a tls:// scheduler needs certificates: give --tls-ca-file, --tls-cert and --tls-key"),
    ("tcp://{silent}", "something listens there but sent no Dask handshake within 2 s"),
])
def test_bad_scheduler_address_is_one_line_exit_2(tmp_path, silent_server, address, expected):
    free = free_port()
    address = address.format(free=free, silent=silent_server)
    campaign = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
    res = campaign_cli("campaign", "run", campaign, "--out", tmp_path / "x", "--scheduler", address,
                       "--connect-timeout", 2, timeout=60)
    assert res.returncode == 2
    err = one_paragraph_error(res.stderr)
    assert f"--scheduler {address}: " in err and expected.format(free=free) in err, err
    assert not (tmp_path / "x").exists()


def test_tls_flags_need_a_tls_address(tmp_path):
    campaign = ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"
    res = campaign_cli("campaign", "run", campaign, "--out", tmp_path / "x", "--tls-ca-file", "ca.pem")
    assert res.returncode == 2
    assert "apply to a tls:// --scheduler only" in one_paragraph_error(res.stderr)


@pytest.mark.slow
def test_losing_the_scheduler_is_one_line_exit_2(loop_scenario, tmp_path):
    """The scheduler is killed while a run is in flight: a sentence, exit 2, nothing from Dask on stderr; the
    store keeps what finished."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = os.environ.copy()
    campaign = write_campaign(tmp_path, loop_scenario, {"sleep": {"at": 3.0, "how": "sleep"}}, run_timeout=600)
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--no-dashboard"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL, env=env)
    worker = None
    try:
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                   "--no-nanny", "--no-dashboard"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=env)
        proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli.campaign", "campaign", "run", str(campaign),
                                 "--out", str(tmp_path / "out"), "--scheduler", address, "--connect-timeout", "15",
                                 "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        line = proc.stdout.readline()  # "hardening: 1 variation(s) on 1 worker(s) (Dask); ..."
        assert "(Dask)" in line, line + proc.stderr.read()
        # the run is in flight once the worker has started its simulation process (it hangs until run_timeout)
        deadline = time.monotonic() + 120
        while not any(t.read_text().split() for t in Path(f"/proc/{worker.pid}/task").glob("*/children")):
            assert time.monotonic() < deadline and proc.poll() is None, "the run never reached the Dask worker"
            time.sleep(0.05)
        scheduler.kill()
        scheduler.wait()
        stdout, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 2, stdout + stderr
        err = one_paragraph_error(stderr)
        assert f"lost the connection to the Dask scheduler {address} with 1 run(s) in flight" in err
    finally:
        for p in (scheduler, worker):  # our own processes, by handle
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()


# ------------------------------------------------------------------------------------------ TLS
def make_certificate(folder: Path, name: str) -> tuple[Path, Path]:
    """A self-signed certificate (its own CA) for 127.0.0.1, made with openssl."""
    cert, key = folder / f"{name}.pem", folder / f"{name}-key.pem"
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", str(key), "-out",
                    str(cert), "-days", "2", "-subj", f"/CN={name}", "-addext",
                    "subjectAltName=IP:127.0.0.1,DNS:localhost"], check=True, capture_output=True)
    return cert, key


@pytest.mark.slow
def test_campaign_on_a_tls_cluster(loop_scenario, tmp_path):
    """A Dask cluster that speaks only TLS with client certificates: the campaign runs with --tls-ca-file,
    --tls-cert and --tls-key and gives the local report; without certificates, or with a certificate the cluster
    does not trust, or over tcp://, it is a one-line exit 2."""
    from distributed import LocalCluster
    from distributed.security import Security

    if shutil.which("openssl") is None:  # distributed's Security.temporary() would need the cryptography package
        pytest.skip("no openssl command to make a test certificate with")
    cert, key = make_certificate(tmp_path, "cluster")
    other_cert, other_key = make_certificate(tmp_path, "stranger")
    security = Security(tls_ca_file=str(cert), tls_scheduler_cert=str(cert), tls_scheduler_key=str(key),
                        tls_worker_cert=str(cert), tls_worker_key=str(key), tls_client_cert=str(cert),
                        tls_client_key=str(key), require_encryption=True)
    campaign = write_campaign(tmp_path, loop_scenario, {"healthy": HEALTHY})
    local = tmp_path / "local"
    res = campaign_cli("campaign", "run", campaign, "--out", local, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, protocol="tls", host="127.0.0.1",
                      security=security, dashboard_address=None, silence_logs=50) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://127.0.0.1:")
        res = campaign_cli("campaign", "run", campaign, "--out", tmp_path / "tls", "--scheduler", address,
                           "--tls-ca-file", cert, "--tls-cert", cert, "--tls-key", key, "--no-progress")
        assert res.returncode == 0, res.stdout + res.stderr
        assert report_files(tmp_path / "tls") == report_files(local)
        for flags, expected in (
                ([], "a tls:// scheduler needs certificates"),
                (["--tls-ca-file", other_cert, "--tls-cert", other_cert, "--tls-key", other_key],
                 "the TLS handshake failed"),
                (["--tls-ca-file", cert, "--tls-cert", cert], "missing: --tls-key"),
                (["--tls-ca-file", cert, "--tls-cert", cert, "--tls-key", tmp_path / "none.pem"], "no such file")):
            res = campaign_cli("campaign", "run", campaign, "--out", tmp_path / "never", "--scheduler", address,
                               "--connect-timeout", 3, *flags)
            assert res.returncode == 2
            assert expected in one_paragraph_error(res.stderr)
        res = campaign_cli("campaign", "run", campaign, "--out", tmp_path / "never", "--scheduler",
                           address.replace("tls://", "tcp://"), "--connect-timeout", 3)
        assert res.returncode == 2
        assert "or one that expects TLS (tls://)" in one_paragraph_error(res.stderr)
    assert not (tmp_path / "never").exists()


# ------------------------------------------------------------------------------------------ damaged store, full disk
@pytest.fixture(scope="module")
def healthy_reference(loop_scenario, tmp_path_factory):
    folder = tmp_path_factory.mktemp("healthy")
    campaign = write_campaign(folder, loop_scenario, {"healthy": HEALTHY, "again": {"at": -2.0}})
    out = folder / "out"
    res = campaign_cli("campaign", "run", campaign, "--out", out, "--workers", 2, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    return campaign, out


def damaged_copies(reference: Path, tmp_path: Path):
    data = (reference / "campaign.sqlite").read_bytes()
    noise = random.Random(11).randbytes(len(data))
    yield "random bytes", noise
    yield "truncated to 100 bytes", data[:100]
    yield "truncated to one page", data[:4096]
    yield "truncated to half", data[:len(data) // 2]
    yield "a page overwritten", data[:4096 * 2] + noise[:4096] + data[4096 * 3:]


@pytest.mark.slow
def test_a_damaged_store_is_a_clear_error(healthy_reference, tmp_path):
    campaign, reference = healthy_reference
    for what, data in damaged_copies(reference, tmp_path):
        folder = tmp_path / what.replace(" ", "_")
        shutil.copytree(reference, folder)
        for extra in ("campaign.sqlite-wal", "campaign.sqlite-shm"):
            (folder / extra).unlink(missing_ok=True)
        (folder / "campaign.sqlite").write_bytes(data)
        res = campaign_cli("report", folder)
        assert res.returncode == 2, (what, res.stdout, res.stderr)
        err = one_paragraph_error(res.stderr, "orchestrator report: error: ")
        assert "is not a readable campaign store" in err, (what, err)
        res = campaign_cli("campaign", "run", campaign, "--out", folder, "--workers", 1)
        assert res.returncode == 2, (what, res.stdout, res.stderr)
        assert "is not a readable campaign store" in one_paragraph_error(res.stderr), what
        assert (folder / "campaign.sqlite").read_bytes() == data  # left as it was, for the user to look at


@pytest.mark.slow
def test_a_full_disk_stops_the_campaign_cleanly_and_it_resumes(healthy_reference, tmp_path, monkeypatch, capsys):
    """SQLite's own SQLITE_FULL ("database or disk is full", with the rollback SQLite does itself), from a page
    limit on the store's connection: a one-paragraph 'no space left on device', exit 2; the store passes
    SQLite's integrity check and the rerun completes it with the uninterrupted report."""
    from orchestrator.campaign import store as store_module
    from orchestrator.cli.campaign import main

    campaign, reference = healthy_reference
    out = tmp_path / "out"
    connect = store_module.Store._connect

    def limited(path, readonly=False):
        conn = connect(path, readonly)
        if not readonly:
            pages = conn.execute("PRAGMA page_count").fetchone()[0]
            conn.execute(f"PRAGMA max_page_count = {max(pages, 6) + 1}")  # the schema, then about a run
        return conn

    monkeypatch.setattr(store_module.Store, "_connect", staticmethod(limited))
    code = main(["campaign", "run", str(campaign), "--out", str(out), "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2
    one_paragraph_error(err)
    assert "no space left on device" in err and "database or disk is full" in err and "rollback" not in err
    assert "rerun the same command to resume" in err
    conn = sqlite3.connect(out / "campaign.sqlite")
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    kept = conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    conn.close()
    assert kept < len(stored(reference))
    monkeypatch.undo()
    code = main(["campaign", "run", str(campaign), "--out", str(out), "--workers", "1", "--no-progress"])
    assert code == 0, capsys.readouterr()
    assert report_files(out) == report_files(reference)


@pytest.mark.slow
def test_a_real_full_disk(healthy_reference, tmp_path):
    """The same on a real, full file system: a 160 kB tmpfs mounted in a private mount namespace (unshare, no
    root needed where user namespaces are allowed), the store copied out afterwards and resumed."""
    if not shutil.which("unshare") or subprocess.run(["unshare", "-rm", "true"], capture_output=True).returncode:
        pytest.skip("no unprivileged mount namespaces here (unshare -rm); the page-limit test covers the logic")
    campaign, reference = healthy_reference
    mnt, kept = tmp_path / "mnt", tmp_path / "kept"
    mnt.mkdir()
    script = (f"mount -t tmpfs -o size=160k tmpfs {mnt} && {sys.executable} -m orchestrator.cli.campaign campaign "
              f"run {campaign} --out {mnt}/out --workers 1 --no-progress; code=$?; cp -a {mnt}/out {kept}; "
              f"exit $code")
    res = subprocess.run(["unshare", "-rm", "sh", "-c", script], capture_output=True, text=True,
                         env=os.environ.copy(), timeout=300)
    assert res.returncode == 2, res.stdout + res.stderr
    err = one_paragraph_error(res.stderr)
    assert "no space left on device" in err and "rollback" not in err
    conn = sqlite3.connect(kept / "campaign.sqlite")
    assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    conn.close()
    res = campaign_cli("campaign", "run", campaign, "--out", kept, "--workers", 1, "--no-progress")
    assert res.returncode == 0, res.stdout + res.stderr
    assert report_files(kept) == report_files(reference)


@pytest.mark.slow
def test_a_full_disk_while_writing_the_report(healthy_reference, tmp_path, monkeypatch, capsys):
    """ENOSPC on the third report file: one paragraph, exit 2, the files written before are whole and nothing
    half-written is left; with space again the same command writes the same report."""
    import errno

    from orchestrator.cli.campaign import main

    _, reference = healthy_reference
    folder = tmp_path / "copy"
    shutil.copytree(reference, folder)
    before = report_files(folder)
    write_bytes = Path.write_bytes
    written = []

    def full_after_two(self, data):
        if self.name.endswith(".tmp") and len(written) >= 2:
            write_bytes(self, data[: len(data) // 2])  # what fitted
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
        written.append(self.name)
        return write_bytes(self, data)

    monkeypatch.setattr(Path, "write_bytes", full_after_two)
    assert main(["report", str(folder)]) == 2
    err = one_paragraph_error(capsys.readouterr().err, "orchestrator report: error: ")
    assert "cannot write the report in" in err and "no space left on device" in err
    assert "write the report later with: orchestrator report" in err
    assert report_files(folder) == before  # the old files whole, no .tmp left
    monkeypatch.undo()
    assert main(["report", str(folder)]) == 0
    assert report_files(folder) == before


@pytest.mark.slow
def test_a_job_submitted_to_a_pool_a_worker_just_left_is_rerun_not_an_error():
    """A worker that dies between two polls leaves the pool broken for the next submit (BrokenProcessPool from
    submit itself): that job and those in flight are rerun, the campaign goes on."""
    from orchestrator.campaign.executor import LocalExecutor
    from orchestrator.campaign.spec import load_campaign, prepare

    prepared = prepare(load_campaign(ROOT / "scenarios" / "campaigns" / "validation_scalar_delay.yaml"))
    v = prepared.variations[0]
    job = {"campaign": prepared.hash, "variation": 0, "units": 100, "delay_s": 1.0, "base": v.base,
           "criterion": prepared.criterion.as_dict(), "fmus": prepared.fmus}
    ex = LocalExecutor(2)
    try:
        ex.submit((0, 0, 0), job)
        deadline = time.monotonic() + 60
        while not ex._pool._processes and time.monotonic() < deadline:
            time.sleep(0.01)
        next(iter(ex._pool._processes.values())).kill()
        while not ex._pool._broken and time.monotonic() < deadline:
            time.sleep(0.01)
        assert ex._pool._broken
        ex.submit((0, 1, 0), job)  # raised BrokenProcessPool before
        results = []
        while len(results) < 2 and time.monotonic() < deadline:
            results += ex.poll(0.2)
        assert sorted(key for key, _ in results) == [(0, 0, 0), (0, 1, 0)]
        assert [r["verdict"] for _, r in results] == ["stable", "stable"]
    finally:
        ex.close(cancel=True)
