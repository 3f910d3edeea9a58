"""Test FMU: y = u, until the step that reaches ``at`` (s), where it misbehaves as ``how`` says.

Used by the campaign hardening tests (tests/test_campaign_hardening.py): FMUs that hang in ``do_step`` must be
killed by the campaign's ``run_timeout``, FMUs that take their process down must be recorded as failed runs.
``how``: "sleep" (time.sleep, releases the GIL), "spin" (a Python busy loop), "regex" (a catastrophically
backtracking regular expression: hangs in C while holding the GIL, so no Python thread of the process runs),
"exit" (os._exit(3)), "segfault" (reads address 0), "abort" (SIGABRT), "raise" (an exception: the FMU reports
fmi2Fatal, an ordinary failed run), anything else: behave. ``signal_file``, when given, is created just before it
misbehaves, so that a test can wait for the hang itself instead of guessing how long reaching it takes.
"""
import ctypes
import os
import re
import time

from fmus.shell import FmuShell


class QcsTestMisbehaving(FmuShell):
    description = "Test FMU: echo y = u, then hang or crash at a given time"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.add_parameter("at", -1.0, "misbehave in the step that reaches this time (negative: never)")
        self.add_parameter("how", "sleep", "sleep | spin | regex | exit | segfault | abort | raise")
        self.add_parameter("signal_file", "", "a file to create just before misbehaving (empty: none)")
        self.u = self.add_vector_input("u", 1, "input")
        self.y = self.add_vector_output("y", 1, "echo of u (direct feedthrough)", depends_on=["u"])

    def initialize(self):
        self.y[0] = self.u[0]

    def step(self, current_time, step_size):
        t = current_time + step_size
        if self.at >= 0 and t >= self.at - 1e-12:
            self._misbehave()
        self.y[0] = self.u[0]

    def _misbehave(self):
        if self.signal_file:
            open(self.signal_file, "w").close()
        if self.how == "sleep":
            time.sleep(1e9)
        elif self.how == "spin":
            while True:
                pass
        elif self.how == "regex":
            re.match(r"(a+)+$", "a" * 64 + "b")
        elif self.how == "exit":
            os._exit(3)
        elif self.how == "segfault":
            ctypes.string_at(0)
        elif self.how == "abort":
            os.abort()
        elif self.how == "raise":
            raise RuntimeError(f"misbehaving FMU asked to raise at t={self.at}")
