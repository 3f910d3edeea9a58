"""What every parser of the command line shares: usage errors that exit 2 with one paragraph, and argument types."""
from __future__ import annotations

import argparse
import sys


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse's own usage errors: exit 2 with a one-line hint, as ours
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def positive_number(what: str, *, or_zero: bool = False, largest: float = float("inf")):
    """An argparse type: a positive finite number (``or_zero``: or 0; at most ``largest``), with ``what`` it is in
    the message ("seconds", ...)."""
    import math

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not ((value > 0 or (or_zero and value == 0)) and value <= largest and math.isfinite(value)):
            kind = "a finite number >= 0" if or_zero else "a positive finite number"
            bound = f" up to {largest:g}" if math.isfinite(largest) else ""
            raise argparse.ArgumentTypeError(f"expected {kind}{bound} ({what}), got {text!r}")
        return value

    return parse
