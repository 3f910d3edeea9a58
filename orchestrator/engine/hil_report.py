"""How the answers of a MAVLink autopilot went, for summary.json's "hil" entry: the MavlinkBridge components'
statistics outputs (fmus/components/mavlink_bridge_fmu.py, STATISTICS) read when the run ends, failed or not,
before the instances are closed, and the warnings the bridges logged (a nearly full serial link at the first
step, clamped commands), printed as they are seen, after the first step and at the end."""
from __future__ import annotations

import sys

from typing import TYPE_CHECKING

from orchestrator.engine.master import Outcome

if TYPE_CHECKING:
    from orchestrator.engine.master import Master

BRIDGE = "MavlinkBridge"
#: output -> summary key; the counters are integers in the summary
STATISTICS = {"commands_applied": "commands_applied", "command_rate": "command_rate_hz",
              "command_age_mean": "command_age_mean_s", "command_age_max": "command_age_max_s",
              "answers_missed": "answers_missed", "longest_hold": "longest_hold", "answers_stale": "answers_stale",
              "answers_dropped": "answers_dropped", "commands_clamped": "commands_clamped"}
_COUNTS = {"commands_applied", "answers_missed", "longest_hold", "answers_stale", "answers_dropped",
           "commands_clamped"}


class HilReport:
    """An observer that looks only at the end: per bridge, mode and the statistics (None when unreadable)."""

    def __init__(self, system, stream=None):
        self.bridges = {name: c for name, c in system.components.items() if c.model.model_identifier == BRIDGE}
        self.reports: dict = {}
        self.warnings: dict[str, list[str]] = {name: [] for name in self.bridges}
        self.stream = stream

    def start(self, master: "Master") -> None:
        pass

    def next_step(self, k: int) -> int | None:
        return 1 if k < 1 else None  # the first step connects and checks the link

    def observe(self, master: "Master", k: int) -> None:
        self._print_new_warnings(master)

    def _print_new_warnings(self, master: "Master") -> None:
        for name, seen in self.warnings.items():
            inst = master.instances.get(name)
            lines = [line for line in getattr(inst, "log", []) if line.startswith("[warning]")]
            for line in lines[len(seen):]:
                print(f"warning: {name}: {line[len('[warning] '):]}", file=self.stream or sys.stderr)
                seen.append(line[len("[warning] "):])

    def finish(self, master: "Master", outcome: Outcome) -> None:
        self._print_new_warnings(master)
        for name, component in self.bridges.items():
            inst = master.instances.get(name)
            report = {"mode": component.values.get("mode", "lockstep")}
            try:
                values = inst.get_real_by_name(list(STATISTICS))
            except Exception:  # an instance that failed to instantiate has nothing to say
                values = [None] * len(STATISTICS)
            for (output, key), value in zip(STATISTICS.items(), values):
                report[key] = int(value) if value is not None and output in _COUNTS else value
            report["warnings"] = self.warnings[name]
            self.reports[name] = report

    def report(self) -> dict:
        return self.reports
