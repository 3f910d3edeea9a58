"""System description: a scenario resolved against its FMUs (what is connected, with which delays and rates).

Resolution checks every name against the FMU's model description (with close-match suggestions), expands
vector connections (``plant.y`` -> ``plant.y[1]``..``plant.y[n]``), puts delays and steps on the base grid, and
works out which inputs feed directly through to outputs, which decides the Gauss-Seidel step order and
whether a cycle is an algebraic loop.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.fmi.build import (build_fmi3_fmu, build_fmu, builtin_components, fmi3_components,
                                    implementation_of, native_twins)
from orchestrator.errors import UserError, did_you_mean
from orchestrator.files import check_regular, file_kind
from orchestrator.fmi.fmu import FmuModel, Variable, coerce_value, load_model
from orchestrator.fmi.fmi3 import clock_grid_problem
from orchestrator.scenario.channels import Channel, record_rounding, resolve_channel
from orchestrator.scenario.events import Event, resolve_events
from orchestrator.scenario.input_table import InputTable, read_input_table
from orchestrator.fmi.remote import DEFAULT_TIMEOUT, CurveKeys, RemoteEndpoint, fetch_model, load_key
from orchestrator.scenario.schema import LoadedScenario
from orchestrator.scenario.values import GRID_TOL, _base_name, _expand_value, _lookup, _multiple, check_finite
from orchestrator.extras import MissingExtraError, require_for_fmu



@dataclass
class Component:
    name: str
    model: FmuModel
    step: float
    step_ratio: int  # step / base_step
    values: dict[str, Any]  # parameters and start values set before initialization, by variable name
    feedthrough_inputs: set[str]
    seed: int | None = None
    inputs_from: InputTable | None = None  # input values from a CSV table (orchestrator/scenario/input_table.py)
    #: a served FMU (scenario ``remote:``): its address, reply timeout and CURVE keys (orchestrator/fmi/remote.py)
    remote: RemoteEndpoint | None = None
    #: "python" or "native" for a built-in FMU (scenario implementation:), "file" for an FMU file, "remote"
    implementation: str | None = None


@dataclass
class Connection:
    source: str  # component
    source_var: Variable
    target: str
    target_var: Variable
    delay: float  # seconds, on the grid (after rounding, if asked)
    delay_steps: int  # base steps
    requested_delay: float
    initial: float | None
    feedthrough: bool  # the target input feeds directly through to an output
    index: int  # position of the scenario connection this came from
    #: a channel model (orchestrator/engine/channel_models.py): then delay and delay_steps are its smallest delay, and
    #: the master steps a link for this scenario connection instead of reading a fixed row back
    channel: Channel | None = None

    @property
    def label(self) -> str:
        return f"{self.source}.{self.source_var.name} -> {self.target}.{self.target_var.name}"


@dataclass
class System:
    scenario: LoadedScenario
    components: dict[str, Component]
    connections: list[Connection]
    base_step: float
    n_steps: int
    start_time: float
    algorithm: str
    record_every: int  # base steps
    record: list[tuple[str, Variable]]
    order: list[str]  # execution (and initialization) order
    notes: list[str] = field(default_factory=list)  # reported roundings and choices
    channels: dict[str, Channel] = field(default_factory=dict)  # by name, every channel a connection uses
    events: list[Event] = field(default_factory=list)  # scenario events (orchestrator/scenario/events.py)
    #: delays and channel times put on the grid by delay_rounding: nearest ({key, requested_s, used_s, rounding_s})
    roundings: list[dict[str, Any]] = field(default_factory=list)
    #: the (QuadrotorPlant, Reference) components whose flight gets a verdict (observers.FlightVerdict), or None
    vehicle: tuple[str, str] | None = None
    warnings: list[str] = field(default_factory=list)  # what is legal but probably not meant (delays in ms)


def resolve(loaded: LoadedScenario, fmu_cache: Path | None = None) -> System:
    spec = loaded.spec
    err = loaded.error
    base = spec.base_step
    n_steps = _multiple(spec.stop_time - spec.start_time, base)
    if n_steps is None:
        raise err(("stop_time",), f"stop_time - start_time = {spec.stop_time - spec.start_time:g} s is not a "
                                   f"multiple of base_step = {base:g} s")
    _check_grid(loaded, n_steps)
    notes: list[str] = []
    loaded.roundings, loaded.rounding_notes = [], notes  # delays put on the grid (delay_rounding: nearest)

    components: dict[str, Component] = {}
    implementations = {name: _implementation(loaded, name, cspec) for name, cspec in spec.components.items()}
    if spec.implementation is not None or any(c.implementation for c in spec.components.values()):
        notes.append(_implementation_note(implementations))
    versions = {name: _fmi_version(loaded, name, cspec, implementations[name][0])
                for name, cspec in spec.components.items()}
    if spec.fmi_version is not None or any(c.fmi_version for c in spec.components.values()):
        notes.append("FMI versions: " + "; ".join(f"{name} {version}.0" + (f" ({why})" if why else "")
                                                  for name, (version, why) in versions.items() if version))
    for name, cspec in spec.components.items():
        endpoint = _remote_endpoint(loaded, name, cspec) if cspec.remote is not None else None
        model = _resolve_fmu(loaded, name, implementations[name][0], fmu_cache, versions[name][0]) \
            if endpoint is None else _fetch_remote(loaded, name, endpoint)
        if endpoint is None:
            try:
                require_for_fmu(model.model_identifier)
            except MissingExtraError as exc:
                raise err(("components", name, "fmu"), str(exc)) from None
        step = cspec.step if cspec.step is not None else base
        ratio = _multiple(step, base)
        if ratio is None or ratio < 1:
            raise err(("components", name, "step"), f"step {step:g} s is not a positive multiple of "
                                                   f"base_step {base:g} s")
        for clock in model.fmi3.clocks if model.fmi3 is not None else ():
            if clock.interval is not None:  # constant; a fixed clock is checked after initialization
                problem = clock_grid_problem(name, clock, clock.interval, clock.shift, ratio * base, base)
                if problem is not None:
                    raise err(("components", name, "step"), problem)
        values: dict[str, Any] = {}
        for section, allowed in (("parameters", ("parameter",)), ("start", ("input", "local", "output"))):
            for key, value in getattr(cspec, section).items():
                for var_name, v in _expand_value(loaded, (("components", name, section, key)), key, value):
                    var = _lookup(loaded, ("components", name, section, key), model, var_name, allowed, name)
                    try:
                        check_finite(var, v)
                        values[var.name] = coerce_value(var, v)
                    except ValueError as exc:
                        raise err(("components", name, section, key), str(exc)) from None
        seed = None
        if "seed" in model.variables and model.variables["seed"].causality == "parameter" and "seed" not in values:
            # Every random source is seeded from the scenario: one stream per component, stable across runs.
            digest = hashlib.sha256(f"{spec.seed}:{name}".encode()).digest()
            seed = int.from_bytes(digest[:4], "little") & 0x7FFFFFFF
            values["seed"] = seed
        if cspec.direct_feedthrough is None:
            ft = model.feedthrough_inputs()
        elif cspec.direct_feedthrough:
            ft = {v.name for v in model.by_causality("input")}
        else:
            ft = set()
        table = None
        if cspec.inputs_from is not None:
            table_path = Path(cspec.inputs_from).expanduser()
            if not table_path.is_absolute():
                table_path = loaded.path.parent / table_path
            try:
                table = read_input_table(table_path, {v.name: v for v in model.by_causality("input")})
            except ValueError as exc:
                raise err(("components", name, "inputs_from"), str(exc)) from None
        components[name] = Component(name, model, ratio * base, ratio, values, ft, seed, table, endpoint,
                                     implementations[name][1])

    channels = {name: resolve_channel(loaded, ("channels", name), name, cspec, None)
                for name, cspec in spec.channels.items()}
    used_channels: dict[str, Channel] = {}
    connections: list[Connection] = []
    driven: dict[tuple[str, str], str] = {(n, v.name): f"its inputs_from table {c.inputs_from.path.name}"
                                          for n, c in components.items() if c.inputs_from is not None
                                          for v in c.inputs_from.variables}
    for i, c in enumerate(spec.connections):
        key = ("connections", i)
        src_comp, src_vars = _endpoint(loaded, key + ("from",), c.source, components, "output")
        dst_comp, dst_vars = _endpoint(loaded, key + ("to",), c.to, components, "input")
        if len(src_vars) != len(dst_vars):
            raise err(key, f"{c.source} has {len(src_vars)} element(s) but {c.to} has {len(dst_vars)}; connect "
                           f"matching vectors or name single elements such as {c.source}[1]")
        target = components[dst_comp]
        channel = None
        if c.channel is not None:
            if c.delay:
                raise err(key + ("delay",), "a connection with a channel takes its delay from the channel; "
                                            "move the delay into the channel (channel.delay)")
            channel = channels.get(c.channel) if isinstance(c.channel, str) else \
                resolve_channel(loaded, key + ("channel",), f"connection {i}", c.channel, i)
            if channel is None:
                raise err(key + ("channel",), f"no channel {c.channel!r} under channels:"
                                              f"{did_you_mean(c.channel, channels)}")
            used_channels[channel.name] = channel
        ratio = target.step_ratio
        on_grid = _multiple(c.delay, target.step)
        if channel is not None:  # arrival rows of the fastest packet: 0 makes it a direct link for the ordering
            on_grid = None
            steps = math.ceil(channel.model.delay_bounds()[0] / base - GRID_TOL)
        elif on_grid is None:
            if spec.delay_rounding == "error":
                raise err(key + ("delay",), f"delay {c.delay:g} s is not a multiple of the receiving component "
                                            f"{dst_comp!r}'s step {target.step:g} s; change the delay or set "
                                            f"delay_rounding: nearest")
            on_grid = int(round(c.delay / target.step))
            record_rounding(loaded, key + ("delay",), c.delay, on_grid * target.step,
                            f"connection {c.source} -> {c.to}, multiple of {dst_comp}'s step {target.step:g} s")
        if channel is None:
            steps = on_grid * ratio
        initial = c.initial
        if isinstance(initial, list) and len(initial) != len(dst_vars):
            raise err(key + ("initial",), f"{len(initial)} initial values for {len(dst_vars)} element(s)")
        for j, (sv, tv) in enumerate(zip(src_vars, dst_vars)):
            if _family(sv.type) != _family(tv.type) or sv.type not in CONNECTABLE:
                raise err(key, f"{src_comp}.{sv.name} is {sv.type} and {dst_comp}.{tv.name} is {tv.type}: only "
                               f"variables of the same type (Real, Integer or Boolean) can be connected")
            if (dst_comp, tv.name) in driven:
                raise err(key + ("to",), f"input {dst_comp}.{tv.name} is already driven by {driven[(dst_comp, tv.name)]}")
            driven[(dst_comp, tv.name)] = f"{src_comp}.{sv.name}"
            init = initial[j] if isinstance(initial, list) else initial
            if init is not None and tv.type != "Real":
                try:
                    init = coerce_value(tv, init)
                except ValueError as exc:
                    raise err(key + ("initial",), str(exc)) from None
            delay = channel.model.delay_bounds()[0] if channel is not None else \
                c.delay if _multiple(c.delay, target.step) is not None else on_grid * target.step
            connections.append(Connection(src_comp, sv, dst_comp, tv, delay, steps, c.delay,
                                          None if init is None else float(init), tv.name in target.feedthrough_inputs, i,
                                          channel))
        if channel is not None:
            _check_channel_grid(loaded, key, channel, components[src_comp], connections, components, base)

    events = resolve_events(loaded, components, connections, used_channels, n_steps, _endpoint, notes)
    _check_delay_lines(loaded, connections)
    order = _execution_order(loaded, components, connections, spec.algorithm)

    every = base if spec.record.interval is None else spec.record.interval
    record_every = _multiple(every, base)
    if record_every is None:
        raise err(("record", "interval"), f"interval {every:g} s is not a multiple of base_step {base:g} s")
    record: list[tuple[str, Variable]] = []
    if spec.record.variables == "all":
        for name, comp in components.items():
            record.extend((name, v) for v in comp.model.by_causality("output") if v.type in CONNECTABLE)
    else:
        for k, item in enumerate(spec.record.variables):
            comp, vars_ = _endpoint(loaded, ("record", "variables", k), item, components, None)
            for v in vars_:
                if v.type not in CONNECTABLE or (v.type != "Real" and v.causality != "output"):
                    article = "an" if v.type[0] in "AEIOU" else "a"
                    raise err(("record", "variables", k), f"{comp}.{v.name} is {article} {v.type} {v.causality}; "
                                                          "Real variables and Integer/Boolean outputs are recorded")
                if (comp, v) not in record:
                    record.append((comp, v))
    unused = [n for n in channels if n not in used_channels]
    if unused:
        raise err(("channels", unused[0]), f"channel {unused[0]!r} is declared but no connection names it "
                                           f"(connections say channel: {unused[0]})")
    return System(loaded, components, connections, base, n_steps, spec.start_time, spec.algorithm,
                  record_every, record, order, notes, used_channels, events, list(loaded.roundings),
                  _vehicle(loaded, components), _delay_warnings(loaded, connections))


#: a delay at least this share of the run, or above this many seconds, is probably meant in milliseconds
DELAY_SHARE_WARNING = 0.25
DELAY_PLAUSIBLE_S = 5.0


def _delay_warnings(loaded: LoadedScenario, connections: list[Connection]) -> list[str]:
    run = loaded.spec.stop_time - loaded.spec.start_time
    out: list[str] = []
    for index in dict.fromkeys(c.index for c in connections):
        c = next(c for c in connections if c.index == index)
        delay = min(c.channel.model.delay_bounds()[1], c.channel.max_delay) if c.channel is not None else \
            c.requested_delay
        if delay >= DELAY_SHARE_WARNING * run or delay > DELAY_PLAUSIBLE_S:
            what = "channel delay (max_delay)" if c.channel is not None else "delay"
            spec = loaded.spec.connections[index]
            out.append(f"connections[{index}] ({spec.source} -> {spec.to}): the {what} of {delay:g} s is "
                       f"{delay / run:.0%} of the run's {run:g} s; delays are in seconds (50 ms is 0.05)")
    return out


#: the outputs a flight verdict reads: position, roll and pitch of the plant, the reference position
VEHICLE_OUTPUTS = {"plant": ("p[1]", "p[2]", "p[3]", "eta[1]", "eta[2]"), "reference": ("p_d[1]", "p_d[2]", "p_d[3]")}


def _vehicle(loaded: LoadedScenario, components: dict[str, Component]) -> tuple[str, str] | None:
    """The quadrotor whose flight gets a verdict: the system's one QuadrotorPlant and one Reference."""
    def named(identifier: str) -> list[str]:  # the FMU or its native twin (identifier + "C", issue 21)
        return [n for n, c in components.items() if c.model.model_identifier in (identifier, identifier + "C")]

    plants, references = named("QuadrotorPlant"), named("Reference")
    vehicle = None
    if len(plants) == 1 and len(references) == 1:
        vehicle = plants[0], references[0]
        for comp, outputs in zip(vehicle, VEHICLE_OUTPUTS.values()):
            if any(components[comp].model.variables.get(v) is None for v in outputs):
                vehicle = None
    if loaded.spec.divergence is not None and vehicle is None:
        raise loaded.error(("divergence",), f"divergence criteria judge a quadrotor flight: they need one "
                                            f"QuadrotorPlant and one Reference component (with p, eta and p_d), "
                                            f"and this system has {len(plants)} and {len(references)}; remove "
                                            f"divergence or use divergence_limit")
    return vehicle


def _check_channel_grid(loaded, key, channel: Channel, source: Component, connections: list[Connection],
                        components: dict[str, Component], base: float) -> None:
    """Connections sharing a channel share its packets, so packet n must mean the same send instant to all."""
    def grid(comp: Component) -> tuple[int, int]:  # rows a source's packets leave at: every n, from the phase
        return comp.step_ratio * channel.model.every, int(comp.step_ratio > 1 and bool(comp.feedthrough_inputs))

    n_send = source.step_ratio * channel.model.every
    for other in connections:
        if other.channel is channel and other.index != key[1]:
            other_n = components[other.source].step_ratio * channel.model.every
            if grid(components[other.source]) != grid(source):
                raise loaded.error(key + ("channel",), f"channel {channel.name!r} is shared with connection "
                                   f"{other.index} ({other.label}), whose source sends every {other_n * base:g} s"
                                   f"{' (publishing a step late)' if grid(components[other.source])[1] else ''}, "
                                   f"but this connection's source {source.name} sends every {n_send * base:g} s"
                                   f"{' (publishing a step late)' if grid(source)[1] else ''}; "
                                   "connections sharing a channel share its packets, so their sources must send "
                                   "on the same grid (give this connection a channel of its own)")
            return


#: the types a connection carries (an Enumeration as the Integer it is)
CONNECTABLE = ("Real", "Integer", "Enumeration", "Boolean")


def _family(kind: str) -> str:
    return "Integer" if kind == "Enumeration" else kind


#: Limits that keep a typo (stop_time: 1e12, delay: 1e9) from turning into an allocation failure or a run that
#: cannot end: the delay lines live in memory, the time grid must stay representable in doubles.
MAX_STEPS = 10 ** 11  # base steps in one run (at ~10 us per component step: weeks)
MAX_DELAY_LINE_BYTES = 1 << 30  # the ring buffer of all connected outputs
GRID_ULPS = 1024  # a base step must be at least this many ulps of the largest time on the grid


def _check_grid(loaded: LoadedScenario, n_steps: int) -> None:
    spec = loaded.spec
    largest = max(abs(spec.start_time), abs(spec.stop_time))
    if largest and spec.base_step < GRID_ULPS * math.ulp(largest):
        key = "start_time" if abs(spec.start_time) >= abs(spec.stop_time) else "stop_time"
        raise loaded.error((key,), f"times near {largest:g} s are {math.ulp(largest):.3g} s apart in floating "
                                   f"point, too coarse for base_step {spec.base_step:g} s (it must be at least "
                                   f"{GRID_ULPS} times that); use times closer to 0")
    if n_steps > MAX_STEPS:
        raise loaded.error(("stop_time",), f"stop_time - start_time = {spec.stop_time - spec.start_time:g} s at "
                                           f"base_step {spec.base_step:g} s is {n_steps:.3g} base steps; at most "
                                           f"{MAX_STEPS:.0e} are allowed in one run (a typo in stop_time or "
                                           f"base_step?)")


def _check_delay_lines(loaded: LoadedScenario, connections: list[Connection]) -> None:
    if not connections:
        return
    def reach(c: Connection) -> int:  # rows a connection reads back
        return math.ceil(c.channel.max_delay / loaded.spec.base_step) if c.channel is not None else c.delay_steps

    longest = max(connections, key=reach)
    rows = 64
    while rows < reach(longest) + 3:
        rows *= 2
    channels = len({(c.source, c.source_var.name, c.initial) for c in connections})
    size = rows * channels * 8
    if size > MAX_DELAY_LINE_BYTES:
        what = f"max_delay {longest.channel.max_delay:g}" if longest.channel is not None else \
            f"delay {longest.requested_delay:g}"
        raise loaded.error(("connections", longest.index, "channel" if longest.channel is not None else "delay"),
                           f"{what} s is {reach(longest):.3g} base steps: the delay "
                           f"lines of {channels} connected outputs would need {size / 2 ** 30:.3g} GiB of memory "
                           f"(limit {MAX_DELAY_LINE_BYTES / 2 ** 30:g} GiB); is the delay in seconds?")


def _implementation(loaded: LoadedScenario, name: str, cspec) -> tuple[str | None, str, str]:
    """The FMU a component runs (its fmu:, or the other implementation of that model: the twin of ``X`` is
    ``XC``), the implementation it is ("python", "native", "file" or "remote") and, when the scenario's
    implementation could not be followed, why."""
    if cspec.remote is not None:
        return None, "remote", ""
    builtins = builtin_components()
    ref, wanted = cspec.fmu, cspec.implementation or loaded.spec.implementation
    if ref not in builtins:
        if cspec.implementation is not None:
            raise loaded.error(("components", name, "implementation"), f"implementation chooses between the "
                               f"Python and the native C build of a built-in FMU, and fmu: {ref} is an FMU file; "
                               f"remove implementation: or name a built-in FMU")
        return ref, "file", ""
    own = implementation_of(builtins[ref])
    if wanted is None or wanted == own:
        return ref, own, ""
    twins = native_twins(builtins)
    other = twins.get(ref) if wanted == "native" else {c: p for p, c in twins.items()}.get(ref)
    if other is not None:
        return other, wanted, ""
    why = "no native twin" if wanted == "native" else "native only, no Python FMU"
    if cspec.implementation is not None:
        pairs = ", ".join(f"{p} (native: {c})" for p, c in twins.items()) or "none yet"
        what = f"{ref} has {why}" if wanted == "native" else f"{ref} is {why}"
        raise loaded.error(("components", name, "implementation"), f"{what}; the built-in FMUs with both "
                           f"implementations are {pairs}; remove implementation: {wanted} or use one of those")
    return ref, own, why


def _implementation_note(implementations: dict[str, tuple[str | None, str, str]]) -> str:
    """One line: which implementation each component runs, and why where it is not the scenario's."""
    parts = [f"{name} {used}" + (f" ({ref}{f': {why}' if why else ''})" if used in ("python", "native") else "")
             for name, (ref, used, why) in implementations.items()]
    return "implementations: " + "; ".join(parts)


def _fmi_version(loaded: LoadedScenario, name: str, cspec, ref: str | None) -> tuple[int | None, str]:
    """The FMI version of the build a built-in FMU runs as (scenario fmi_version:) and, when the scenario's
    could not be followed, why; (None, "") for an FMU file or a remote component (their version is their own)."""
    wanted = cspec.fmi_version or loaded.spec.fmi_version
    if cspec.remote is not None:
        return None, ""
    if ref not in builtin_components():
        if cspec.fmi_version is not None:
            raise loaded.error(("components", name, "fmi_version"), f"fmi_version chooses between the FMI 2.0 and "
                               f"the FMI 3.0 build of a built-in FMU, and fmu: {ref} is an FMU file (its FMI "
                               f"version is the one it declares); remove fmi_version: or name a built-in FMU")
        return None, ""
    if wanted != 3:
        return 2, ""
    if ref in fmi3_components():
        return 3, ""
    if cspec.fmi_version is not None:
        raise loaded.error(("components", name, "fmi_version"), f"{ref} has no FMI 3.0 build; the built-in FMUs "
                           f"with one are {', '.join(fmi3_components())}; remove fmi_version: 3 or use one of "
                           f"those")
    return 2, "no FMI 3.0 build"


def _resolve_fmu(loaded: LoadedScenario, name: str, ref: str, cache: Path | None,
                 fmi_version: int | None = None) -> FmuModel:
    key = ("components", name, "fmu")
    builtins = builtin_components()
    if ref in builtins:
        path = (build_fmi3_fmu(ref, cache) if fmi_version == 3 else build_fmu(builtins[ref], cache)).path
    else:
        path = Path(ref).expanduser()
        if not path.is_absolute():
            path = loaded.path.parent / path
        if path.exists() and not path.is_file():
            raise loaded.error(key, f"{path} is {file_kind(path.stat().st_mode)}, not a regular file (an .fmu archive)")
        if not path.is_file():
            looks_like_name = "/" not in ref and not ref.endswith(".fmu")
            hint = did_you_mean(ref, builtins) if looks_like_name else ""
            raise loaded.error(key, f"{ref!r} is neither a built-in FMU{hint} nor an existing file "
                                    f"(looked for {path}); built-in FMUs: {', '.join(builtins)}")
    try:
        return load_model(path)
    except UserError as exc:
        raise loaded.error(key, str(exc)) from None


#: a ZeroMQ certificate is a few hundred bytes
MAX_KEY_FILE_BYTES = 64 << 10


def _remote_endpoint(loaded: LoadedScenario, name: str, cspec) -> RemoteEndpoint:
    """Address, timeout and CURVE keys (files relative to the scenario) of a remote component."""
    curve = None
    if cspec.curve is not None:
        keys = {}
        for key, secret in (("server_key", False), ("client_key", True)):
            path = Path(getattr(cspec.curve, key)).expanduser()
            path = path if path.is_absolute() else loaded.path.parent / path
            try:
                if path.exists():  # (a missing one: load_key says so)
                    check_regular(path, MAX_KEY_FILE_BYTES, "CURVE key file")
                keys[key] = load_key(path, secret)
            except ValueError as exc:
                raise loaded.error(("components", name, "curve", key), str(exc)) from None
        curve = CurveKeys(keys["server_key"][0], *keys["client_key"])
    return RemoteEndpoint(cspec.remote, cspec.timeout if cspec.timeout is not None else DEFAULT_TIMEOUT, curve)


def _fetch_remote(loaded: LoadedScenario, name: str, endpoint: RemoteEndpoint) -> FmuModel:
    """The model description the server of a remote component sends (the handshake)."""
    try:
        return fetch_model(endpoint)
    except UserError as exc:
        raise loaded.error(("components", name, "remote"), f"remote component {name!r}: {exc}") from None


def _endpoint(loaded, key, ref: str, components: dict[str, Component], causality: str | None):
    if not isinstance(ref, str) or "." not in ref:
        raise loaded.error(key, f"expected COMPONENT.VARIABLE, got {ref!r}")
    comp, var_name = ref.split(".", 1)
    if comp not in components:
        raise loaded.error(key, f"no component {comp!r}{did_you_mean(comp, components)}; components: "
                                f"{', '.join(components)}")
    model = components[comp].model
    wanted = ("output",) if causality == "output" else ("input",) if causality == "input" else (
        "output", "input", "local", "parameter")
    if var_name in model.variables:
        var = model.variables[var_name]
        if var.causality not in wanted:
            raise loaded.error(key, f"{comp}.{var_name} is a {var.causality} variable; expected "
                                    f"{' or '.join(wanted)}")
        return comp, [var]
    members = model.vector(var_name)
    if members and all(m.causality in wanted for m in members):
        return comp, members
    candidates = sorted({_base_name(v.name) for v in model.variables.values() if v.causality in wanted}
                        | {v.name for v in model.variables.values() if v.causality in wanted})
    raise loaded.error(key, f"{comp} ({model.model_identifier}) has no {'/'.join(wanted)} variable {var_name!r}"
                            f"{did_you_mean(var_name, candidates)}")


def _execution_order(loaded, components: dict[str, Component], connections: list[Connection],
                     algorithm: str) -> list[str]:
    """Data-flow order, in which components are initialized and (Gauss-Seidel) stepped: a component comes after
    the sources of its undelayed feedthrough inputs.

    Inputs that do not feed through are sampled at the start of the step (the value the source had before this
    macro step), so they impose no order on the stepping; a delayed connection reads a value that is already final.
    A cycle left over is an algebraic loop, which Gauss-Seidel cannot order. Initialization wants one more thing:
    a component whose outputs depend, in Initialization Mode, on an input it gets from another component (declared
    in its InitialUnknowns, as the DelayLine does) comes after that component, so that it starts from that
    component's initial output; these edges are kept only where they close no cycle. Jacobi steps in any order
    (every input reads the start of the step), so it uses the same order where there is one, for initialization,
    and declaration order otherwise.
    """
    names = list(components)
    edges: dict[str, set[str]] = {n: set() for n in names}
    via: dict[tuple[str, str], Connection] = {}
    for c in connections:
        if c.feedthrough and c.delay_steps == 0:
            edges[c.source].add(c.target)
            via.setdefault((c.source, c.target), c)
    order = _topological(names, edges)
    if len(order) == len(names):
        with_initial = {n: set(e) for n, e in edges.items()}
        for c in connections:
            deps = components[c.target].model.initial_dependencies
            carries = c.delay_steps == 0 or c.initial is None  # the input gets the source's initial output
            if carries and any(c.target_var.name in d for d in deps.values()) and c.source != c.target:
                with_initial[c.source].add(c.target)
        initial_order = _topological(names, with_initial)
        return initial_order if len(initial_order) == len(names) else order
    if algorithm == "jacobi":
        return names
    if len(order) < len(names):
        cycle = _find_cycle([n for n in names if n not in order], edges)
        path = " -> ".join(via[(a, b)].label for a, b in zip(cycle, cycle[1:] + cycle[:1]))
        first = via[(cycle[0], cycle[1 % len(cycle)])]
        raise loaded.error(("connections", first.index),
                           f"algebraic loop: {path} (each of these inputs feeds directly through to an output). "
                           "Put a delay on one of these connections, declare direct_feedthrough: false for a "
                           "component that has none, or use algorithm: jacobi")
    return order


def _topological(names: list[str], edges: dict[str, set[str]]) -> list[str]:
    """Kahn's algorithm, ties broken by declaration order so the order is deterministic and readable; the nodes
    on or after a cycle are left out."""
    indegree = {n: 0 for n in names}
    for s in names:
        for t in edges[s]:
            indegree[t] += 1
    ready = [n for n in names if indegree[n] == 0]
    order: list[str] = []
    while ready:
        ready.sort(key=names.index)
        n = ready.pop(0)
        order.append(n)
        for t in sorted(edges[n], key=names.index):
            indegree[t] -= 1
            if indegree[t] == 0:
                ready.append(t)
    return order


def _find_cycle(nodes: list[str], edges: dict[str, set[str]]) -> list[str]:
    node_set = set(nodes)
    for start in nodes:
        stack = [(start, [start])]
        while stack:
            n, path = stack.pop()
            for t in sorted(edges[n] & node_set):
                if t == start:
                    return path
                if t not in path:
                    stack.append((t, path + [t]))
    return nodes


def connection_lag(system: System, c: Connection) -> int:
    """Base steps of lag the master algorithm adds to a connection on top of its configured delay.

    Gauss-Seidel delivers the exact sampled-data interconnection: 0. Jacobi gives a feedthrough input the
    source's value from the start of the macro step instead of its end: 1 step. Inputs that do not feed through
    read the start-of-step value under both algorithms: 0.
    """
    return 1 if (system.algorithm == "jacobi" and c.feedthrough) else 0


def describe_connection(system: System, c: Connection) -> dict[str, Any]:
    lag = connection_lag(system, c)
    target = system.components[c.target]
    return {
        "from": f"{c.source}.{c.source_var.name}", "to": f"{c.target}.{c.target_var.name}",
        "delay_s": c.delay, "requested_delay_s": c.requested_delay, "delay_steps": c.delay_steps,
        "feedthrough_input": c.feedthrough, "algorithmic_lag_steps": lag,
        "algorithmic_lag_s": lag * system.base_step, "receiver_step_s": target.step,
        "source_step_s": system.components[c.source].step,
        "total_latency_s": c.delay + lag * system.base_step,
        "initial": c.initial,
        **({"channel": c.channel.describe()} if c.channel is not None else {}),
    }

