"""The campaign loop: prepare, open (or resume) the store, keep the executor busy with the values (delays, or a
``search:`` parameter) the searches need, each in all its repetitions, commit every result as it arrives, and
write the report at the end.

Resume semantics: the results folder holds ``campaign.sqlite``; a folder whose store has the same campaign
hash is resumed (explicitly with ``--resume``, or detected), one with a different campaign is an error, and a
non-empty folder without a store is never written into.
"""
from __future__ import annotations

import fcntl
import shutil
import sqlite3
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from orchestrator.errors import UserError
from orchestrator.campaign.search import SearchState, as_search, plan, value_verdicts
from orchestrator.campaign.spec import PreparedCampaign, load_campaign, prepare
from orchestrator.campaign.store import STORE_FILE, Store, disk_full

LOCK_FILE = "campaign.lock"
COPY_FILE = "campaign.yaml"


@dataclass
class CampaignOutcome:
    out: Path
    resumed: bool
    stored_before: int
    ran: int
    states: dict[int, SearchState]
    interrupted: bool = False
    signal: int = 2  # the stop signal, when interrupted (SIGINT: Ctrl-C)
    wall_time: float = 0.0
    report_files: list[Path] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)  # report.summarize's rows

    @property
    def errors(self) -> list[int]:
        return [i for i, s in self.states.items() if s.status == "error"]

    @property
    def exit_code(self) -> int:
        if self.interrupted:
            return 128 + self.signal
        return 1 if self.errors else 0


def default_out(campaign_path: Path) -> Path:
    return Path("results") / "campaigns" / Path(campaign_path).stem


def _check_folder(out: Path, prepared: PreparedCampaign, resume: bool) -> str:
    """'new' | 'resume' | 'reinit' (a store killed while it was being created) — or a UserError."""
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out} exists and is not a folder")
    db = out / STORE_FILE
    if db.exists():
        store = Store.open(out, readonly=True)
        try:
            if not store.initialized():
                return "reinit"
            stored = store.meta("campaign_hash")
            name = store.meta("name")
            created = store.meta("created_at")
        finally:
            store.close()
        if stored != prepared.hash:
            raise UserError(f"results folder {out} holds a different campaign ({name!r}, created {created}, hash "
                            f"{stored[:12]}; this one is {prepared.hash[:12]}): the scenario, a variation, the "
                            f"delay search, the stability criterion or an FMU changed. Choose another --out, or "
                            f"delete the folder to start over")
        return "resume"
    if resume:
        raise UserError(f"--resume: {out} holds no campaign store ({STORE_FILE}) to resume")
    if out.exists() and any(out.iterdir()):
        raise UserError(f"results folder {out} exists, is not empty and holds no campaign; choose another --out "
                        f"(a campaign never writes into a folder it did not create)")
    return "new"


def _lock(out: Path):
    handle = open(out / LOCK_FILE, "w")
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        handle.close()
        raise UserError(f"another campaign process is running on {out}; wait for it or stop it first") from None
    return handle


def run_campaign(campaign: str | Path, *, out: Path | None = None, workers: int | None = None,
                 scheduler: str | None = None, resume: bool = False, progress: bool | None = None,
                 connect_timeout: float = 10.0, echo: Callable[[str], None] | None = None,
                 tls: dict[str, str | None] | None = None, overrides: list[str] | tuple[str, ...] = (),
                 repetitions: int | None = None) -> CampaignOutcome:
    """Run or resume a campaign. SIGINT, SIGTERM and SIGHUP stop it cleanly (orchestrator.fmi.isolation.Interrupted:
    the workers are ended, what finished is stored, the report written; outside the main loop the exception
    propagates); a signal inherited as ignored stays ignored."""
    from orchestrator.fmi.isolation import RaiseOnStopSignals

    with RaiseOnStopSignals():
        return _run_campaign(campaign, out=out, workers=workers, scheduler=scheduler, resume=resume,
                             progress=progress, connect_timeout=connect_timeout, echo=echo, tls=tls,
                             overrides=overrides, repetitions=repetitions)


def _run_campaign(campaign, *, out, workers, scheduler, resume, progress, connect_timeout, echo,
                  tls, overrides, repetitions) -> CampaignOutcome:
    from orchestrator.fmi.isolation import signal_name
    from orchestrator.campaign.executor import make_executor
    from orchestrator.campaign.report import describe_margin, report_write_error, summarize, write_report

    say = echo or (lambda text: print(text, flush=True))
    wall0 = time.perf_counter()
    loaded = load_campaign(campaign, overrides, repetitions)
    prepared = prepare(loaded)
    out = Path(out) if out is not None else default_out(loaded.path)
    mode = _check_folder(out, prepared, resume)
    executor = make_executor(workers, scheduler, connect_timeout, tls)
    store = lock = None
    try:
        try:
            out.mkdir(parents=True, exist_ok=True)
            lock = _lock(out)
            store = Store(out / STORE_FILE, Store._connect(out / STORE_FILE))
        except (OSError, sqlite3.Error) as exc:
            raise _folder_error(out, exc) from None
        if mode == "resume":
            store.refresh(prepared)
        else:
            store.initialize(prepared)
        tmp = out / (COPY_FILE + ".tmp")
        try:
            shutil.copyfile(loaded.path, tmp)
            tmp.replace(out / COPY_FILE)
        except OSError as exc:
            raise _folder_error(out, exc) from None
        stored = store.runs()
        # a run that timed out under a smaller run_timeout than the campaign now gives gets its chance again
        retry = [(r["variation"], r["delay_units"], r["repetition"]) for r in stored
                 if r["verdict"] == "timeout" and
                 (r["metrics"].get("run_timeout_s") or 0.0) < prepared.variations[r["variation"]].run_timeout]
        if retry:
            store.forget(retry)
            say(f"{len(retry)} run(s) that timed out under a smaller run_timeout will run again")
            stored = store.runs()
        stability = loaded.spec.stability
        count, fraction = loaded.spec.repetitions.count, loaded.spec.repetitions.stable_fraction
        # variation -> grid index -> repetition -> what the run means to the search
        known: dict[int, dict[int, dict[int, str]]] = {v.index: {} for v in prepared.variations}
        for r in stored:
            known[r["variation"]].setdefault(r["delay_units"], {})[r["repetition"]] = as_search(
                r["verdict"], stability.undecided, stability.on_error)

        def replan(v) -> SearchState:
            return plan(v.search, value_verdicts(known[v.index], count, fraction))

        states = {v.index: replan(v) for v in prepared.variations}
        n_var = len(prepared.variations)
        if mode == "resume":
            say(f"resuming {prepared.name} in {out}: {len(stored)} runs stored, "
                f"{sum(s.done for s in states.values())}/{n_var} margins done")
        outcome = CampaignOutcome(out, mode == "resume", len(stored), 0, states)
        bar = None
        store.start_session(executor.kind, executor.workers)
        try:  # from the session's start: a signal from here on ends it as interrupted
            say(f"{prepared.name}: {n_var} variation(s) on {executor.workers} worker(s) ({executor.kind}); "
                f"results in {out}")
            bar = _progress_bar(progress, len(stored), states, n_var, count)
            criterion = prepared.criterion.as_dict()
            pending: set[tuple[int, ...]] = set()  # (variation, grid index, repetition)
            while True:
                capacity = executor.capacity
                # the variations with the most runs still to come first, so that no worker idles at the end
                order = sorted(prepared.variations, key=lambda v: (-states[v.index].remaining, v.index))
                # O(values) per result, not O(runs): a 10 000-run round is looked through once per finished run
                for v in order:
                    if executor.in_flight() >= capacity:
                        break
                    for units in states[v.index].needed:
                        done = known[v.index].get(units, {})
                        if len(done) >= count:
                            continue
                        for rep in range(count):
                            key = (v.index, units, rep)
                            if executor.in_flight() >= capacity:
                                break
                            if key in pending or rep in done:
                                continue
                            job = {"campaign": prepared.hash, "variation": v.index, "units": units,
                                   "delay_s": float(f"{units * v.resolution:.12g}"), "base": v.base,
                                   "criterion": criterion, "fmus": v.fmus, "timeout_s": v.run_timeout,
                                   "repetition": rep, "seed": v.seeds[rep] if v.seeds else None}
                            executor.submit(key, job)
                            pending.add(key)
                if not pending:
                    break
                for key, result in executor.poll(0.5):
                    pending.discard(key)
                    if result["verdict"] == "interrupted":
                        continue  # never stored: it reruns on resume
                    if result["verdict"] == "stale":
                        raise RuntimeError(f"{result['reason']} (the FMU sources were edited while the campaign "
                                           f"ran); the runs stored so far are kept, but with the new FMUs it is a "
                                           f"different campaign: run it into another --out")
                    if store.add(result):
                        outcome.ran += 1
                    var = prepared.variations[key[0]]
                    known[key[0]].setdefault(key[1], {})[key[2]] = as_search(result["verdict"], stability.undecided,
                                                                             stability.on_error)
                    was_done = states[key[0]].done
                    states[key[0]] = replan(var)
                    if states[key[0]].done and not was_done:
                        found = sum(s.done for s in states.values())
                        _write(bar, say, f"[{found}/{n_var}] {var.label}: "
                                         f"{describe_margin(states[key[0]], var.resolution, var.info)}")
                    _update_bar(bar, outcome.ran + len(stored), states, n_var, count)
        except KeyboardInterrupt as exc:  # Ctrl-C, or isolation.Interrupted with its signal
            outcome.interrupted = True
            outcome.signal = getattr(exc, "signal", outcome.signal)
            executor.close(cancel=True)
            executor = None
            say(f"interrupted by {signal_name(outcome.signal)}: {outcome.ran} new run(s) stored; run the same "
                f"command again to resume")
        except BaseException:
            executor.close(cancel=True)
            executor = None
            try:
                store.end_session("failed")
            except UserError:
                pass  # the store cannot be written (a full disk): the error that got us here says so
            raise
        finally:
            if bar is not None:
                bar.close()
        store.end_session("interrupted" if outcome.interrupted else "finished")
        try:
            outcome.report_files = write_report(out, store=store)
        except OSError as exc:
            raise report_write_error(out, exc) from None
        outcome.rows = summarize(store)[1]
    finally:
        if executor is not None:
            executor.close()
        if store is not None:
            store.close()
        if lock is not None:
            lock.close()
    outcome.wall_time = time.perf_counter() - wall0
    return outcome


def _folder_error(out: Path, exc: BaseException) -> UserError:
    if disk_full(exc):
        return UserError(f"no space left on device in the results folder {out} ({exc}); free some space and rerun "
                         f"the same command (what is stored there is kept)")
    return UserError(f"cannot write the results folder {out}: {exc}")


def _write(bar, say, text: str) -> None:
    if bar is not None:
        bar.write(text, file=sys.stdout)
    else:
        say(text)


def _progress_bar(progress: bool | None, done: int, states, n_var: int, count: int = 1):
    enabled = sys.stderr.isatty() if progress is None else progress
    if not enabled:
        return None
    from tqdm import tqdm

    bar = tqdm(total=done + count * sum(s.remaining for s in states.values()), initial=done, unit="run",
               file=sys.stderr, desc="campaign", mininterval=0.5, dynamic_ncols=True)
    bar.set_postfix_str(f"margins {sum(s.done for s in states.values())}/{n_var}")
    return bar


def _update_bar(bar, done: int, states, n_var: int, count: int = 1) -> None:
    if bar is None:
        return
    bar.total = done + count * sum(s.remaining for s in states.values())  # remaining values x their repetitions
    bar.n = done
    bar.set_postfix_str(f"margins {sum(s.done for s in states.values())}/{n_var}", refresh=False)
    bar.refresh()
