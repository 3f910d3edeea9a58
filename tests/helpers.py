"""Shared test helpers."""
import os
import sys
from pathlib import Path


def run_cli(*args: str, cwd: Path | None = None):
    """Run the orchestrator CLI in a subprocess (real exit code, real stderr)."""
    import subprocess

    return subprocess.run([sys.executable, "-m", "orchestrator.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=os.environ.copy(), timeout=300)
