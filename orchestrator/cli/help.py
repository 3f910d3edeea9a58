"""The texts of the command line's help, shared by every command's parser (orchestrator/cli/__init__.py and the
``register`` functions it calls). The parsers are the one source of the CLI reference (docs/reference/cli.md
is generated from them), so what a command does, its examples and its exit codes live in its parser:
``description=``, ``epilog=`` (built here) and each option's ``help=``.
"""
from __future__ import annotations

import argparse
import textwrap

BAD_INPUT = ("bad input: a scenario, campaign or results file, a parameter, a flag (one paragraph naming the file, "
             "key and what was expected), or an optional package the command needs is not installed (the message "
             "names the extra to install)")
CTRL_C = "interrupted by Ctrl-C (SIGINT)"
#: `orchestrator run` and `campaign run` handle SIGINT, SIGTERM and SIGHUP and keep what was recorded
SIGNALS = ("130 / 143 / 129", "interrupted by SIGINT (Ctrl-C) / SIGTERM / SIGHUP; what was recorded is kept")

#: every --set that edits a scenario file (run, export): the same rules (orchestrator/scenario/schema.py, set_value)
SCENARIO_SET_HELP = (
    "override a value of the scenario, repeatable; VALUE is YAML. COMP.NAME=VALUE: a parameter of a component, "
    "or its start value when the scenario lists NAME under start (outer.k1=[1,1,1], plant.p0=[0,0,-1]); "
    "KEY=VALUE: a top-level key (stop_time=5, base_step=0.005, seed=3, algorithm=gauss-seidel, ...); "
    "channels.NAME.KEY=VALUE: a key of a named channel (channels.vicon_radio.loss.rate=0.1); "
    "divergence.CRITERION=VALUE: one divergence criterion (divergence.distance=50)")


WIDTH = 96  # the descriptions and epilogs are laid out here, not by argparse (it would join the example lines)


def paragraph(text: str) -> str:
    """A description laid out for the raw formatter the commands use."""
    return textwrap.fill(text, WIDTH)


def command(description: str, examples: list[str], exit_codes: list[tuple[int | str, str]]) -> dict:
    """The keyword arguments of ``add_parser`` for a command: its description, and an epilog with the examples
    (one command line each, never wrapped: they are for copying) and the exit codes."""
    width = max(len(str(code)) for code, _ in exit_codes)
    lines = ["examples:", *(f"  {example}" for example in examples), "", "exit codes:"]
    for code, meaning in exit_codes:
        lines.append(textwrap.fill(meaning, WIDTH, initial_indent=f"  {str(code):<{width}}  ",
                                   subsequent_indent=" " * (width + 4)))
    return {"description": paragraph(description), "epilog": "\n".join(lines),
            "formatter_class": argparse.RawDescriptionHelpFormatter}
