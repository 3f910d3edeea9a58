"""The README is the front door: short, every link leads somewhere, every command it shows can be run as shown."""
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.test_examples import K1, K2, _linear_delay_margin

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
MAX_README_BYTES = 10_000
MAX_FIGURE_BYTES = 150_000



def _text() -> str:
    return README.read_text(encoding="utf-8")


def _section(title: str) -> str:
    text = _text()
    start = text.index(f"\n## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:] if end < 0 else text[start:end]


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


def _relative_links(text: str) -> list[str]:
    targets = re.findall(r"!?\[[^\]]*\]\(([^)\s]+)\)", text)
    return [t.split("#", 1)[0] for t in targets if not re.match(r"[a-z]+:", t) and not t.startswith("#")]


def test_readme_is_at_most_10_kb():
    size = README.stat().st_size
    assert size <= MAX_README_BYTES, f"README.md is {size} bytes; the front door stays under {MAX_README_BYTES}"


def test_every_relative_link_points_at_an_existing_file():
    links = _relative_links(_text())
    assert len(links) >= 20, links  # the figure, the examples and the docs tree
    missing = [link for link in links if not (ROOT / link).exists()]
    assert not missing, f"README links to files that do not exist: {missing}"
    for part in ("docs/tutorial/", "docs/how-to/", "docs/explanation/", "docs/reference/", "docs/benchmarks.md"):
        assert any(link.startswith(part) for link in links), f"the README links into no page of {part}"


def test_the_figure_is_a_small_png_of_a_hover_run():
    figures = [link for link in _relative_links(_text()) if link.endswith(".png")]
    assert figures == ["docs/assets/section_3_4_hover_positions.png"]
    data = (ROOT / figures[0]).read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    assert len(data) < MAX_FIGURE_BYTES


def _commands(text: str) -> list[list[str]]:
    return [shlex.split(line, comments=True) for block in _blocks(text, "sh") for line in block.splitlines()
            if line.strip() and not line.lstrip().startswith("#")]


def test_the_fresh_machine_commands_are_those_ci_runs():
    blocks = _blocks(_section("On a fresh machine"), "sh")
    assert blocks[0].strip() == ("python3 -m venv .venv && . .venv/bin/activate && pip install . && "
                                 "orchestrator run scenarios/chapter3/section_3_4_hover.yaml --plot")
    ci_lines = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    first_pass = next(line for line in ci_lines if line.startswith("python3 -m venv"))
    assert blocks[1].strip() == first_pass


def test_every_shell_command_names_only_files_that_exist():
    named = [word for words in _commands(_text()) for word in words
             if re.search(r"\.(ya?ml|ssp)$", word)]
    quickstart = [word for words in _commands(_section("Quickstart")) for word in words
                  if re.search(r"\.(ya?ml|ssp)$", word)]
    # the hover, its lossy variant and the campaign: what the quickstart is about
    assert {"scenarios/chapter3/section_3_4_hover.yaml", "examples/hover_lossy_vicon.yaml",
            "examples/hover_lossy_vicon_margin.yaml"} <= set(quickstart)
    missing = [word for word in named if not (ROOT / word).is_file()]
    assert not missing, f"README commands name files that do not exist: {missing}"


def test_the_quickstart_shows_the_variant_file_as_it_is():
    shown = yaml.safe_load(_blocks(_section("Quickstart"), "yaml")[0])
    shipped = yaml.safe_load((ROOT / "examples" / "hover_lossy_vicon.yaml").read_text(encoding="utf-8"))
    assert shown == shipped


def test_the_python_session_names_files_that_exist():
    (session,) = _blocks(_section("Quickstart"), "python")
    compile(session, "README.md", "exec")
    named = re.findall(r"\"([^\"]+\.ya?ml)\"", session)
    assert len(named) == 3 and all((ROOT / name).is_file() for name in named), named


def _quickstart_steps() -> list[tuple[str, list[str]]]:
    """The quickstart's shell commands in order, each with the lines of the output block shown after it."""
    steps: list[tuple[str, list[str]]] = []
    for language, body in re.findall(r"^```(\w+)\n(.*?)^```", _section("Quickstart"), flags=re.S | re.M):
        if language == "sh":
            steps += [(line, []) for line in body.splitlines() if line.strip()]
        elif language == "text":
            steps[-1][1].extend(line for line in body.splitlines() if line.strip() != "...")
    return steps


def _stable(line: str) -> str:
    """A printed line without what depends on the machine: wall times, rates, the worker count."""
    line = re.sub(r"wall [0-9.]+ s", "wall _ s", line)
    line = re.sub(r"real-time factor [0-9.]+", "real-time factor _", line)
    return re.sub(r"on \d+ worker\(s\)", "on _ worker(s)", line)


def _copy_of_the_checkout(tmp_path: Path) -> Path:
    for folder in ("scenarios", "examples"):
        shutil.copytree(ROOT / folder, tmp_path / folder, ignore=shutil.ignore_patterns("results", "__pycache__"))
    return tmp_path


def _shell(command: str, cwd: Path) -> str:
    env = {**os.environ, "MPLBACKEND": "Agg", "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(command, shell=True, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{command!r} exited {done.returncode}:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def _run_steps(steps, cwd: Path) -> None:
    for command, shown in steps:
        printed = [_stable(line) for line in _shell(command, cwd).splitlines()]
        for line in shown:
            assert _stable(line) in printed, f"{command!r} no longer prints {line!r}; it printed {printed}"


@pytest.mark.slow
def test_the_quickstart_commands_on_the_shipped_hover_print_what_the_readme_shows(tmp_path):
    steps = [step for step in _quickstart_steps() if "examples/" not in step[0]]
    assert len(steps) == 3  # the hover, the changed gain, the overlay
    _run_steps(steps, _copy_of_the_checkout(tmp_path))
    assert (tmp_path / "results" / "overlay" / "positions.png").is_file()


@pytest.mark.slow
def test_the_quickstart_commands_on_the_examples_print_what_the_readme_shows(tmp_path):
    steps = [step for step in _quickstart_steps() if "examples/" in step[0]]
    assert len(steps) == 2  # the lossy Vicon hover, its margin
    _run_steps(steps, _copy_of_the_checkout(tmp_path))
    margins = (tmp_path / "results" / "campaigns" / "hover_lossy_vicon_margin" / "report" / "margins.csv")
    assert margins.is_file()


@pytest.mark.slow
def test_the_python_session_prints_what_its_comments_say(tmp_path):
    (session,) = _blocks(_section("Quickstart"), "python")
    cwd = _copy_of_the_checkout(tmp_path)
    (cwd / "session.py").write_text(session, encoding="utf-8")
    printed = _shell(f"{shlex.quote(sys.executable)} session.py", cwd)
    loss_rate = float(re.search(r"^([0-9.]+)$", printed, re.M).group(1))
    margin = float(re.search(r"delay margin ([0-9.]+) s", printed).group(1))
    said = re.findall(r"# ([0-9.]+)(?: s)?[:,]", session)
    assert said == [f"{loss_rate:.3f}", f"{margin:g}"]
    assert 0.5 * _linear_delay_margin(K1, K2) < margin < _linear_delay_margin(K1, K2)
