"""Scenario events: who changes a running system (libcosim's manipulators), beside observers.py (who watches it).

An event fires at the first communication point at or after its time (``at``), or at the first one where its
condition on a signal holds (``when``), once unless it repeats, and then does its actions in order:

* ``set``: tunable parameters (a controller's or the predictor's mode) and inputs no connection drives, through
  fmi2Set* between two steps; the FMU applies them from its next step;
* ``override`` / ``bias`` / ``reset`` (libcosim's actions): an output's value replaced or shifted where the rest of
  the system (and the recording) reads it, or a connected input's value where its connection delivers it (the
  connection becomes a link, orchestrator/engine/channel_models.py); ``reset`` ends them;
* ``link``: a channel's model changed for the packets sent from then on (delay, jitter, loss, rate, order);
* ``fault``: a sensor fault on a connection: stuck value, bias step, dropout window, noise burst;
* ``stop``: the run ends there, status ``stopped`` (a normal end).

Every firing is a row of ``events.csv`` (written as it happens, so a crash keeps it) and of summary.json.
README.md, "Scenario events", documents the keys.

This module holds the events as the scenario resolves them (system.resolve calls resolve_events) and the actions
they take. Their apply(master, k, runner) is called with the master and the event runner that fire them
(orchestrator/engine/master.py and orchestrator/engine/events.py, which import this module, not the other way).
"""
from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.scenario.channels import Channel, ChannelModel, DelaySchedule, Fault
from orchestrator.errors import InputFileError, UserError, did_you_mean
from orchestrator.scenario.values import GRID_TOL

_CONDITION = re.compile(r"^\s*(?P<signal>.+?)\s*(?P<op><=|>=|<|>)\s*"
                        r"(?P<value>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")


# ---------------------------------------------------------------------- resolved actions
@dataclass
class SetValues:
    component: str
    values: dict[str, Any]
    text: str

    def apply(self, master, k: int, runner) -> None:
        master.instances[self.component].set_values(self.values)


@dataclass
class OutputChange:
    """override / bias / reset of outputs: done by the component's OutputManipulator in the master."""

    component: str
    variables: list[str]
    mode: str  # override | bias | reset
    values: np.ndarray | None
    text: str

    def apply(self, master, k: int, runner) -> None:
        master.manipulators[self.component].change(self.variables, self.mode, self.values)


@dataclass
class LinkValueChange:
    """override / bias / reset of a connected input: a fault without end on the connection's link, on some of its
    elements."""

    connection: int
    mask: np.ndarray  # elements of the connection it acts on
    mode: str
    values: np.ndarray | None
    text: str

    def apply(self, master, k: int, runner) -> None:
        link = master.link_of[self.connection]
        start = link.m_done + 1
        # an override or bias replaces an earlier one on the same elements; reset just ends it
        link.faults = [f for f in link.faults if not (f.kind in ("override", "bias") and
                                                      np.array_equal(f.mask, self.mask))]
        if self.mode != "reset":
            link.faults.append(Fault(self.mode, start, math.inf, self.values, mask=self.mask))


@dataclass
class ConnectionFault:
    connection: int
    kind: str
    steps: float  # duration in base steps (math.inf: to the end)
    value: np.ndarray | None
    seed: int
    text: str

    def apply(self, master, k: int, runner) -> None:
        link = master.link_of[self.connection]
        start = link.m_done + 1  # the first row its receiver reads from this communication point on
        rng = np.random.Generator(np.random.PCG64(self.seed)) if self.kind == "noise" else None
        fault = Fault(self.kind, start, start + self.steps, self.value, rng)
        if self.kind == "stuck":  # the receiver keeps what it read in its last step before this point
            last = ((k - 1) // link.target_ratio) * link.target_ratio + link.read_offset if k > 0 else 0
            fault.frozen = link.ring[last & link.mask, link.out_cols].copy()
        link.faults.append(fault)


@dataclass
class ChannelChange:
    channel: str
    model: ChannelModel
    text: str

    def apply(self, master, k: int, runner) -> None:
        links = [link for link in master.links if link.channel.name == self.channel]
        links[0].realisation.set_model(self.model)
        for link in links:
            link.model_changed()


@dataclass
class Stop:
    reason: str
    text: str

    def apply(self, master, k: int, runner) -> None:
        runner.stop(self.reason, master.time(k))


@dataclass
class Condition:
    text: str
    signals: list[tuple[str, str]]  # (component, variable); a second one is subtracted
    op: str
    value: float


@dataclass
class Event:
    index: int
    description: str
    at_step: int | None
    period: float | None  # s, of a timed event that repeats
    condition: Condition | None
    repeat: bool
    actions: list
    at: float | None = None  # s


def _first_step_at(t: float, t0: float, h: float) -> int:
    """The first communication point at or after time t."""
    return max(0, math.ceil((t - t0) / h - GRID_TOL))


# ---------------------------------------------------------------------- resolution (system.resolve calls it)
def resolve_events(loaded, components: dict, connections: list, channels: dict[str, Channel], n_steps: int,
                   endpoint, notes: list[str]) -> list[Event]:
    """The scenario's events (and those of its events_file) against the resolved components and connections.
    Connections an event acts on become links (their Connection.channel a plain one, which is bit for bit the
    plain delay); ``endpoint`` is system._endpoint."""
    spec = loaded.spec
    raw_events = [(("events", i), e) for i, e in enumerate(spec.events)]
    if spec.events_file is not None:
        raw_events += _libcosim_events(loaded)
    if not raw_events:
        return []
    h = spec.base_step
    driven = {(c.target, c.target_var.name): c for c in connections}
    table_driven = {(n, v.name) for n, comp in components.items() if comp.inputs_from is not None
                    for v in comp.inputs_from.variables}
    events = []
    for number, (key, e) in enumerate(raw_events):
        err = _error(loaded, key)
        at_step = period = None
        if e.at is not None:
            end = spec.start_time + n_steps * h
            if e.at < spec.start_time:
                raise err(("at",), f"time {e.at:g} s is before the run starts ({spec.start_time:g} s)")
            at_step = _first_step_at(e.at, spec.start_time, h)
            if at_step > n_steps:  # a run shortened with --set stop_time: the later events just do not come
                notes.append(f"event {number} at t = {e.at:g} s is after the end of the run ({end:g} s): it will "
                             "not fire")
            if not isinstance(e.repeat, bool):
                period = e.repeat  # each firing at the first point at or after at + n repeat, never drifting
        condition = _condition(err, e.when, components, endpoint, loaded, key) if e.when is not None else None
        actions: list = []
        for name, value in e.set.items():
            actions.append(_set_action(loaded, key, components, driven, table_driven, name, value, endpoint))
        for mode in ("override", "bias"):
            for name, value in getattr(e, mode).items():
                actions.append(_value_action(loaded, key + (mode, name), components, connections, driven,
                                             table_driven, name, mode, value, endpoint, channels))
        for j, name in enumerate(e.reset):
            actions.append(_value_action(loaded, key + ("reset", j), components, connections, driven,
                                         table_driven, name, "reset", None, endpoint, channels))
        for j, change in enumerate(_listed(e.link)):
            actions.append(_channel_change(loaded, key + ("link",) + ((j,) if isinstance(e.link, list) else ()),
                                           change, connections, channels))
        for j, fault in enumerate(_listed(e.fault)):
            fkey = key + ("fault",) + ((j,) if isinstance(e.fault, list) else ())
            index = _connection_index(loaded, fkey + ("connection",), fault.connection)
            elements = [c for c in connections if c.index == index]
            if fault.kind in ("bias", "noise") and elements[0].target_var.type != "Real":
                raise loaded.error(fkey + ("kind",), f"a {fault.kind} fault adds to the value, and connection "
                                   f"{index} carries {elements[0].target_var.type} values; use stuck or dropout")
            _make_link(loaded, index, connections, channels)
            value = None
            if fault.kind in ("bias", "noise"):
                value = _vector(loaded, fkey, fault.value if fault.kind == "bias" else fault.sigma, len(elements))
            steps = math.inf if fault.duration is None else max(1, round(fault.duration / h))
            seed = int.from_bytes(hashlib.sha256(f"{spec.seed}:event:{number}:{j}".encode())
                                  .digest()[:8], "little")
            conn = spec.connections[index]
            actions.append(ConnectionFault(index, fault.kind, steps, value, seed,
                                           f"{fault.kind} fault on {conn.source} -> {conn.to}" +
                                           (f" for {fault.duration:g} s" if fault.duration else "")))
        if e.stop:
            reason = e.stop if isinstance(e.stop, str) else f"event {number}" + (
                f" ({e.description})" if e.description else "") + " stops the run"
            actions.append(Stop(reason, "stop"))
        events.append(Event(number, e.description or "", at_step, period, condition,
                            bool(e.repeat) if e.when is not None else period is not None, actions, e.at))
    return events


def _error(loaded, key: tuple):
    def err(sub: tuple, problem: str):
        return loaded.error(key + sub, problem)
    return err


def _listed(value) -> list:
    return [] if value is None else value if isinstance(value, list) else [value]


def _vector(loaded, key, value, n: int) -> np.ndarray:
    values = value if isinstance(value, list) else [value] * n
    if len(values) != n:
        raise loaded.error(key, f"{len(values)} values for a connection of {n} element(s)")
    return np.array(values, dtype=float)


def _connection_index(loaded, key: tuple, ref) -> int:
    conns = loaded.spec.connections
    if isinstance(ref, int) and not isinstance(ref, bool):
        if not 0 <= ref < len(conns):
            raise loaded.error(key, f"connection {ref} does not exist (the scenario has {len(conns)}, 0-based)")
        return ref
    labels = [f"{c.source} -> {c.to}" for c in conns]
    text = " -> ".join(p.strip() for p in str(ref).split("->"))
    if text in labels:
        return labels.index(text)
    raise loaded.error(key, f"no connection {ref!r}{did_you_mean(text, labels)}; connections: {', '.join(labels)}")


def _make_link(loaded, index: int, connections: list, channels: dict[str, Channel]) -> Channel:
    """The channel of scenario connection ``index``; a plain connection gets a constant one (its delay)."""
    elements = [c for c in connections if c.index == index]
    ch = elements[0].channel
    if ch is None:
        from orchestrator.scenario.channels import channel_seed

        name = f"connection {index}"
        ch = Channel(name, ChannelModel(DelaySchedule("constant", value=elements[0].delay)), elements[0].delay,
                     channel_seed(loaded.spec.seed, name), shared=False, index=index)
        for c in elements:
            c.channel = ch
        channels[name] = ch
    return ch


def _set_action(loaded, key, components, driven, table_driven, name, value, endpoint) -> SetValues:
    from orchestrator.fmi.fmu import coerce_value
    from orchestrator.scenario.values import _expand_value, check_finite

    k = key + ("set", name)
    comp, _ = endpoint(loaded, k, name, components, None)
    values = {}
    for var_name, v in _expand_value(loaded, k, name.split(".", 1)[1], value):
        var = components[comp].model.variables.get(var_name)
        if var is None:
            raise loaded.error(k, f"{comp} has no variable {var_name!r}")
        if var.causality == "parameter" and var.variability != "tunable":
            tunable = sorted(v.name for v in components[comp].model.variables.values()
                             if v.causality == "parameter" and v.variability == "tunable")
            raise loaded.error(k, f"{comp}.{var_name} is a fixed parameter: it cannot change during a run "
                                  f"({components[comp].model.model_identifier}'s tunable parameters: "
                                  f"{', '.join(tunable) or 'none'})")
        if var.causality == "input" and ((comp, var_name) in driven or (comp, var_name) in table_driven):
            raise loaded.error(k, f"input {comp}.{var_name} is driven by a connection or a table; use override: "
                                  "to replace the value it receives")
        if var.causality not in ("parameter", "input"):
            raise loaded.error(k, f"{comp}.{var_name} is a {var.causality}; set changes tunable parameters and "
                                  "inputs (override: replaces an output)")
        try:
            check_finite(var, v)
            values[var_name] = coerce_value(var, v)
        except ValueError as exc:
            raise loaded.error(k, str(exc)) from None
    return SetValues(comp, values, f"set {name} = {json.dumps(value)}")


def _value_action(loaded, key, components, connections, driven, table_driven, name, mode, value, endpoint,
                  channels):
    from orchestrator.fmi.fmu import coerce_value

    comp, members = endpoint(loaded, key, name, components, None)
    text = f"{mode} {name}" + ("" if mode == "reset" else f" {'=' if mode == 'override' else '+='} {json.dumps(value)}")
    values = None
    if mode != "reset":
        values = value if isinstance(value, list) else [value] * len(members)
        if len(values) != len(members):
            raise loaded.error(key, f"{len(values)} values for {len(members)} element(s) of {name}")
        from orchestrator.scenario.values import check_finite

        for m, v in zip(members, values):
            if not isinstance(v, (int, float)):
                raise loaded.error(key, f"{mode} {name}: expected a number for {m.name}, got {v!r}")
            try:
                check_finite(m, v)
            except ValueError as exc:
                raise loaded.error(key, str(exc)) from None
        values = np.array([float(v) for v in values])
    causality = members[0].causality
    if causality == "output":
        return OutputChange(comp, [m.name for m in members], mode, values, text)
    if causality == "input" and all((comp, m.name) in driven for m in members):
        index = driven[(comp, members[0].name)].index
        if any(driven[(comp, m.name)].index != index for m in members):
            raise loaded.error(key, f"the elements of {name} come over several connections; name them one by one")
        elements = [c for c in connections if c.index == index]
        _make_link(loaded, index, connections, channels)
        mask = np.array([c.target_var.name in {m.name for m in members} for c in elements])
        full = None
        if values is not None:
            full = np.zeros(len(elements))
            full[mask] = values
        return LinkValueChange(index, mask, mode, full, text)
    if causality == "input" and any((comp, m.name) in driven or (comp, m.name) in table_driven for m in members):
        raise loaded.error(key, f"some elements of {name} are driven by connections and some not; name them one by one")
    if causality in ("input", "parameter"):  # through fmi2Set*: bias and reset relative to the value it starts with
        start = {m.name: float(components[comp].values.get(m.name, m.start or 0.0)) for m in members}
        if causality == "parameter" and any(m.variability != "tunable" for m in members):
            raise loaded.error(key, f"{comp}.{members[0].name} is a fixed parameter: it cannot change during a run")
        if mode == "reset":
            new = start
        else:
            new = {m.name: (v if mode == "override" else start[m.name] + v) for m, v in zip(members, values)}
        return SetValues(comp, {n: coerce_value(components[comp].model.variables[n], v) for n, v in new.items()}, text)
    raise loaded.error(key, f"{comp}.{members[0].name} is a {causality} variable: override, bias and reset act on "
                            "outputs, inputs and tunable parameters")


def _channel_change(loaded, key, change, connections, channels) -> ChannelChange:
    from orchestrator.scenario.channels import resolve_channel
    from orchestrator.scenario.schema import ChannelSpec

    if change.max_delay is not None or change.seed is not None:
        raise loaded.error(key, "max_delay and seed belong to the channel itself, not to a change of it")
    if change.channel is not None:
        if change.channel not in channels:
            raise loaded.error(key + ("channel",), f"no channel {change.channel!r} under channels:"
                                                   f"{did_you_mean(change.channel, channels)}")
        ch = channels[change.channel]
        old = _spec_of(loaded, ch)
    else:
        index = _connection_index(loaded, key + ("connection",), change.connection)
        ch = _make_link(loaded, index, connections, channels)
        old = _spec_of(loaded, ch)
    given = change.model_dump(exclude_none=True, exclude={"connection", "channel", "description"}, by_alias=True)
    merged = ChannelSpec.model_validate({**old.model_dump(exclude_none=True), **given})
    new = resolve_channel(loaded, key, ch.name, merged, ch.index).model
    hi = new.delay_bounds()[1]
    if hi > ch.max_delay * (1 + GRID_TOL):
        if ch.shared or _declared(loaded, ch):
            raise loaded.error(key, f"the new delay reaches {hi:g} s, above the channel's max_delay {ch.max_delay:g} "
                                    f"s; raise max_delay in the channel (it sizes the delay line)")
        ch.max_delay = hi  # a plain connection's own channel: sized for what its events ask
    return ChannelChange(ch.name, new, "link " + ", ".join(f"{k}: {json.dumps(v)}" for k, v in given.items()))


def _spec_of(loaded, ch: Channel):
    from orchestrator.scenario.schema import ChannelSpec

    if ch.shared:
        return loaded.spec.channels[ch.name]
    conn = loaded.spec.connections[ch.index]
    if isinstance(conn.channel, ChannelSpec):
        return conn.channel
    return ChannelSpec(delay=ch.model.delay.value)


def _declared(loaded, ch: Channel) -> bool:
    from orchestrator.scenario.schema import ChannelSpec

    return ch.index is not None and isinstance(loaded.spec.connections[ch.index].channel, ChannelSpec)


def _condition(err, text: str, components, endpoint, loaded, key) -> Condition:
    from orchestrator.scenario.values import parse_signal

    m = _CONDITION.match(text)
    if m is None or any(c in m.group("signal") for c in "<>="):
        raise err(("when",), f"{text!r}: expected SIGNAL OP NUMBER, e.g. 'plant.p[3] < -1.0' (OP: < <= > >=)")
    try:
        a, b = parse_signal(m.group("signal"))
    except ValueError as exc:
        raise err(("when",), str(exc)) from None
    signals = []
    for ref in [a] + ([b] if b else []):
        comp, members = endpoint(loaded, key + ("when",), ref, components, "output")
        if len(members) != 1 or members[0].type not in ("Real", "Integer", "Boolean", "Enumeration"):
            raise err(("when",), f"{ref} is not one number: name one element, e.g. {ref}[1]")
        signals.append((comp, members[0].name))
    return Condition(text, signals, m.group("op"), float(m.group("value")))


def _libcosim_events(loaded) -> list[tuple[tuple, Any]]:
    """libcosim's scenario file (JSON, or the same in YAML): {defaults: {model, variable, action}, events: [{time,
    model, variable, action, value}], end}, as events of ours. Its 'model' is our component name."""
    from pydantic import ValidationError

    from orchestrator.scenario.schema import EventSpec, format_validation_error, load_yaml_file

    path = Path(loaded.spec.events_file).expanduser()
    if not path.is_absolute():
        path = loaded.path.parent / path
    try:
        data, lines = load_yaml_file(path, "events")  # JSON is YAML
    except InputFileError as exc:
        raise loaded.error(("events_file",), str(exc)) from None
    if not isinstance(data, dict) or not isinstance(data.get("events"), list):
        raise UserError(f"{path}: expected a libcosim scenario: a mapping with an events list")
    defaults = data.get("defaults") or {}
    out = []
    for i, e in enumerate(data["events"]):
        e = {**defaults, **e} if isinstance(e, dict) else e
        where = f"{path}:{lines.get(('events', i), '?')}: events[{i}]"
        if not isinstance(e, dict) or not {"time", "model", "variable"} <= set(e):
            raise UserError(f"{where}: an event needs time, model and variable (here or in defaults)")
        action = e.get("action", "override")
        if action not in ("override", "bias", "reset"):
            raise UserError(f"{where}: action {action!r} is not one of override, bias, reset")
        if action != "reset" and "value" not in e:
            raise UserError(f"{where}: a {action} needs a value")
        target = f"{e['model']}.{e['variable']}"
        raw = {"at": e["time"], "description": f"{path.name} event {i}",
               **({"reset": [target]} if action == "reset" else {action: {target: e["value"]}})}
        try:
            out.append((("events_file",), EventSpec.model_validate(raw)))
        except ValidationError as exc:
            raise format_validation_error(exc, f"{path} events[{i}]", {}, lambda loc: []) from None
    return out
