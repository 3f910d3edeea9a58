"""``python -m orchestrator.cli ARGS`` == ``orchestrator ARGS`` (the console script)."""
import sys

from orchestrator.cli import main

if __name__ == "__main__":
    sys.exit(main())
