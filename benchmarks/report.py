"""Shared output of the benchmarks: the report as JSON on stdout, and into a file when asked."""
from __future__ import annotations

import json
from pathlib import Path


def emit(report: dict, json_path: Path | None) -> int:
    text = json.dumps(report, indent=2)
    print(text)
    if json_path:
        json_path.write_text(text + "\n")
    return 0
