"""``orchestrator export SCENARIO --format ssp OUT.ssp | --format osp OUTDIR``: a scenario resolved and written
for other hosts by orchestrator/exchange/ssp_export.py, never over a file this tool did not write."""
from __future__ import annotations

import argparse
import sys
import zipfile
from pathlib import Path

from orchestrator.errors import UserError
from orchestrator.exchange.ssp_export import ALGORITHM_NOTE, FORMATS, ExportSystem, plan, write_osp, write_ssp


def export(scenario: str | Path, fmt: str, out: str | Path, *, overrides: list[str] | None = None,
           force: bool = False) -> ExportSystem:
    """Export a scenario (file, with --set overrides) as SSP (``out`` a .ssp file) or OSP (``out`` a folder)."""
    from orchestrator.scenario.schema import load_scenario
    from orchestrator.scenario.system import resolve

    if fmt not in FORMATS:
        raise UserError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    out = Path(out)
    _check_out(out, fmt, force)
    system = resolve(load_scenario(scenario, overrides))
    exported = plan(system)
    out.parent.mkdir(parents=True, exist_ok=True)
    (write_ssp if fmt == "ssp" else write_osp)(exported, out)
    return exported


def _check_out(out: Path, fmt: str, force: bool) -> None:
    if fmt == "ssp" and out.suffix.lower() != ".ssp":
        raise UserError(f"{out}: an SSP export is a file named *.ssp")
    if out.is_symlink():
        raise UserError(f"{out} is a symbolic link; give another output path")
    if not out.exists():
        return
    if not force:
        raise UserError(f"{out} already exists; use --force to replace it")
    if fmt == "ssp" and not _is_our_ssp(out):
        raise UserError(f"{out} exists and is not an SSP archive written by this tool; --force replaces only an "
                        f"earlier export")
    if fmt == "osp":
        entries = sorted(p.name for p in out.iterdir()) if out.is_dir() else None
        if entries is None or "OspSystemStructure.xml" not in entries or any(
                not (e == "OspSystemStructure.xml" or e.endswith(".fmu")) for e in entries):
            raise UserError(f"{out} exists and does not look like an earlier OSP export (only "
                            f"OspSystemStructure.xml and .fmu files); --force replaces only such a folder")


def _is_our_ssp(path: Path) -> bool:
    from lxml import etree

    from orchestrator.files import check_regular
    from orchestrator.fmi.fmu import MAX_ARCHIVE_BYTES
    from orchestrator.exchange.ssp_import import MAX_XML_BYTES

    try:
        check_regular(path, MAX_ARCHIVE_BYTES, "SSP archive")  # a FIFO would block the open, /dev/zero never end
        with zipfile.ZipFile(path) as z:
            if z.getinfo("SystemStructure.ssd").file_size > MAX_XML_BYTES:  # ours are kilobytes
                return False
            root = etree.fromstring(z.read("SystemStructure.ssd"))
    except (UserError, OSError, KeyError, zipfile.BadZipFile, etree.XMLSyntaxError):
        return False
    return (root.get("generationTool") or "").startswith("quadrotor-cosim")


def register(subparsers) -> None:
    """Add ``export`` to an argparse subparsers object (orchestrator/cli/__init__.py)."""
    from orchestrator.cli.help import BAD_INPUT, CTRL_C, SCENARIO_SET_HELP, command

    e = subparsers.add_parser("export", help="write a scenario as an SSP file (SSP 2.0 with FMI 3.0 components) "
                                             "or an OSP (libcosim) folder",
                              **command("Export a scenario for other co-simulation hosts: an SSP 1.0 archive (SSP "
                                        "2.0 with FMI 3.0 components; orchestrator run reads it back) or an OSP "
                                        "system structure with its FMUs for libcosim / cosim-cli; delayed "
                                        "connections go through DelayLine FMUs.",
                                        ["orchestrator export scenarios/chapter3/section_3_4_hover.yaml hover.ssp "
                                         "--format ssp",
                                         "orchestrator export scenarios/chapter3/section_3_4_hover.yaml hover_osp "
                                         "--format osp --set stop_time=5"],
                                        [(0, "exported (warnings on stderr name what the other host does "
                                             "differently)"), (2, BAD_INPUT + "; OUT exists without --force"),
                                         ("130", CTRL_C)]))
    e.add_argument("scenario", type=Path, help="scenario YAML file")
    e.add_argument("out", type=Path, help="OUT.ssp (--format ssp) or a folder (--format osp)")
    e.add_argument("--format", dest="format", required=True, metavar="ssp|osp",
                   help="ssp: SSP 1.0 archive (2.0 with FMI 3.0 components); osp: OspSystemStructure.xml and the "
                        "FMUs, for libcosim / cosim-cli")
    e.add_argument("--force", action="store_true", help="replace an earlier export at OUT")
    e.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help=SCENARIO_SET_HELP)
    e.set_defaults(func=run)


def run(args) -> int:
    try:
        exported = export(args.scenario, args.format, args.out, overrides=args.overrides, force=args.force)
    except UserError as exc:
        print(f"orchestrator export: error: {exc}", file=sys.stderr)
        return exc.exit_code
    lines = sum(1 for c in exported.components if c.delay is not None)
    print(f"{exported.name}: {len(exported.components) - lines} components"
          + (f" and {lines} DelayLine FMU(s) for the delayed connections" if lines else "")
          + f", {len(exported.connections)} connections -> {args.out}")
    print(f"note: {ALGORITHM_NOTE}" + (f" (this scenario's algorithm is {exported.algorithm})"
                                       if exported.algorithm != "jacobi" else ""))
    for warning in exported.warnings():
        print(f"orchestrator export: warning: {warning}", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orchestrator")
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
