"""The `orchestrator` command line. Bad input exits 2 with one paragraph and no traceback; a failed run
exits 1 after writing what it recorded. Each command's description, examples and exit codes are in its parser
(``command()`` of orchestrator/cli/help.py), the source of --help and of docs/reference/cli.md."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from orchestrator.cli.help import BAD_INPUT, CTRL_C, SCENARIO_SET_HELP, SIGNALS, command
from orchestrator.cli.parsing import _Parser, positive_number
from orchestrator.errors import UserError

EXIT_FAILED_RUN = 1


_seconds = positive_number("seconds")
_factor = positive_number("a real-time factor, 1 = real time")


HOVER = "scenarios/chapter3/section_3_4_hover.yaml"
RUN_EXIT_CODES = [(0, "completed (also stopped by an event, or terminated by an FMU that asked to end)"),
                  (1, "the run failed, diverged, crashed or timed out; what was recorded up to then is written"),
                  (2, BAD_INPUT), SIGNALS]


def _version() -> str:
    from orchestrator import __version__

    return __version__


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="orchestrator", **command(
        "Co-simulation of the quadrotor FMUs of 'Control of Quadrotor UAVs with Saturation and Time Delay' with "
        "explicit communication delays: run scenarios, campaigns over delays and channels, the thesis' delay "
        "analysis and figures. 'orchestrator COMMAND --help' describes each command.",
        [f"orchestrator run {HOVER} --plot", f"orchestrator run {HOVER} --set stop_time=5 --set outer.k1=[1,1,1]",
         "orchestrator campaign run scenarios/campaigns/chapter4_predictor_margin.yaml",
         "orchestrator lmi known-delay --epsilon 0.1", "orchestrator fmus QuadrotorPlant"],
        [(0, "done: a run completed, a campaign finished, a condition holds"),
         (1, "a run failed, diverged, crashed or timed out; a campaign search stopped by a failed run; an LMI "
             "infeasible; a design condition violated"),
         (2, BAD_INPUT), ("130", CTRL_C), ("143 / 129", "run and campaign run: interrupted by SIGTERM / SIGHUP")]))
    p.add_argument("--version", action="version", version=f"%(prog)s {_version()}",
                   help="print the version of the installed package and exit")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")

    r = sub.add_parser("run", help="run a scenario file (YAML or SSP) and write a results folder", **command(
        "Run a scenario and write its results folder as the run goes: timeseries.csv, summary.json (status, "
        "reason, verdict, real-time factor), events.csv. The scenario is a YAML scenario file or an SSP 1.0 or 2.0 "
        "archive (.ssp, e.g. one written by 'orchestrator export'). The simulation runs in a child process: a "
        "crash, a hang past --timeout or a signal ends the run with its reason and keeps the rows recorded.",
        [f"orchestrator run {HOVER} --plot",
         f"orchestrator run {HOVER} --set stop_time=5 --set outer.k1=[1,1,1] --out results/k1",
         "orchestrator run scenarios/chapter4/section_4_5_1_known_delay_predictor_jitter_loss.yaml "
         "--set channels.vicon_radio.loss.rate=0.1",
         "orchestrator run system.ssp --timeout 60"],
        RUN_EXIT_CODES))
    r.add_argument("scenario", type=Path,
                   help="scenario file: YAML (scenarios/...) or an SSP 1.0 or 2.0 archive (.ssp)")
    r.add_argument("--out", type=Path, help="results folder (default: results/<scenario file name>)")
    r.add_argument("--force", action="store_true",
                   help="replace the contents of an existing results folder (only one this command wrote)")
    r.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help=SCENARIO_SET_HELP)
    r.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar (default: when stderr is a terminal)")
    r.add_argument("--no-progress", dest="progress", action="store_false", help="never show the progress bar")
    r.add_argument("--plot", action="store_true",
                   help="draw the thesis figures into the results folder after the run (also after a failed run)")
    r.add_argument("--timeout", type=_seconds, metavar="S",
                   help="wall-clock limit in seconds: the run ends with status timeout (exit 1), results kept")
    r.add_argument("--realtime", type=_factor, nargs="?", const=1.0, metavar="FACTOR",
                   help="pace the communication points to the wall clock (FACTOR 1 = real time, the default; 2 = "
                        "twice as fast); summary.json reports the lateness per step")
    r.add_argument("--realtime-overrun-budget", metavar="FRACTION",
                   type=positive_number("a fraction of the steps", or_zero=True, largest=1.0),
                   help="with --realtime: the run fails (exit 1, results kept) once more than this fraction of its "
                        "steps started more than one step late")
    r.add_argument("--realtime-max-catch-up", type=positive_number("seconds", or_zero=True), metavar="SECONDS",
                   help="with --realtime: never run more than this far behind the wall clock; after a stall the rest "
                        "of the backlog is dropped, not caught up in a burst (summary.json counts it)")

    b = sub.add_parser("build", help="build every component FMU into the cache (only what changed)", **command(
        "Build the built-in component FMUs (fmus/) into the FMU cache ($QCS_FMU_CACHE, default "
        "~/.cache/quadrotor-cosim/fmus); an FMU is rebuilt only when a source it bundles changed. A run builds what "
        "it needs by itself; this command is for using the FMUs in other tools.",
        ["orchestrator build", "orchestrator build --out fmus_for_cosim_cli", "orchestrator build --fmi 3",
         "orchestrator build --fmi both QuadrotorPlantC"],
        [(0, "every FMU built or current (a native FMU without a C compiler is left out with a warning)"),
         (2, "a build failed (the message names the FMU and the error), an FMU without an FMI 3.0 build asked "
             "for FMI 3.0, or bad input"), ("130", CTRL_C)]))
    b.add_argument("names", nargs="*", metavar="NAME",
                   help="build only these built-in FMUs (default: every one that exists in the FMI version asked for)")
    b.add_argument("--fmi", choices=("2", "3", "both"), default="2",
                   help="the FMI version: 2 (default; every FMU), 3 (the FMI 3.0 FMUs, <id>-fmi3-<hash>.fmu: "
                        "every Python component, on the same Python slave as its FMI 2.0 FMU, and the native "
                        "twins) or both")
    b.add_argument("--force", action="store_true", help="rebuild even when the cache is current")
    b.add_argument("--out", type=Path, help="also copy the built FMUs into this folder (FMI 3.0 ones as <id>.fmi3.fmu)")

    f = sub.add_parser("fmus", help="list the built-in FMUs and their variables", **command(
        "List the built-in FMUs with their parameters, inputs and outputs: type, start value, unit, bounds and "
        "allowed values, as their modelDescription.xml declares them (vector variables folded: u[1..8]).",
        ["orchestrator fmus", "orchestrator fmus QuadrotorPlant", "orchestrator fmus --json"],
        [(0, "listed"), (2, "no built-in FMU of that name (the message lists them), or bad input"),
         ("130", CTRL_C)]))
    f.add_argument("name", nargs="?", help="show only this FMU")
    f.add_argument("--json", action="store_true", help="machine-readable output")

    d = sub.add_parser("design", help="nested-saturation levels from roll/pitch/thrust bounds (Remark 3.2), "
                                      "with conditions (3.7)-(3.9) and (3.12) checked", **command(
        "Saturation levels M_i, L_i of the nested-saturation outer loop (3.6) (or its integral form (3.11)) from "
        "the roll, pitch and thrust bounds, as Remark 3.2 chooses them, with conditions (3.7)-(3.9), k2 > k1/4 "
        "and (3.12) checked for the gains.",
        ["orchestrator design --theta-max 22.918 --phi-max 25.011 --thrust-max 21.786 --gains 0.9 0.8",
         "orchestrator design --theta-max 20 --phi-max 20 --thrust-max 20 --levels 3 --gains 1 1 0.2 --json"],
        [(0, "every condition holds"), (1, "a condition fails (the report names it)"), (2, BAD_INPUT),
         ("130", CTRL_C)]))
    d.add_argument("--theta-max", type=float, required=True, metavar="DEG", help="pitch bound theta_m [deg]")
    d.add_argument("--phi-max", type=float, required=True, metavar="DEG", help="roll bound phi_m [deg]")
    d.add_argument("--thrust-max", type=float, required=True, metavar="N", help="thrust bound T_m [N]")
    d.add_argument("--mass", type=float, default=1.6, help="mass [kg] (default 1.6, Table 3.1)")
    d.add_argument("--g", type=float, default=9.8, help="gravity [m/s^2] (default 9.8)")
    d.add_argument("--b", type=float, default=0.1613, help="M_i = b L_(i+1), 0 < b < 1/(1+3 sqrt 3) (default 0.1613)")
    d.add_argument("--ratio", type=float, default=0.99, help="L = ratio M at every level (default 0.99)")
    d.add_argument("--levels", type=int, choices=(2, 3), default=2, help="2: (3.6); 3: integral form (3.11)")
    d.add_argument("--gains", type=float, nargs="+", metavar="K", help="k1 k2 [k3] to check k2 > k1/4 and (3.12)")
    d.add_argument("--per-axis", action="store_true", help="outer levels u_m per axis instead of all equal to "
                                                          "min u_m (Section 3.4 uses equal levels)")
    d.add_argument("--json", action="store_true", help="machine-readable output")

    from orchestrator.cli.lmi import register as register_lmi
    from orchestrator.cli.campaign import register as register_campaign
    from orchestrator.cli.export import register as register_export

    register_lmi(sub)
    register_campaign(sub)
    register_export(sub)
    from orchestrator.cli.serve import register as register_serve

    register_serve(sub)

    from orchestrator.analysis.plots import FIGURES, OVERLAYS

    pl = sub.add_parser("plot", help="draw the thesis figures of results folders into them, or several runs "
                                     "overlaid in one figure each", **command(
        "Draw the thesis figures of a results folder into it: " + ", ".join(f"{name}.png" for name in FIGURES)
        + " (each when its columns were recorded; what is skipped is noted on stderr). With --overlay, several "
        "runs in one figure per kind they share (" + ", ".join(OVERLAYS) + "); with --compare, the runs of a "
        "comparison file (scenarios/comparisons/), run first where missing or changed.",
        ["orchestrator plot results/section_3_4_hover",
         "orchestrator plot results/section_3_4_hover --only plane_p1p2 thrust",
         "orchestrator plot results/a results/b --overlay --label 'no predictor' --label predictor --out results/ab",
         "orchestrator plot --compare scenarios/comparisons/figure_4_13.yaml"],
        [(0, "figures written (a failed run is drawn with its status in the titles)"),
         (2, "bad input: not a results folder, nothing to plot, an unknown figure, a file of a figure's name that "
             "'orchestrator plot' did not write (it is never replaced)"), ("130", CTRL_C)]))
    pl.add_argument("results", type=Path, nargs="*", help="results folders written by 'orchestrator run'")
    pl.add_argument("--only", nargs="+", action="extend", metavar="NAME", choices=list(FIGURES),
                    help=f"draw only these figures, of {', '.join(FIGURES)} (overlays: {', '.join(OVERLAYS)})")
    pl.add_argument("--overlay", action="store_true",
                    help="draw the runs together, one figure per kind they share, with a legend, into --out")
    pl.add_argument("--label", action="append", metavar="TEXT",
                    help="legend label of a run in --overlay, once per folder in order (default: scenario names)")
    pl.add_argument("--compare", type=Path, metavar="FILE",
                    help="a comparison file (scenarios/comparisons/): run what is missing and draw its overlays")
    pl.add_argument("--rerun", action="store_true", help="with --compare: run every run again")
    pl.add_argument("--out", type=Path, metavar="DIR",
                    help="folder of the overlays (default: results/overlay; with --compare results/<file name>)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = None
    try:
        args = _parser().parse_args(argv)
        return {"run": _run, "build": _build, "fmus": _fmus, "plot": _plot, "design": _design,
                "lmi": _lmi, "campaign": _campaign, "report": _campaign,
                "export": lambda a: a.func(a), "serve": lambda a: a.func(a)}[args.command](args)
    except UserError as exc:
        print(f"{_prog(args)}: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:  # before or after the simulation (building FMUs, plotting)
        print(f"{_prog(args)}: interrupted by Ctrl-C", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `orchestrator fmus | head`: the reader has what it wanted
        _silence_stdout()
        return 128 + 13  # as a process ended by SIGPIPE
    except ModuleNotFoundError as exc:  # a core dependency or an extra's module that no require() call named
        from orchestrator.extras import missing_module_message

        message = missing_module_message(exc)
        if message is None:
            raise
        print(f"{_prog(args)}: error: {message}", file=sys.stderr)
        return 2


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that the interpreter's flush at exit does not fail again on the closed pipe
    (and print a traceback)."""
    import os

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def _prog(args) -> str:
    return "orchestrator" + (f" {args.command}" if args is not None else "")


def _verdict_text(summary: dict) -> str:
    """The flight's verdict for the one-line summary (quadrotor scenarios)."""
    v = summary.get("verdict")
    if not v or v["final_tracking_error_m"] is None:
        return ""
    return (f"; tracking error {v['final_tracking_error_m']:.3g} m at the end, largest distance "
            f"{v['max_distance_m']:.3g} m, largest tilt {v['max_tilt_deg']:.3g} deg")


def _run(args) -> int:
    from orchestrator.api import run
    from orchestrator.engine.observers import RealTimeSettings

    strict = {"--realtime-overrun-budget": args.realtime_overrun_budget,
              "--realtime-max-catch-up": args.realtime_max_catch_up}
    given = [name for name, value in strict.items() if value is not None]
    if given and args.realtime is None:
        raise UserError(f"{' and '.join(given)} paces nothing without --realtime: add --realtime [FACTOR]")
    realtime = None if args.realtime is None else RealTimeSettings(args.realtime, args.realtime_overrun_budget,
                                                                   args.realtime_max_catch_up)
    result = run(args.scenario, set=args.overrides, out=args.out or Path("results") / args.scenario.stem,
                 force=args.force, progress=args.progress, isolate=True, timeout=args.timeout, realtime=realtime)
    o = result.outcome
    s = result.summary
    # a paced run: what the pacing achieved, from the end of the first step (set-up and first step excluded)
    rtf = s["realtime"]["real_time_factor"] if "realtime" in s else s["real_time_factor"]
    print(f"{s['scenario']['name']}: {o.status} at t = {o.time:.6g} s after {o.steps} steps, "
          f"wall {o.wall_time:.3f} s" + (f", real-time factor {rtf:.1f}" if rtf else "") + _verdict_text(s))
    print(f"results: {result.out_dir}")
    from orchestrator.fmi.remote import describe_round_trips

    for line in describe_round_trips(s):
        print(line)
    if args.plot and result.out_dir is not None:
        try:
            _plot_folder(result.out_dir)
        except UserError as exc:  # nothing quadrotor-like to plot does not fail the run
            print(f"note: nothing plotted: {exc}", file=sys.stderr)
    if o.status in ("terminated", "stopped"):  # an FMU asked to end the simulation, or an event did: normal ends
        print(f"note: {o.reason}", file=sys.stderr)
        return 0
    if o.status != "completed":
        # "interrupted by SIGINT ...", "the wall-clock limit ...": the status as a prefix only where the reason
        # does not start with it already
        said = o.reason if o.reason.startswith(o.status) else f"{o.status}: {o.reason}"
        print(f"orchestrator run: {said}", file=sys.stderr)
        if o.traceback:
            print("the simulation process's last Python frames:\n  " + "\n  ".join(o.traceback[-12:]),
                  file=sys.stderr)
        if o.status == "interrupted":
            return 128 + (o.signal or 2)
        return EXIT_FAILED_RUN
    return 0


def _design(args) -> int:
    """Remark 3.2; exit 0 when every condition holds, 1 when one fails (the report says which)."""
    import math

    from fmus.models.outer_loop import design_nested_saturation

    if args.gains is not None and len(args.gains) != args.levels:
        raise UserError(f"--gains: {args.levels} levels need {args.levels} gains (k1 .. k{args.levels}), got "
                        f"{len(args.gains)}")
    try:
        design = design_nested_saturation(math.radians(args.theta_max), math.radians(args.phi_max),
                                          args.thrust_max, mass=args.mass, g=args.g, b=args.b, ratio=args.ratio,
                                          levels=args.levels, equal_levels=not args.per_axis, gains=args.gains)
    except ValueError as exc:
        raise UserError(f"design: {exc}") from None
    levels = {f"level {i + 1}": {"M": design.M[i].tolist(), "L": design.L[i].tolist()} for i in range(len(design.M))}
    if args.json:
        print(json.dumps({"u_m": None if design.u_m is None else design.u_m.tolist(), "b": design.b,
                          "a": float(design.a), "a_range": [float(x) for x in design.a_range], "levels": levels,
                          "ok": bool(design.ok),
                          "conditions": [{"name": c.name, "statement": c.statement, "lhs": float(c.lhs),
                                          "rhs": float(c.rhs), "holds": bool(c.holds)}
                                         for c in design.conditions]}, indent=2))
    else:
        print(f"u_m = {design.u_m.tolist()}  (Remark 3.2: g s_theta_m, g c_theta_m s_phi_m, T_m/m - g)")
        for name, lv in levels.items():
            print(f"{name}: M = {[round(x, 6) for x in lv['M']]}, L = {[round(x, 6) for x in lv['L']]}")
        print(f"b = {design.b:g}, a = {design.a:.6g} (admissible {design.a_range[0]:.6g} < a <= "
              f"{design.a_range[1]:.6g})")
        for c in design.conditions:
            print(f"  {c}")
        print("all conditions hold" if design.ok else
              "FAILED: " + ", ".join(c.name for c in design.conditions if not c.holds))
    return 0 if design.ok else EXIT_FAILED_RUN


def _campaign(args) -> int:
    from orchestrator.cli.campaign import run

    return run(args)


def _lmi(args) -> int:
    from orchestrator.cli.lmi import run

    return run(args)


def _plot(args) -> int:
    if args.compare is not None:
        if args.results or args.overlay or args.label or args.only:
            raise UserError("plot --compare takes the runs, labels and figures from its file: give no results "
                            "folders, --overlay, --label or --only with it")
        from orchestrator.api import compare

        return _with_notes(lambda: compare(args.compare, out=args.out, rerun=args.rerun, progress=None))
    if args.rerun:
        raise UserError("plot --rerun belongs to --compare FILE")
    if not args.results:
        raise UserError("plot: give a results folder (or several with --overlay), or --compare FILE")
    if args.overlay:
        from orchestrator.analysis.plots import plot_overlays

        out = args.out if args.out is not None else Path("results") / "overlay"
        return _with_notes(lambda: plot_overlays(args.results, out, labels=args.label, only=args.only))
    if args.label or args.out is not None:
        raise UserError("plot: --label and --out belong to --overlay (a single folder's figures go into it)")
    for folder in args.results:
        _plot_folder(folder, args.only)
    return 0


def _with_notes(draw) -> int:
    """Run ``draw`` (which returns the files written) with the plotter's notes on stderr; print the files."""
    import logging

    log = logging.getLogger("orchestrator.analysis.plots")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("note: %(message)s"))
    level = log.level
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    try:
        files = draw()
    finally:
        log.removeHandler(handler)
        log.setLevel(level)
    for path in files:
        print(path)
    return 0


def _plot_folder(folder: Path, only: list[str] | None = None) -> None:
    """Plot a results folder, print the files written; what was skipped goes to stderr as notes."""
    from orchestrator.analysis.plots import plot_results

    _with_notes(lambda: plot_results(folder, only=only))


def _build(args) -> int:
    import shutil

    from orchestrator.fmi.build import (FMI_VERSIONS, build_all, build_fmi3_fmu, build_fmu, builtin_components,
                                        fmi3_components)

    components = builtin_components()
    unknown = [n for n in args.names if n not in components]
    if unknown:
        raise UserError(f"build: no built-in FMU named {', '.join(map(repr, unknown))}; the built-in FMUs are "
                        f"{', '.join(sorted(components))}")
    fmi3_names = args.names or fmi3_components()
    if 3 in FMI_VERSIONS[args.fmi]:
        for name in set(fmi3_names) - set(fmi3_components()):  # refused before anything is built
            build_fmi3_fmu(name)
    results = []  # (FMI version, BuildResult)
    for version in FMI_VERSIONS[args.fmi]:
        if version == 2:
            built = ([build_fmu(components[n], force=args.force) for n in args.names] if args.names
                     else build_all(force=args.force))
        else:
            built = [build_fmi3_fmu(n, force=args.force) for n in fmi3_names]
        results += [(version, r) for r in built]
    for version, r in results:
        print(f"{r.model_identifier:<20} FMI {version}.0 {'built ' if r.rebuilt else 'cached'} {r.path}")
        if args.out:
            args.out.mkdir(parents=True, exist_ok=True)
            target = args.out / f"{r.model_identifier}{'.fmi3' if version == 3 else ''}.fmu"
            shutil.copy2(r.path, target)
    return 0


def _fmus(args) -> int:
    from orchestrator.fmi.build import builtin_components, builtin_fmu_path
    from orchestrator.fmi.fmu import load_model

    names = list(builtin_components())
    if args.name:
        if args.name not in names:
            from orchestrator.errors import did_you_mean
            raise UserError(f"no built-in FMU {args.name!r}{did_you_mean(args.name, names)}; built-in FMUs: "
                            f"{', '.join(names)}")
        names = [args.name]
    from orchestrator.fmi.build import NoCompilerError, implementations

    listing = {}
    for name in names:
        kind = implementations(name)
        about = {"implementation": kind.implementation, "python": kind.python, "native": kind.native,
                 "source_fmu": kind.source_fmu, "host_needs": kind.host_needs}
        try:
            model = load_model(builtin_fmu_path(name))
        except NoCompilerError as exc:
            if args.name:
                raise
            listing[name] = {"path": None, "not_built": str(exc), **about, "variables": []}
            continue
        listing[name] = {"path": str(model.path), "guid": model.guid, **about, "variables": [
            {"name": v.name, "causality": v.causality, "type": v.type, "variability": v.variability,
             "start": _start_text(v.type, v.start), "unit": v.unit, "min": v.min, "max": v.max,
             **({"exclusive_min": True} if v.exclusive_min else {}),
             **({"allowed": list(v.allowed)} if v.allowed else {}), "description": v.description}
            for v in model.variables.values()]}
    if args.json:
        print(json.dumps(listing, indent=2))
        return 0
    for name, info in listing.items():
        if info["path"] is None:
            print(f"{name}  (not built: {info['not_built']})")
            continue
        print(f"{name}  ({info['path']})")
        print(f"  {info['implementation']}; Python: {info['python'] or '-'}; native: {info['native'] or '-'}; "
              f"source FMU: {'yes' if info['source_fmu'] else 'no'}; a foreign host needs: {info['host_needs']}")
        sections = [(c, _listing_rows([v for v in info["variables"] if v["causality"] == c]))
                    for c in ("parameter", "input", "output")]
        every = [row for _, rows in sections for row in rows]
        # one set of columns per FMU, as wide as its longest entries: long names do not push the rest out of line
        widths = [max((len(row[i]) for row in every), default=0) for i in range(3)]
        for causality, rows in sections:
            if rows:
                print(f"  {causality}s:")
                for row in rows:
                    print("    " + "  ".join(cell.ljust(w) for cell, w in zip(row[:3], widths)) + "  " + row[3])
    return 0


def _number_text(value: float) -> str:
    """The shortest text that reads back as the same float64 (FMI 2.0's fmi2Real is a C double): 9.8, not the
    9.800000000000001 that pythonfmu writes into modelDescription.xml (16 significant digits, the same double)."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _start_text(type_name: str, start: str | None) -> str | None:
    if start is None or type_name != "Real":
        return start
    try:
        return _number_text(float(start))
    except ValueError:  # not a number: shown as the model description has it
        return start


def _listing_rows(variables: list[dict]) -> list[tuple[str, str, str, str]]:
    """(name, type, '= start', description and declared unit/bounds) per variable, vectors folded into one row:
    'u[1..8]', with no start (each element has its own)."""
    import re

    rows: list[tuple[str, str, str, str]] = []
    groups: dict[str, list[dict]] = {}
    for v in variables:
        m = re.match(r"^(.+)\[([\d,]+)\]$", v["name"])
        groups.setdefault(m.group(1) if m else v["name"], []).append(v)
    for base, vs in groups.items():
        first = vs[0]
        if len(vs) == 1 and first["name"] == base:
            shown = base
            start = "" if first["start"] is None else "= " + (first["start"] or '""')  # '""': an empty String
        else:
            shown, start = f"{base}[{vs[0]['name'][len(base) + 1:-1]}..{vs[-1]['name'][len(base) + 1:-1]}]", ""
        rows.append((shown, first["type"], start, f"{first['description']}{_declared(first)}"))
    return rows


def _declared(v: dict) -> str:
    """' [m, >= 0]': the unit and bounds a variable declares, for the listing."""
    parts = [v["unit"]] if v.get("unit") else []
    lo, hi = v.get("min"), v.get("max")
    lo_text = None if lo is None else _number_text(lo)
    hi_text = None if hi is None else _number_text(hi)
    if lo is not None and hi is not None:
        parts.append(f"{lo_text}{' <' if v.get('exclusive_min') else ' <='} x <= {hi_text}")
    elif lo is not None:
        parts.append(f"{'>' if v.get('exclusive_min') else '>='} {lo_text}")
    elif hi is not None:
        parts.append(f"<= {hi_text}")
    if v.get("allowed"):
        parts.append(" | ".join(v["allowed"]))
    return f"  [{', '.join(parts)}]" if parts else ""

