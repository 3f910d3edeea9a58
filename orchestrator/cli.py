"""The `orchestrator` command line. Bad input exits 2 with one paragraph and no traceback; a failed run
exits 1 after writing what it recorded."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import UserError

EXIT_FAILED_RUN = 1


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own usage errors: exit 2 with a one-line hint, as ours
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="orchestrator", description="Co-simulation of the quadrotor FMUs with explicit "
                                                  "communication delays.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    r = sub.add_parser("run", help="run a scenario file and write a results folder")
    r.add_argument("scenario", type=Path, help="scenario YAML file")
    r.add_argument("--out", type=Path, help="results folder (default: results/<scenario file name>)")
    r.add_argument("--force", action="store_true", help="replace the contents of an existing results folder")
    r.add_argument("--set", dest="overrides", action="append", default=[], metavar="COMP.NAME=VALUE",
                   help="override a parameter or start value (YAML value), repeatable")
    r.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="always show the progress bar (default: when stderr is a terminal)")
    r.add_argument("--no-progress", dest="progress", action="store_false")

    b = sub.add_parser("build", help="build every component FMU into the cache (only what changed)")
    b.add_argument("--force", action="store_true", help="rebuild even when the cache is current")
    b.add_argument("--out", type=Path, help="also copy the built FMUs into this folder")

    f = sub.add_parser("fmus", help="list the built-in FMUs and their variables")
    f.add_argument("name", nargs="?", help="show only this FMU")
    f.add_argument("--json", action="store_true", help="machine-readable output")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return {"run": _run, "build": _build, "fmus": _fmus}[args.command](args)
    except UserError as exc:
        print(f"orchestrator {args.command}: error: {exc}", file=sys.stderr)
        return exc.exit_code


def _run(args) -> int:
    from .run import run_scenario

    result = run_scenario(args.scenario, out=args.out, force=args.force, overrides=args.overrides,
                          progress=args.progress)
    o = result.outcome
    s = result.summary
    rtf = s["real_time_factor"]
    print(f"{result.system.scenario.name}: {o.status} at t = {o.time:.6g} s after {o.steps} steps, "
          f"wall {o.wall_time:.3f} s" + (f", real-time factor {rtf:.1f}" if rtf else ""))
    print(f"results: {result.out_dir}")
    if o.status != "completed":
        print(f"orchestrator run: {o.status}: {o.reason}", file=sys.stderr)
        return 130 if o.status == "interrupted" else EXIT_FAILED_RUN
    return 0


def _build(args) -> int:
    import shutil

    from .build import build_all

    for r in build_all(force=args.force):
        print(f"{r.model_identifier:<20} {'built ' if r.rebuilt else 'cached'} {r.path}")
        if args.out:
            args.out.mkdir(parents=True, exist_ok=True)
            target = args.out / f"{r.model_identifier}.fmu"
            shutil.copy2(r.path, target)
    return 0


def _fmus(args) -> int:
    from .build import builtin_components, builtin_fmu_path
    from .fmu import load_model

    names = list(builtin_components())
    if args.name:
        if args.name not in names:
            from .errors import did_you_mean
            raise UserError(f"no built-in FMU {args.name!r}{did_you_mean(args.name, names)}; built-in FMUs: "
                            f"{', '.join(names)}")
        names = [args.name]
    listing = {}
    for name in names:
        model = load_model(builtin_fmu_path(name))
        listing[name] = {"path": str(model.path), "guid": model.guid, "variables": [
            {"name": v.name, "causality": v.causality, "type": v.type, "variability": v.variability,
             "start": v.start, "description": v.description} for v in model.variables.values()]}
    if args.json:
        print(json.dumps(listing, indent=2))
        return 0
    for name, info in listing.items():
        print(f"{name}  ({info['path']})")
        for causality in ("parameter", "input", "output"):
            vs = [v for v in info["variables"] if v["causality"] == causality]
            if vs:
                print(f"  {causality}s:")
                for v in _compress(vs):
                    print(f"    {v}")
    return 0


def _compress(variables: list[dict]) -> list[str]:
    """One line per variable, vectors folded: 'u[1..8]  Real  input vector'."""
    import re

    out: list[str] = []
    groups: dict[str, list[dict]] = {}
    order: list[str] = []
    for v in variables:
        m = re.match(r"^(.+)\[([\d,]+)\]$", v["name"])
        base = m.group(1) if m else v["name"]
        if base not in groups:
            order.append(base)
        groups.setdefault(base, []).append(v)
    for base in order:
        vs = groups[base]
        first = vs[0]
        if len(vs) == 1 and first["name"] == base:
            start = f" = {first['start']}" if first["start"] is not None else ""
            out.append(f"{base:<14} {first['type']:<8}{start:<10} {first['description']}")
        else:
            out.append(f"{base}[{vs[0]['name'][len(base) + 1:-1]}..{vs[-1]['name'][len(base) + 1:-1]}]".ljust(15)
                       + f"{first['type']:<8}{'':<10} {first['description']}")
    return out


if __name__ == "__main__":
    sys.exit(main())
