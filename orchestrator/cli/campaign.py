"""Command line of the campaigns: ``orchestrator campaign run CAMPAIGN.yaml`` and ``orchestrator report DIR``.

``register(subparsers)`` adds both to the ``orchestrator`` parser (orchestrator/cli/__init__.py) and ``run(args)`` executes
them; ``python -m orchestrator.cli.campaign ...`` runs the same commands standalone. Their exit codes are in
the parsers' epilogs (CAMPAIGN_EXIT_CODES, REPORT_EXIT_CODES), shown by --help.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from orchestrator.cli.help import BAD_INPUT, CTRL_C, command
from orchestrator.cli.parsing import positive_number
from orchestrator.errors import UserError


def _positive_int_of(what: str, one: str | None = None):
    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number of {what}, got {text!r}") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"expected at least 1 {one or what}, got {n}")
        return n
    return parse


_positive_int = _positive_int_of("workers", "worker")




CAMPAIGN = "scenarios/campaigns/chapter4_predictor_margin.yaml"
CAMPAIGN_EXIT_CODES = [
    (0, "the campaign finished: every variation searched (the report gives each margin, or that it lies outside "
        "the range)"),
    (1, "a variation's search was stopped by a run that failed, or an FMU changed during the campaign; what "
        "finished is stored and the report written (rerun to resume)"),
    (2, BAD_INPUT + "; an unreachable scheduler"),
    ("130 / 143 / 129", "interrupted by SIGINT (Ctrl-C) / SIGTERM / SIGHUP; what finished is stored (rerun the "
                        "same command to resume)")]
REPORT_EXIT_CODES = [(0, "report written (its files are printed)"),
                     (2, "not a campaign results folder, an empty store, or the report cannot be written"),
                     ("130", CTRL_C)]
REPORT_DESCRIPTION = ("Write the report of a campaign results folder from its store (campaign.sqlite) into "
                      "DIR/report: margins.csv, margins.md, runs.csv and the figures; print the table of margins. "
                      "The store is only read, so an interrupted campaign can be reported before it is resumed.")


def register(subparsers) -> None:
    """Add ``campaign`` (with ``run`` and ``report``) and ``report`` to an argparse subparsers object."""
    c = subparsers.add_parser("campaign", help="delay-margin campaigns: run a campaign file (resumable)", **command(
        "Delay-margin campaigns: for each variation of a campaign file (a grid or a list of cases over "
        "parameters, channel keys and seeds) the largest delay a scenario stays stable with, searched on its "
        "delayed links, with a report (CSV, Markdown, figures). Runs are stored as they finish: rerunning the same "
        "command resumes.", [f"orchestrator campaign run {CAMPAIGN} --workers 2",
                              "orchestrator campaign report results/campaigns/chapter4_predictor_margin"],
        CAMPAIGN_EXIT_CODES))
    csub = c.add_subparsers(dest="campaign_command", required=True, parser_class=type(c), metavar="COMMAND")
    r = csub.add_parser("run", help="run (or resume) a campaign file and write its report", **command(
        "Run (or resume) a campaign file on local worker processes or a Dask cluster (--scheduler) and write its "
        "store and report into the results folder.",
        [f"orchestrator campaign run {CAMPAIGN}",
         f"orchestrator campaign run {CAMPAIGN} --workers 2 --out results/margin --no-progress",
         f"orchestrator campaign run {CAMPAIGN} --scheduler tcp://scheduler:8786 --workers 16"],
        CAMPAIGN_EXIT_CODES))
    r.add_argument("campaign", type=Path, help="campaign YAML file (scenarios/campaigns/...)")
    r.add_argument("--out", type=Path, help="results folder (default: results/campaigns/<campaign file name>)")
    r.add_argument("--workers", type=_positive_int, metavar="N",
                   help="worker processes (default: all cores); with --scheduler, at most N runs in flight")
    r.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed cluster (e.g. tcp://host:8786) instead of local processes "
                        "(needs the 'campaign' extra: pip install 'quadrotor-cosim[campaign]')")
    r.add_argument("--connect-timeout", type=positive_number("seconds"), default=10.0, metavar="SECONDS",
                   help="how long to try reaching the scheduler and its first worker (default 10)")
    r.add_argument("--tls-ca-file", metavar="PEM", help="tls:// scheduler: the cluster's CA certificate")
    r.add_argument("--tls-cert", metavar="PEM", help="tls:// scheduler: this client's certificate")
    r.add_argument("--tls-key", metavar="PEM", help="tls:// scheduler: this client's private key")
    r.add_argument("--set", dest="overrides", action="append", default=[], metavar="TARGET=VALUE",
                   help="add to the campaign's set: for every run (the command line wins): COMPONENT.PARAMETER, a "
                        "top-level key (--set stop_time=10, --set implementation=native: every built-in FMU's C "
                        "twin), channels.NAME.KEY or components.NAME.KEY; repeatable")
    r.add_argument("--repetitions", type=_positive_int_of("repetitions"), metavar="N",
                   help="runs per variation and value, instead of the file's repetitions.count (a quick look at a "
                        "Monte-Carlo campaign); its stable_fraction is kept")
    r.add_argument("--resume", action="store_true",
                   help="require an existing store in --out and continue it (a store of the same campaign is "
                        "also resumed without this flag)")
    r.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar (default: when stderr is a terminal)")
    r.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    # refused with a reason rather than argparse's "unrecognized arguments": a user may well try it
    r.add_argument("--realtime", nargs="?", const="1", metavar="FACTOR", help=argparse.SUPPRESS)
    r.set_defaults(func=run)
    cr = csub.add_parser("report", help="same as 'orchestrator report'", **command(
        REPORT_DESCRIPTION, ["orchestrator campaign report results/campaigns/chapter4_predictor_margin"],
        REPORT_EXIT_CODES))
    cr.add_argument("campaign_dir", type=Path, help="campaign results folder (holds campaign.sqlite)")
    cr.set_defaults(func=run)
    p = subparsers.add_parser("report", help="write the report (CSV, Markdown, PNG) of a campaign results folder",
                              **command(REPORT_DESCRIPTION,
                                        ["orchestrator report results/campaigns/chapter4_predictor_margin"],
                                        REPORT_EXIT_CODES))
    p.add_argument("campaign_dir", type=Path, help="campaign results folder (holds campaign.sqlite)")
    p.set_defaults(func=run)


def run(args) -> int:
    command = "campaign " + args.campaign_command if args.command == "campaign" else args.command
    try:
        if args.command == "report" or getattr(args, "campaign_command", None) == "report":
            return _report(args)
        return _run(args)
    except UserError as exc:
        print(f"orchestrator {command}: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt as exc:  # before or after the campaign loop (preparing it, writing the report)
        from orchestrator.fmi.isolation import signal_name

        sig = getattr(exc, "signal", 2)
        print(f"orchestrator {command}: interrupted by {signal_name(sig)}", file=sys.stderr)
        return 128 + sig


def _report(args) -> int:
    from orchestrator.campaign.report import report_write_error, summarize, write_report
    from orchestrator.campaign.store import Store

    folder = args.campaign_dir
    if not folder.is_dir():
        raise UserError(f"{folder} is not a folder")
    store = Store.open(folder, readonly=True)
    try:
        if not store.initialized():
            raise UserError(f"{folder}: the campaign store is empty (the campaign was stopped while it was created)")
        try:
            files = write_report(folder, store=store)
        except OSError as exc:
            raise report_write_error(folder, exc) from None
        _, rows, _ = summarize(store)
    finally:
        store.close()
    _print_table(rows)
    for f in files:
        print(f)
    return 0


def _run(args) -> int:
    if getattr(args, "realtime", None) is not None:
        raise UserError("--realtime: campaigns run as fast as the machine allows (many runs, several at a time); "
                        "pace a single run to the wall clock with orchestrator run SCENARIO --realtime")
    from orchestrator.campaign.engine import run_campaign

    tls = {"ca_file": args.tls_ca_file, "cert": args.tls_cert, "key": args.tls_key}
    try:
        outcome = run_campaign(args.campaign, out=args.out, workers=args.workers, scheduler=args.scheduler,
                               resume=args.resume, progress=args.progress, connect_timeout=args.connect_timeout,
                               tls=tls, overrides=args.overrides, repetitions=args.repetitions)
    except RuntimeError as exc:  # an FMU changed in the middle, an unexpected Dask failure
        print(f"orchestrator campaign run: error: {exc}; what finished is stored, rerun to resume",
              file=sys.stderr)
        return 1
    _print_table(outcome.rows)
    print(f"{outcome.ran} run(s) this time, {outcome.stored_before} stored before; wall {outcome.wall_time:.1f} s")
    print(f"report: {outcome.out / 'report'}")
    if outcome.errors:
        print(f"orchestrator campaign run: {len(outcome.errors)} variation(s) stopped by a failed run; see "
              f"{outcome.out / 'report' / 'margins.md'}", file=sys.stderr)
    return outcome.exit_code


def _print_table(rows) -> None:
    from orchestrator.campaign.report import margin_text

    for r in rows:
        text = f"  {r['label']}: {r['status']}, {margin_text(r)}, {r['runs']} runs"
        if r["non_monotone_s"]:
            text += f", NON-MONOTONE at {r['non_monotone_s']}"
        elif r["status"] in ("found", "above_range"):
            text += ", monotone " + (f"in {r['spot_checks']} spot checks" if r["monotone"] == "yes"
                                     else "not checked (no spot_check)")
        if r["n_stable_near_bound"]:
            text += (f", note: {r['n_stable_near_bound']} stable run(s) within 10 % of the bound"
                     + (", the margin's among them" if r["margin_near_bound"] else ""))
        if r["error_text"]:
            text += f", error: {r['error_text'][:120]}"
        print(text)


def main(argv: list[str] | None = None) -> int:
    from orchestrator.cli.parsing import _Parser

    parser = _Parser(prog="orchestrator", description="Delay-margin campaigns of the quadrotor co-simulation.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    register(sub)
    args = parser.parse_args(argv)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
