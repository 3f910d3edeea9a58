"""The README is the front door: short, every link leads somewhere, every command it shows can be run as shown."""
import re
import shlex
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
MAX_README_BYTES = 10_000
MAX_FIGURE_BYTES = 150_000

# The docs site's pages as the project agreed them: until the site itself is in the tree (mkdocs.yml), the README
# may link to these and only these; once it is, every link must reach a file.
AGREED_DOCS_PAGES = {
    "docs/index.md", "docs/tutorial/first-flight.md", "docs/benchmarks.md",
    *(f"docs/how-to/{n}.md" for n in ("lossy-vicon-link", "slow-vicon-link", "wind-gust", "sensor-fault",
                                       "delay-margin-campaign", "monte-carlo-campaign", "export-libcosim",
                                       "remote-component", "px4-in-the-loop", "scenario-variants")),
    *(f"docs/explanation/{n}.md" for n in ("stepping", "channels", "events", "stability-criteria", "thesis-notes",
                                           "reproducibility", "architecture")),
    *(f"docs/reference/{n}.md" for n in ("cli", "scenario-schema", "campaign-schema", "fmus", "wire-formats",
                                         "python-api")),
}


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
    site_present = (ROOT / "mkdocs.yml").is_file()
    missing = [link for link in links if not (ROOT / link).exists()
               and (site_present or link not in AGREED_DOCS_PAGES)]
    assert not missing, f"README links to files that do not exist: {missing}"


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
