"""Errors the CLI turns into a one-paragraph message (exit code 2 for bad input, 1 for a failed run)."""
from __future__ import annotations

import difflib
from typing import Iterable


class UserError(Exception):
    """Bad input from the user: a scenario, a parameter, an FMU path, a CLI flag. Exit code 2."""

    exit_code = 2


class InputFileError(UserError, ValueError):
    """A file the user named cannot be read as what it should be (missing, not a regular file, too large); a
    ValueError too, so that a reader's caller that names the scenario key (ValueError -> ScenarioError) does."""


class ScenarioError(UserError):
    """A problem at a key of a scenario file; the message names the file, the key path and the line."""

    def __init__(self, file: str, key: str, problem: str, line: int | None = None):
        self.file, self.key, self.problem, self.line = file, key, problem, line
        where = f"{file}:{line}" if line else file
        super().__init__(f"{where}: {key}: {problem}" if key else f"{where}: {problem}")


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """' (did you mean 'x'?)' for the closest candidates, or ''."""
    matches = difflib.get_close_matches(name, list(candidates), n=3, cutoff=0.6)
    if not matches:
        return ""
    return " (did you mean " + " or ".join(repr(m) for m in matches) + "?)"
