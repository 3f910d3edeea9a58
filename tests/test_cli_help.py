"""Every command's --help: a description, examples that parse, the exit codes, non-empty help on each option.

The parsers are the one source of the CLI reference (docs/reference/cli.md is generated from them), so these
properties are checked on the parsers themselves, walked from the top-level one.
"""
import argparse
import importlib.metadata
import re
import shlex
import subprocess
import sys

import pytest

from orchestrator.analysis import plots
from orchestrator.cli import _parser, main


def _commands(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    """(path, parser) of the top-level parser and every sub-command's, depth first."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _commands(sub, path + (name,))


COMMANDS = list(_commands(_parser()))
IDS = [" ".join(path) or "orchestrator" for path, _ in COMMANDS]


def _section(epilog: str, title: str) -> list[str]:
    """The indented lines under ``title:`` in an epilog."""
    lines = epilog.splitlines()
    start = lines.index(f"{title}:") + 1
    out = []
    for line in lines[start:]:
        if not line.startswith("  "):
            break
        out.append(line.strip())
    return out


def test_every_command_is_walked():
    names = {" ".join(path) for path, _ in COMMANDS}
    assert {"run", "build", "fmus", "design", "plot", "export", "serve", "report", "campaign run",
            "campaign report", "lmi known-delay", "lmi margin", "lmi check-thesis-gains"} <= names
    assert len(COMMANDS) >= 20


@pytest.mark.parametrize("path, parser", COMMANDS, ids=IDS)
def test_description_examples_and_exit_codes(path, parser):
    assert parser.description and len(parser.description) > 40
    epilog = parser.epilog or ""
    examples = _section(epilog, "examples")
    assert examples, f"{parser.prog}: no examples"
    codes = [line.split()[0] for line in _section(epilog, "exit codes") if re.match(r"\d", line)]
    assert "0" in codes and "2" in codes, f"{parser.prog}: exit codes {codes}"
    for example in examples:  # each example is a command line of this command that the parser accepts
        words = shlex.split(example)
        assert words[0] == "orchestrator" and tuple(words[1:1 + len(path)]) == path, example
        _parser().parse_args(words[1:])  # SystemExit (exit 2) when it does not parse


@pytest.mark.parametrize("path, parser", COMMANDS, ids=IDS)
def test_every_option_has_help(path, parser):
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)) or action.help == argparse.SUPPRESS:
            continue
        assert action.help and action.help.strip(), f"{parser.prog} {'/'.join(action.option_strings) or action.dest}"
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                assert choice.help and choice.help.strip(), f"{parser.prog} {choice.dest}"


def test_signal_exit_codes_where_signals_are_handled():
    """run and campaign run turn SIGINT / SIGTERM / SIGHUP into 130 / 143 / 129 (tests/test_run_isolation.py,
    tests/test_host_hardening.py); their help says so."""
    helps = {" ".join(path): parser.epilog for path, parser in COMMANDS}
    for name in ("run", "campaign run"):
        assert re.search(r"^  130 / 143 / 129 ", helps[name], re.MULTILINE), name
    assert "1 " in "\n".join(_section(helps["run"], "exit codes"))


def test_set_help_names_top_level_and_channel_keys_everywhere():
    seen = []
    for path, parser in COMMANDS:
        for action in parser._actions:
            if "--set" in action.option_strings:
                seen.append(" ".join(path))
                assert "stop_time" in action.help and "channels." in action.help, parser.prog
    assert {"run", "export", "serve"} <= set(seen)


def test_run_help_says_ssp_files_work():
    run = dict((" ".join(p), parser) for p, parser in COMMANDS)["run"]
    scenario = next(a for a in run._actions if a.dest == "scenario")
    assert "SSP" in run.description and ".ssp" in scenario.help
    assert "[--plot]" in run.format_usage()


def test_plot_only_offers_every_figure_plots_draws():
    plot = dict((" ".join(p), parser) for p, parser in COMMANDS)["plot"]
    only = next(a for a in plot._actions if "--only" in a.option_strings)
    assert list(only.choices) == list(plots.FIGURES)
    assert "image_points" in only.choices and len(only.choices) == 7  # the seventh, Figure 4.8, was left out
    for name in plots.FIGURES:
        assert name in only.help and f"{name}.png" in plot.description


def test_plot_only_refuses_an_unknown_figure(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["plot", "results/x", "--only", "thrusts"])
    assert exc.value.code == 2
    assert "invalid choice: 'thrusts'" in capsys.readouterr().err


def test_version_is_the_installed_package_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out == f"orchestrator {importlib.metadata.version('quadrotor-cosim')}\n"


def test_version_from_the_command_line():
    proc = subprocess.run([sys.executable, "-m", "orchestrator.cli", "--version"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0 and proc.stdout.split() == ["orchestrator",
                                                            importlib.metadata.version("quadrotor-cosim")]
