"""Scenario files: YAML, validated against a schema, with errors that name the file, line and key path.

A scenario says *what is connected*: components (an FMU, its parameters, start values and step), connections
(with their communication delay), how long to run and what to record. How it is stepped is master.py's job.
See README.md, "Scenario format", for the keys.

A scenario may build on another (``base: other.yaml``, relative to the file): the base is loaded first (with its
own base, and so on), then the file is merged over it (``merge_over``) and the merged document is validated as
one scenario. Every key of the merged document remembers the file and line it came from (``SourceLine``), so an
error names the file of the base chain that holds the bad key.
"""
from __future__ import annotations

import copy
import hashlib
import json
import os
import re
from pathlib import Path
from typing import Annotated, Any, Callable, Literal, Union

import yaml
from pydantic import (BaseModel, ConfigDict, Discriminator, Field, Tag, ValidationError, field_validator,
                      model_validator)

from orchestrator.errors import InputFileError, ScenarioError, UserError, did_you_mean
from orchestrator.files import check_regular, read_bounded

NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True, allow_inf_nan=False)


class CurveSpec(_Strict):
    server_key: str = Field(description="the server's public CURVE key (server.key), relative to the scenario file")
    client_key: str = Field(description="this master's CURVE key pair (client.key_secret), relative to the "
                                        "scenario file")


class ComponentSpec(_Strict):
    fmu: str | None = Field(None, description="built-in FMU name (see `orchestrator fmus`) or path to an FMI 2.0 "
                                              "CS FMU, relative to the scenario file")
    remote: str | None = Field(None, description="instead of fmu: the tcp://HOST:PORT of an `orchestrator serve` "
                                                 "serving the FMU (README, \"Remote components\")")
    timeout: float | None = Field(None, gt=0, le=1e6, description="remote: the longest wait for a step's reply "
                                                                  "[s] (default 5, at most 1e6: ZeroMQ's poll "
                                                                  "takes milliseconds as a C long)")
    curve: CurveSpec | None = Field(None, description="remote: CURVE keys, for a server that requires them")
    step: float | None = Field(None, gt=0, description="communication step [s], a multiple of base_step")
    parameters: dict[str, Any] = Field(default_factory=dict)
    start: dict[str, Any] = Field(default_factory=dict)
    direct_feedthrough: bool | None = Field(
        None, description="override the FMU's declared output dependencies: false = no output depends "
                          "directly on an input, true = every output depends on every input")
    inputs_from: str | None = Field(
        None, description="CSV table of input values in the FMI cross-check layout (_in.csv: a time column and "
                          "one column per input, named as the variable), relative to the scenario file")
    description: str | None = None
    implementation: Literal["python", "native"] | None = Field(
        None, description="a built-in FMU's implementation: python (the pythonfmu FMU, the reference) or native "
                          "(its C twin, `orchestrator fmus` lists them); default: the scenario's implementation, "
                          "else the FMU as named")
    fmi_version: Literal[2, 3] | None = Field(
        None, description="a built-in FMU's FMI version: 2 (its FMI 2.0 FMU) or 3 (its FMI 3.0 FMU, `orchestrator "
                          "build --fmi 3`; the same model, equal results); default: the scenario's fmi_version, "
                          "else 2")

    @field_validator("remote")
    @classmethod
    def _address(cls, value: str | None) -> str | None:
        from orchestrator.fmi.remote import check_address

        return value if value is None else check_address(value)

    @model_validator(mode="after")
    def _fmu_or_remote(self):
        if self.fmu is not None and self.remote is not None:
            raise ValueError("give either fmu: (a local FMU) or remote: (tcp://HOST:PORT of `orchestrator serve`), "
                             "not both")
        if self.fmu is None and self.remote is None:
            raise ValueError("fmu: is missing: give a built-in FMU name or an .fmu file (or remote: tcp://HOST:PORT "
                             "for an FMU served by `orchestrator serve`)")
        extra = [key for key in ("timeout", "curve") if getattr(self, key) is not None]
        if self.remote is None and extra:
            raise ValueError(f"{' and '.join(extra)} appl{'ies' if len(extra) == 1 else 'y'} to a remote: component, "
                             f"and this one has fmu: "
                             f"{self.fmu}")
        for key in ("implementation", "fmi_version"):
            if self.remote is not None and getattr(self, key) is not None:
                raise ValueError(f"{key} applies to a built-in fmu:, and this component is remote: (the server "
                                 f"chose its FMU)")
        return self


class TableDelaySpec(_Strict):
    table: list[list[float]] = Field(min_length=1, description="[[time s, delay s], ...], times increasing")
    interpolation: Literal["hold", "linear"] = "hold"

    @field_validator("table")
    @classmethod
    def _rows(cls, value):
        for i, row in enumerate(value):
            if len(row) != 2:
                raise ValueError(f"row {i} is {row}; expected [time, delay]")
            if row[1] < 0:
                raise ValueError(f"row {i}: delay {row[1]:g} s is negative")
            if i and row[0] <= value[i - 1][0]:
                raise ValueError(f"row {i}: time {row[0]:g} s does not increase (previous {value[i - 1][0]:g} s)")
        return value


class SawtoothSpec(_Strict):
    low: float = Field(ge=0, description="delay at the start of each period [s]")
    high: float = Field(gt=0, description="delay at the end of each period [s]")
    period: float | None = Field(None, gt=0, description="[s]; default high - low: the delay grows as fast as "
                                                          "time, the sampled network's hold")
    phase: float = Field(0.0, description="time of a period's start [s]")

    @field_validator("high")
    @classmethod
    def _order(cls, value, info):
        low = info.data.get("low")
        if low is not None and value <= low:
            raise ValueError(f"high = {value:g} s must be above low = {low:g} s")
        return value


class SawtoothDelaySpec(_Strict):
    sawtooth: SawtoothSpec


def _exactly_the_key(spec, need: str | None, keys: tuple[str, ...], what: str):
    """``spec`` (a variant chosen by one of its keys) has the key ``need`` and none of the other ``keys``."""
    for key in keys:
        if key == need and getattr(spec, key) is None:
            raise ValueError(f"{what} needs {need}")
        if key != need and getattr(spec, key) is not None:
            raise ValueError(f"{key} does not apply to {what}" + (f" (it takes {need})" if need else ""))
    return spec


class JitterSpec(_Strict):
    distribution: Literal["uniform", "normal", "histogram"]
    spread: float | None = Field(None, gt=0, description="uniform: the extra delay is uniform on [-spread, spread]")
    sigma: float | None = Field(None, gt=0, description="normal: standard deviation [s], truncated so the delay "
                                                         "stays within [0, max_delay]")
    file: str | None = Field(None, description="histogram: CSV of observed values [s] (one column) or value, "
                                               "weight (two), relative to the scenario file")

    @model_validator(mode="after")
    def _keys(self):
        need = {"uniform": "spread", "normal": "sigma", "histogram": "file"}[self.distribution]
        return _exactly_the_key(self, need, ("spread", "sigma", "file"), f"distribution {self.distribution}")


class LossSpec(_Strict):
    model: Literal["bernoulli", "gilbert_elliott"] = "bernoulli"
    rate: float | None = Field(None, ge=0, lt=1, description="mean fraction of packets lost")
    burst: float | None = Field(None, ge=1, description="gilbert_elliott: mean length of a loss burst [packets]")
    p: float | None = Field(None, gt=0, le=1, description="gilbert_elliott: P(good -> bad) per packet")
    r: float | None = Field(None, gt=0, le=1, description="gilbert_elliott: P(bad -> good) per packet")
    loss_good: float = Field(0.0, ge=0, le=1, description="gilbert_elliott: loss probability in the good state")
    loss_bad: float = Field(1.0, ge=0, le=1, description="gilbert_elliott: loss probability in the bad state")

    @model_validator(mode="after")
    def _keys(self):
        if self.model == "bernoulli":
            if self.rate is None:
                raise ValueError("bernoulli loss needs rate")
            extra = [k for k in ("burst", "p", "r") if getattr(self, k) is not None]
            if extra:
                raise ValueError(f"{', '.join(extra)} apply to model gilbert_elliott, not bernoulli")
        elif (self.rate is None) == (self.p is None and self.r is None) or (self.rate is None) != (self.burst is None):
            raise ValueError("gilbert_elliott loss needs either rate and burst, or p and r")
        elif self.rate is None and (self.p is None or self.r is None):
            raise ValueError("gilbert_elliott loss needs both p and r")
        return self


def _delay_kind(value) -> str:
    if isinstance(value, SawtoothDelaySpec) or (isinstance(value, dict) and "sawtooth" in value):
        return "SawtoothDelaySpec"
    return "TableDelaySpec" if isinstance(value, (dict, TableDelaySpec)) else "float"


#: one of several forms, chosen by the value's shape, so that an error speaks of the form the user wrote only
DelayValue = Annotated[Union[Annotated[float, Tag("float")], Annotated[TableDelaySpec, Tag("TableDelaySpec")],
                             Annotated[SawtoothDelaySpec, Tag("SawtoothDelaySpec")]], Discriminator(_delay_kind)]


class ChannelSpec(_Strict):
    delay: DelayValue = Field(
        0.0, description="constant delay [s], {table: [[t, d], ...]} or {sawtooth: {low, high, period}}")
    jitter: JitterSpec | None = None
    loss: LossSpec | None = None
    every: int = Field(1, ge=1, description="deliver every k-th sample of the source (rate reduction)")
    order: Literal["in_order", "reorder"] = Field(
        "in_order", description="in_order: a late sample never replaces a newer one; reorder: every arrival does")
    max_delay: float | None = Field(None, gt=0, description="largest delay a packet can have [s]: sizes the delay "
                                                             "line (default: the largest the model gives)")
    seed: int | None = Field(None, ge=0, description="default: from the scenario's seed and the channel's name")
    description: str | None = None

    @field_validator("delay")
    @classmethod
    def _delay(cls, value):
        if isinstance(value, float) and value < 0:
            raise ValueError(f"delay {value:g} s is negative")
        return value


class ConnectionSpec(_Strict):
    source: str = Field(alias="from")
    to: str
    delay: float = Field(0.0, ge=0, description="communication delay [s]")
    channel: Annotated[Union[Annotated[str, Tag("str")], Annotated[ChannelSpec, Tag("ChannelSpec")]],
                       Discriminator(lambda v: "str" if isinstance(v, str) else "ChannelSpec")] | None = Field(
        None, description="a channel model: the name of one under channels: (connections naming the same channel "
                          "share one realisation) or a channel mapping of this connection's own")
    initial: bool | float | list[bool | float] | None = Field(
        None, description="value the input receives before the first delayed sample arrives "
                          "(default: the source's output after initialization)")
    description: str | None = None


class LinkChangeSpec(ChannelSpec):
    """An event's change of a channel: the keys given replace the channel's, for packets sent from then on."""

    connection: int | str | None = Field(None, description="index of the scenario connection (0-based) or "
                                                            "'FROM -> TO'")
    channel: str | None = Field(None, description="a channel under channels: (every connection naming it)")
    delay: DelayValue | None = None  # type: ignore[assignment]  (None: keep the channel's)
    every: int | None = Field(None, ge=1)  # type: ignore[assignment]
    order: Literal["in_order", "reorder"] | None = None  # type: ignore[assignment]

    @model_validator(mode="after")
    def _one_target(self):
        if (self.connection is None) == (self.channel is None):
            raise ValueError("name either connection: (index or 'FROM -> TO') or channel: (a name under channels:)")
        return self


#: a standard deviation: zero (no noise) or more
_NonNegative = Annotated[float, Field(ge=0)]


class FaultSpec(_Strict):
    connection: int | str = Field(description="index of the scenario connection (0-based) or 'FROM -> TO'")
    kind: Literal["stuck", "bias", "dropout", "noise"] = Field(
        description="stuck: the receiver keeps the value it had; bias: value added; dropout: no sample arrives; "
                    "noise: normal noise of standard deviation sigma added")
    duration: float | None = Field(None, gt=0, description="[s]; default: to the end of the run")
    value: float | list[float] | None = Field(None, description="bias: added to every element (or one each)")
    sigma: _NonNegative | list[_NonNegative] | None = Field(None, description="noise: standard deviation >= 0 (or "
                                                                               "one per element)")

    @model_validator(mode="after")
    def _keys(self):
        return _exactly_the_key(self, {"bias": "value", "noise": "sigma"}.get(self.kind), ("value", "sigma"),
                                f"a {self.kind} fault")


class EventSpec(_Strict):
    at: float | None = Field(None, description="time [s]: fires at the first communication point at or after it")
    when: str | None = Field(None, description="condition 'SIGNAL OP NUMBER' on a signal, e.g. 'plant.p[3] < -1.0' "
                                               "(OP one of < <= > >=; SIGNAL may be 'A - B')")
    repeat: bool | float = Field(False, description="at: a period [s] to fire again; when: true to fire each time "
                                                    "the condition becomes true again")
    description: str | None = None
    set: dict[str, Any] = Field(default_factory=dict, description="COMPONENT.NAME: value, for tunable "
                                                                  "parameters and inputs no connection drives")
    override: dict[str, Any] = Field(default_factory=dict, description="COMPONENT.VARIABLE: value replacing an "
                                     "output (what every reader and the recording see) or an input")
    bias: dict[str, Any] = Field(default_factory=dict, description="COMPONENT.VARIABLE: value added to an output or "
                                                                   "an input")
    reset: list[str] = Field(default_factory=list, description="COMPONENT.VARIABLE whose override or bias ends")
    link: LinkChangeSpec | list[LinkChangeSpec] | None = None
    fault: FaultSpec | list[FaultSpec] | None = None
    stop: bool | str | None = Field(None, description="end the run here (status stopped); a text is the reason")

    @model_validator(mode="after")
    def _trigger(self):
        if (self.at is None) == (self.when is None):
            raise ValueError("give either at: (a time) or when: (a condition)")
        if self.at is not None and not isinstance(self.repeat, bool) and self.repeat <= 0:
            raise ValueError(f"repeat: {self.repeat:g} s must be a positive period")
        if self.when is not None and not isinstance(self.repeat, bool):
            raise ValueError("a condition's repeat is true or false (fire again each time it becomes true)")
        if not (self.set or self.override or self.bias or self.reset or self.link or self.fault or self.stop):
            raise ValueError("the event does nothing: give set, override, bias, reset, link, fault or stop")
        return self


class RecordSpec(_Strict):
    interval: float | None = Field(None, gt=0, description="recording interval [s], a multiple of base_step")
    variables: list[str] | Literal["all"] = "all"


class DivergenceSpec(_Strict):
    """When a quadrotor flight has failed (a QuadrotorPlant and a Reference in the system): the run ends as
    diverged at the first base step beyond any of these."""
    distance: float | None = Field(None, gt=0, description="largest distance |p - p_d| of the vehicle from the "
                                                           "reference [m]")
    tilt: float | None = Field(None, gt=0, le=180, description="largest tilt, the angle between the body z axis "
                                                               "and the vertical, acos(cos(roll) cos(pitch)) [deg]")
    ground: float | None = Field(None, description="height of the ground [m], up (-p[3] in NED): the vehicle "
                                                   "below it has fallen")

    @model_validator(mode="after")
    def _some(self):
        if self.distance is None and self.tilt is None and self.ground is None:
            raise ValueError("give at least one of distance [m], tilt [deg], ground [m]")
        return self


class Scenario(_Strict):
    name: str | None = None
    description: str | None = None
    thesis: str | None = Field(None, description="where in the thesis this scenario comes from")
    stop_time: float = Field(gt=0)
    base_step: float = Field(gt=0)
    start_time: float = 0.0
    algorithm: Literal["gauss-seidel", "jacobi"] = "gauss-seidel"
    delay_rounding: Literal["error", "nearest"] = "error"
    seed: int = 0
    implementation: Literal["python", "native"] | None = Field(
        None, description="the implementation of every built-in FMU: python (the pythonfmu FMUs) or native (their "
                          "C twins; an FMU without a twin stays python); a component's own implementation wins")
    fmi_version: Literal[2, 3] | None = Field(
        None, description="the FMI version of every built-in FMU: 2 (default) or 3 (their FMI 3.0 FMUs; an FMU "
                          "without an FMI 3.0 build stays 2.0); a component's own fmi_version wins")
    divergence_limit: float | None = Field(
        None, gt=0, description="end the run as diverged when a connected or recorded signal exceeds this "
                                "magnitude")
    divergence: DivergenceSpec | None = Field(
        None, description="quadrotor scenarios: end the run as diverged when the vehicle is farther than distance "
                          "from the reference, tilted beyond tilt, or below the ground")
    components: dict[str, ComponentSpec] = Field(min_length=1)
    connections: list[ConnectionSpec] = Field(default_factory=list)
    channels: dict[str, ChannelSpec] = Field(default_factory=dict, description="named channel models (one "
                                             "realisation each, shared by the connections that name it)")
    record: RecordSpec = Field(default_factory=RecordSpec)
    events: list[EventSpec] = Field(default_factory=list, description="what happens during the run "
                                                                      "(orchestrator/scenario/events.py)")
    events_file: str | None = Field(None, description="a libcosim scenario file (JSON or YAML: time-based "
                                                      "override / bias / reset of variables), relative to this file")

    @field_validator("components")
    @classmethod
    def _names(cls, value: dict[str, ComponentSpec]) -> dict[str, ComponentSpec]:
        for name in value:
            if not NAME.match(name):
                raise ValueError(f"component name {name!r} must be an identifier (letters, digits, _)")
        return value


_FIELDS = {
    (): Scenario, ("components", "*"): ComponentSpec, ("connections", "*"): ConnectionSpec, ("record",): RecordSpec,
    ("components", "*", "curve"): CurveSpec, ("divergence",): DivergenceSpec,
    ("channels", "*"): ChannelSpec, ("connections", "*", "channel"): ChannelSpec,
    ("channels", "*", "jitter"): JitterSpec, ("connections", "*", "channel", "jitter"): JitterSpec,
    ("channels", "*", "loss"): LossSpec, ("connections", "*", "channel", "loss"): LossSpec,
    ("channels", "*", "delay"): TableDelaySpec, ("connections", "*", "channel", "delay"): TableDelaySpec,
    ("events", "*"): EventSpec, ("events", "*", "link"): LinkChangeSpec, ("events", "*", "link", "*"): LinkChangeSpec,
    ("events", "*", "fault"): FaultSpec, ("events", "*", "fault", "*"): FaultSpec,
    ("channels", "*", "delay", "sawtooth"): SawtoothSpec,
    ("connections", "*", "channel", "delay", "sawtooth"): SawtoothSpec,
}


#: the tags of the forms a value can take (DelayValue, ConnectionSpec.channel), left out of error locations
_MODEL_NAMES = {"ChannelSpec", "TableDelaySpec", "SawtoothDelaySpec"}


class LoadedScenario:
    """A validated scenario with where it came from (for relative paths, errors and the scenario hash).

    ``raw`` is the effective document: the base chain merged, the overrides applied, no ``base:`` key left;
    ``bases`` the files of the base chain, nearest first (empty for a scenario without a base)."""

    def __init__(self, spec: Scenario, path: Path, lines: dict[tuple, int], raw: dict, overrides: list[str],
                 bases: list[Path] | None = None):
        self.spec, self.path, self.lines, self.raw, self.overrides = spec, path, lines, raw, overrides
        self.bases = list(bases or [])
        #: what the last system.resolve put on the grid (delay_rounding: nearest), and its notes
        self.roundings: list[dict] = []
        self.rounding_notes: list[str] = []

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem

    def error(self, key: tuple, problem: str) -> ScenarioError:
        line = _line_of(self.lines, key)
        return ScenarioError(_file_of(line, str(self.path)), _key_text(key), problem, line)

    def hash(self) -> str:
        """sha256 of the effective scenario (file content after --set overrides), canonical JSON."""
        text = json.dumps(self.raw, sort_keys=True, separators=(",", ":"), default=str)
        return hashlib.sha256(text.encode()).hexdigest()

    def resolved_text(self) -> str:
        """The effective scenario as one self-contained YAML file (what a results folder keeps): no base, the
        overrides applied, file paths absolute; loading it gives the same validated scenario."""
        chain = " <- ".join(str(p) for p in [self.path, *self.bases])
        header = [f"# The scenario as run: {chain}" if self.bases else f"# The scenario as run: {self.path}"]
        if self.bases:
            header.append("# (its base chain merged into one file)")
        if self.overrides:
            header.append(f"# with --set {' '.join(self.overrides)}")
        header.append("# (relative file paths made absolute, so that it runs from any folder)")
        document = copy.deepcopy(self.raw)
        _rewrite_paths(document, lambda value: str((self.path.parent / value).resolve()))
        return "\n".join(header) + "\n" + dump_document(document)


def load_scenario(path: str | Path, overrides: list[str] | None = None) -> LoadedScenario:
    path = Path(path)
    if path.suffix.lower() == ".ssp":  # an SSP 1.0 archive (orchestrator/exchange/ssp_import.py)
        from orchestrator.fmi.fmu import MAX_ARCHIVE_BYTES
        from orchestrator.exchange.ssp_import import ssp_scenario

        check_regular(path, MAX_ARCHIVE_BYTES, "SSP archive")
        raw, lines, _ = ssp_scenario(path)
        return scenario_from_mapping(raw, path, lines, overrides)
    raw, lines = load_yaml_file(path, "scenario")
    return scenario_from_mapping(raw, path, lines, overrides)


def scenario_from_mapping(raw: dict, path: str | Path, lines: dict[tuple, int] | None = None,
                          overrides: list[str] | None = None, bases: list[Path] | None = None) -> LoadedScenario:
    """A scenario from a mapping already in memory (a campaign's edited copy of a scenario file), validated and
    overridden exactly like ``load_scenario``. ``path`` names the file in errors and anchors relative FMU paths
    and a ``base:`` (it need not exist); ``lines`` maps key paths to line numbers for the messages. ``raw`` is
    modified by the overrides: pass a copy. A ``base:`` is merged first, the overrides apply to the merged
    document; ``bases``: the chain already merged into ``raw`` (a loaded scenario edited again)."""
    path = Path(path)
    lines = dict(lines or {})
    if not isinstance(raw, dict):
        raise ScenarioError(str(path), "", f"expected a mapping of scenario keys at the top level, got "
                                           f"{type(raw).__name__}")
    bases = list(bases or [])
    if "base" in raw:
        raw, lines, bases = merge_bases(raw, lines, path)
    overrides = list(overrides or [])
    for item in overrides:
        _apply_override(raw, item, str(path))
    try:
        spec = Scenario.model_validate(raw)
    except ValidationError as exc:
        raise format_validation_error(exc, str(path), lines, _allowed_keys) from None
    return LoadedScenario(spec, path.resolve(), lines, raw, overrides, bases)


def _apply_override(raw: dict, item: str, file: str) -> None:
    """--set comp.name=value: a parameter (or start value, if the scenario has it there) of a component;
    --set key=value: a top-level scenario key such as stop_time."""
    if "=" not in item:
        raise UserError(f"--set {item!r}: expected COMPONENT.NAME=VALUE (e.g. --set plant.A=[[-1.0]]) or "
                        f"KEY=VALUE for a top-level key (e.g. --set stop_time=5)")
    target, text = item.split("=", 1)
    set_value(raw, target, parse_yaml_value(text, f"--set {item!r}"), file, f"--set {item!r}")


#: top-level keys --set does not replace whole (they are edited key by key, or not at all)
_STRUCTURE = ("components", "connections", "record", "channels", "events")


def set_value(raw: dict, target: str, value: Any, file: str, what: str | None = None) -> None:
    """What --set does, with the value already parsed: ``target`` is COMPONENT.NAME or a top-level key."""
    what = what or f"set {target!r}"
    if "." not in target:
        if target in _STRUCTURE or target not in Scenario.model_fields:
            allowed = [k for k in Scenario.model_fields if k not in _STRUCTURE]
            raise UserError(f"{what}: {target!r} is not a top-level key that --set can change"
                            f"{did_you_mean(target, allowed)}; those are: {', '.join(allowed)}")
        raw[target] = value
        return
    comp, name = target.split(".", 1)
    if comp == "channels":  # channels.NAME.KEY[.KEY...]: a key of a named channel (a campaign's loss rate)
        _set_channel_key(raw, name, value, file, what)
        return
    if comp == "divergence":  # divergence.distance|tilt|ground: one criterion (the schema checks the name)
        if not isinstance(raw.get("divergence"), dict):
            raw["divergence"] = {}
        raw["divergence"][name] = value
        return
    components = raw.get("components") or {}
    if comp == "components":  # components.NAME.KEY: a key of the component itself (implementation, fmu, step)
        _set_component_key(raw, name, value, file, what)
        return
    if comp not in components:
        raise UserError(f"{what}: {file} has no component {comp!r}{did_you_mean(comp, components)}")
    entry = components[comp] if isinstance(components[comp], dict) else {}
    section = "start" if name in (entry.get("start") or {}) else "parameters"
    entry.setdefault(section, {})
    if entry[section] is None:
        entry[section] = {}
    entry[section][name] = value


#: the keys of a component that components.NAME.KEY sets (its parameters and start values are NAME.PARAMETER)
COMPONENT_KEYS = tuple(k for k in ComponentSpec.model_fields if k not in ("parameters", "start", "curve"))


def _set_component_key(raw: dict, path: str, value: Any, file: str, what: str) -> None:
    components = raw.get("components") or {}
    name, _, key = path.partition(".")
    if name not in components:
        raise UserError(f"{what}: {file} has no component {name!r}{did_you_mean(name, components)}")
    if key not in COMPONENT_KEYS:
        raise UserError(f"{what}: components.{name}.KEY sets a key of the component itself, one of "
                        f"{', '.join(COMPONENT_KEYS)}{did_you_mean(key, COMPONENT_KEYS)}; a parameter is "
                        f"{name}.PARAMETER=VALUE")
    if not isinstance(components[name], dict):
        components[name] = {}
    components[name][key] = value


def _set_channel_key(raw: dict, path: str, value: Any, file: str, what: str) -> None:
    channels = raw.get("channels") or {}
    name, _, keys = path.partition(".")
    if name not in channels:
        raise UserError(f"{what}: {file} has no channel {name!r} under channels:{did_you_mean(name, channels)}")
    if not keys:
        raise UserError(f"{what}: name a key of channel {name!r}, e.g. channels.{name}.loss.rate=0.05")
    entry = channels[name]
    parts = keys.split(".")
    for part in parts[:-1]:
        if not isinstance(entry.get(part), dict):
            entry[part] = {}
        entry = entry[part]
    entry[parts[-1]] = value


# ---------------------------------------------------------------------- scenario inheritance (base:)
#: the most files a base chain may have below the scenario itself: a family of variants needs two or three
MAX_BASE_DEPTH = 16


class SourceLine(int):
    """A line number that knows its file: the keys of a merged scenario come from the files of its base chain."""

    file: str

    def __new__(cls, line: int, file: str):
        self = super().__new__(cls, line)
        self.file = file
        return self

    def __getnewargs__(self):  # so that pickle and deepcopy keep the file
        return int(self), self.file


def _file_of(line: int | None, default: str) -> str:
    return getattr(line, "file", None) or default


def load_document(path: str | Path, what: str = "scenario") -> tuple[dict, dict[tuple, int], list[Path]]:
    """The document of a scenario file with its base chain merged (not validated): (document, the file and line
    of every key path, the base files nearest first), for readers that want the keys, not a run."""
    raw, lines = load_yaml_file(Path(path), what)
    if not isinstance(raw, dict) or "base" not in raw:
        return raw, lines, []
    return merge_bases(raw, lines, Path(path))


def merge_bases(raw: dict, lines: dict[tuple, int], path: Path,
                chain: tuple[Path, ...] = ()) -> tuple[dict, dict[tuple, int], list[Path]]:
    """``raw``, the document of ``path`` with a ``base:`` key, merged over its base (itself merged over its own
    base first): (merged document without ``base``, lines with their files, the base files nearest first).
    A base file is read like the scenario itself (a regular file within the size and YAML limits); a missing
    one, a cycle or a chain longer than MAX_BASE_DEPTH is a ScenarioError at the ``base:`` that leads there."""
    path = Path(path)
    file = str(path)
    lines = {k: v if isinstance(v, SourceLine) else SourceLine(v, file) for k, v in lines.items()}
    raw = dict(raw)
    ref = raw.pop("base")
    line = lines.get(("base",))

    def problem(text: str) -> ScenarioError:
        return ScenarioError(_file_of(line, file), "base", text, line)

    if not isinstance(ref, str) or not ref.strip():
        raise problem(f"expected the path of the scenario this one builds on, relative to this file; got {ref!r}")
    base_path = Path(ref).expanduser()
    if not base_path.is_absolute():
        base_path = path.parent / base_path
    chain = chain + (path.resolve(),)
    if base_path.resolve() in chain:
        loop = " -> ".join(str(p) for p in chain + (base_path.resolve(),))
        raise problem(f"{ref} leads back to a file of the chain, a base of itself: {loop}")
    if len(chain) > MAX_BASE_DEPTH:
        raise problem(f"the chain of bases is longer than {MAX_BASE_DEPTH} files (does it go round through "
                      f"symbolic links?); merge some of them")
    try:
        base_raw, base_lines = load_yaml_file(base_path, "base scenario")
    except InputFileError as exc:  # (a base that is not YAML or not UTF-8: the message names the base already)
        raise problem(str(exc)) from None
    if not isinstance(base_raw, dict):
        raise ScenarioError(str(base_path), "", f"the base of {file} must be a mapping of scenario keys at the top "
                                                f"level, got {type(base_raw).__name__}")
    base_lines = {k: SourceLine(v, str(base_path)) for k, v in base_lines.items()}
    bases = [base_path.resolve()]
    if "base" in base_raw:
        base_raw, base_lines, further = merge_bases(base_raw, base_lines, base_path, chain)
        bases += further
    if base_path.resolve().parent != path.resolve().parent:  # the base's own relative paths, seen from here
        base_dir, here = base_path.resolve().parent, path.resolve().parent
        _rewrite_paths(base_raw, lambda value: os.path.relpath(base_dir / value, here))
    merged_lines: dict[tuple, int] = {}
    merged = merge_over(base_raw, raw, base_lines, lines, merged_lines, file)
    return merged, merged_lines, bases


def merge_over(base: dict, child: dict, base_lines: dict[tuple, int], child_lines: dict[tuple, int],
               merged_lines: dict[tuple, int], file: str = "") -> dict:
    """``child`` merged over ``base``: mappings key by key, recursively; a component given as null removed;
    ``connections`` by their ``to`` end (a child's connection to an input the base connects replaces the base's
    in its place, ``{to: X, remove: true}`` drops it, others are appended); ``events`` and ``record.variables``
    appended; any other value (lists included) replaced. ``merged_lines`` receives the line (and file) of every
    key path of the result, from the document that gave it; ``file`` names the child in errors."""
    merger = _Merger(base_lines, child_lines, merged_lines, file)
    return merger.mapping(base, child, ())


class _Merger:
    def __init__(self, base_lines: dict, child_lines: dict, out: dict, file: str):
        self.base, self.child, self.out, self.file = _LineIndex(base_lines), _LineIndex(child_lines), out, file

    def error(self, key: tuple, text: str) -> ScenarioError:
        line = _line_of(self.child.lines, key)
        return ScenarioError(_file_of(line, self.file), _key_text(key), text, line)

    def mark(self, key: tuple) -> None:
        """The line of a key both documents have: the child's, which says what changes there."""
        if key in self.child.lines:
            self.out[key] = self.child.lines[key]

    def mapping(self, base: dict, child: dict, path: tuple) -> dict:
        merged = dict(base)
        for key in base:
            if key not in child:
                self.base.copy(path + (key,), path + (key,), self.out)
        for key, value in child.items():
            here, old = path + (key,), base.get(key)
            if path == ("components",) and value is None:
                if key not in base:
                    raise self.error(here, f"null removes a component of the base, and the base has no component "
                                           f"{key!r}{did_you_mean(str(key), base)}")
                del merged[key]
                continue
            if key in base and isinstance(old, dict) and isinstance(value, dict):
                self.mark(here)
                merged[key] = self.mapping(old, value, here)
            elif here == ("connections",) and isinstance(old, list) and isinstance(value, list):
                merged[key] = self.connections(old, value, here)
            elif here in (("events",), ("record", "variables")) and isinstance(old, list) and isinstance(value, list):
                # (a variable the base records already is not recorded twice)
                added = [j for j, v in enumerate(value) if here == ("events",) or v not in old]
                merged[key] = old + [value[j] for j in added]
                self.mark(here)
                self.items([("base", i) for i in range(len(old))] + [("child", j) for j in added], here)
            else:
                merged[key] = value
                self.child.copy(here, here, self.out)
        return merged

    def connections(self, base: list, child: list, path: tuple) -> list:
        merged = list(base)
        origin = [("base", i) for i in range(len(base))]
        for j, conn in enumerate(child):
            to = conn.get("to") if isinstance(conn, dict) else None
            at = next((i for i, c in enumerate(merged) if origin[i][0] == "base" and isinstance(c, dict)
                       and to is not None and c.get("to") == to), None)
            if isinstance(conn, dict) and "remove" in conn:
                extra = sorted(str(k) for k in conn if k not in ("to", "remove"))
                if conn["remove"] is not True or to is None or extra:
                    raise self.error(path + (j,), "a removal is {to: COMPONENT.INPUT, remove: true} and nothing "
                                                  "else" + (f" (it also has {', '.join(extra)})" if extra else ""))
                if at is None:
                    targets = [c.get("to") for c in base if isinstance(c, dict) and isinstance(c.get("to"), str)]
                    raise self.error(path + (j, "to"), f"the base has no connection to {to!r} to remove"
                                                       f"{did_you_mean(str(to), targets)}")
                del merged[at], origin[at]
            elif at is not None:
                merged[at], origin[at] = conn, ("child", j)
            else:
                merged.append(conn)
                origin.append(("child", j))
        self.mark(path)
        self.items(origin, path)
        return merged

    def items(self, origin: list[tuple[str, int]], path: tuple) -> None:
        for i, (side, j) in enumerate(origin):
            (self.base if side == "base" else self.child).copy(path + (j,), path + (i,), self.out)


class _LineIndex:
    """The lines of one document, found by key-path prefix (a merged subtree takes all the lines under it)."""

    def __init__(self, lines: dict[tuple, int]):
        self.lines = lines
        self._under: dict[tuple, list[tuple]] | None = None

    def copy(self, source: tuple, target: tuple, out: dict) -> None:
        if self._under is None:
            self._under = {}
            for key in self.lines:
                for n in range(len(key) + 1):
                    self._under.setdefault(key[:n], []).append(key)
        for key in self._under.get(source, ()):
            out[target + key[len(source):]] = self.lines[key]


def _rewrite_paths(document: dict, change: Callable[[str], str]) -> None:
    """Apply ``change`` to every relative file path of a scenario document (FMU files, input tables, CURVE keys,
    the events file, jitter histograms), in place; built-in FMU names, absolute and ~ paths stay."""
    from orchestrator.fmi.build import builtin_components

    builtins = builtin_components()

    def fix(mapping: Any, key: str) -> None:
        value = mapping.get(key) if isinstance(mapping, dict) else None
        if isinstance(value, str) and not (key == "fmu" and value in builtins) and not value.startswith("~") \
                and not Path(value).is_absolute():
            mapping[key] = change(value)

    def channel(spec: Any) -> None:
        fix(spec.get("jitter") if isinstance(spec, dict) else None, "file")

    def each(value: Any) -> list:
        return list(value.values()) if isinstance(value, dict) else value if isinstance(value, list) else []

    for component in each(document.get("components")):
        for key in ("fmu", "inputs_from"):
            fix(component, key)
        for key in ("server_key", "client_key"):
            fix(component.get("curve") if isinstance(component, dict) else None, key)
    fix(document, "events_file")
    for spec in each(document.get("channels")):
        channel(spec)
    for connection in each(document.get("connections")):
        channel(connection.get("channel") if isinstance(connection, dict) else None)
    for event in each(document.get("events")):
        link = event.get("link") if isinstance(event, dict) else None
        for spec in link if isinstance(link, list) else [link]:
            channel(spec)


def dump_document(document: dict) -> str:
    """A scenario document as YAML text that loads back to the same document (leaf lists and mappings in flow
    style, keys in their order)."""
    return yaml.safe_dump(document, sort_keys=False, default_flow_style=None, allow_unicode=True, width=118)


# ---------------------------------------------------------------------- YAML with line numbers
#: Scenario and campaign files are small hand-written texts; these limits keep a hostile or broken file (a YAML
#: alias bomb expands 342 bytes into billions of values) from taking the machine's time and memory.
MAX_FILE_BYTES = 4 * 1024 * 1024
MAX_VALUES = 100_000  # scalars, mappings and sequences after alias expansion
MAX_DEPTH = 100


def load_yaml_file(path: Path, what: str = "scenario") -> tuple[Any, dict[tuple, int]]:
    """The mapping of a scenario or campaign file and the line of every key path, read within the limits above;
    a file that is too large, not UTF-8 or not YAML is a UserError naming the file and line."""
    return _load_yaml(read_text_file(path, what), str(path))


def read_text_file(path: Path, what: str = "scenario") -> str:
    """The text of a scenario or campaign file (at most MAX_FILE_BYTES, UTF-8), or a UserError saying why not."""
    path = Path(path)
    data = read_bounded(path, MAX_FILE_BYTES, f"{what} file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise UserError(f"{path}:{line}: the {what} file is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                        f"{exc.start}); save it as UTF-8") from None
    return text


def parse_yaml_value(text: str, where: str) -> Any:
    """One YAML value given on the command line (--set), within the same limits as a file."""
    node = _compose(text, where, "the value")
    if node is None:
        return None
    return _construct(node, (), {}, yaml.SafeLoader(""), where, _Budget(where))


def _compose(text: str, file: str, what: str = "the file"):
    """The YAML node graph of a text (aliases not expanded yet), or a UserError naming file and line."""
    if len(text) > MAX_FILE_BYTES:
        raise UserError(f"{file}: {what} is too large ({len(text)} characters, limit {MAX_FILE_BYTES})")
    try:
        return yaml.compose(text, Loader=yaml.SafeLoader)
    except RecursionError:
        raise UserError(f"{file}: {what} is not valid YAML: nested too deeply (the parser gave up)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{file}:{mark.line + 1}" if mark else file
        raise UserError(f"{where}: {what} is not valid YAML: {getattr(exc, 'problem', None) or exc}") from None


class _Budget:
    """Counts the values built from the YAML node graph: aliases make that graph a DAG whose expansion can be
    exponential in the file size, so construction stops at MAX_VALUES (and at a node that contains itself)."""

    def __init__(self, file: str):
        self.file, self.left, self.active = file, MAX_VALUES, set()

    def spend(self, node, path: tuple) -> None:
        self.left -= 1
        if self.left < 0:
            raise ScenarioError(self.file, _key_text(path), f"the file expands to more than {MAX_VALUES} values "
                                                            "(YAML aliases repeated inside one another?)",
                                node.start_mark.line + 1)
        if len(path) > MAX_DEPTH:
            raise ScenarioError(self.file, _key_text(path[:3]) + "...", f"nested more than {MAX_DEPTH} levels deep",
                                node.start_mark.line + 1)


def _load_yaml(text: str, file: str) -> tuple[Any, dict[tuple, int]]:
    node = _compose(text, file)
    if node is None:
        raise ScenarioError(file, "", "the file is empty; expected a scenario mapping")
    lines: dict[tuple, int] = {}
    loader = yaml.SafeLoader("")
    return _construct(node, (), lines, loader, file, _Budget(file)), lines


def _construct(node, path: tuple, lines: dict, loader, file: str, budget: _Budget) -> Any:
    budget.spend(node, path)
    if path not in lines:  # an aliased node keeps the line of its first use
        lines[path] = node.start_mark.line + 1
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        if id(node) in budget.active:
            raise ScenarioError(file, _key_text(path), "a YAML alias refers to a node that contains it",
                                node.start_mark.line + 1)
        budget.active.add(id(node))
        try:
            if isinstance(node, yaml.MappingNode):
                out: dict = {}
                for key_node, value_node in node.value:
                    if not isinstance(key_node, yaml.ScalarNode):
                        raise ScenarioError(file, _key_text(path), "a mapping key must be a plain value",
                                            key_node.start_mark.line + 1)
                    key = loader.construct_object(key_node, deep=True)
                    try:
                        hash(key)
                    except TypeError:
                        raise ScenarioError(file, _key_text(path), "a mapping key must be a plain value",
                                            key_node.start_mark.line + 1) from None
                    if key in out:
                        raise ScenarioError(file, _key_text(path + (key,)), "key given twice",
                                            key_node.start_mark.line + 1)
                    out[key] = _construct(value_node, path + (key,), lines, loader, file, budget)
                    lines[path + (key,)] = key_node.start_mark.line + 1
                return out
            return [_construct(v, path + (i,), lines, loader, file, budget) for i, v in enumerate(node.value)]
        finally:
            budget.active.discard(id(node))
    return loader.construct_object(node, deep=True)


def _key_text(key: tuple) -> str:
    out = ""
    for part in key:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _line_of(lines: dict[tuple, int], key: tuple) -> int | None:
    key = tuple(key)
    while key not in lines and key:
        key = key[:-1]
    return lines.get(key)


def format_validation_error(exc: ValidationError, file: str, lines: dict,
                            allowed_keys: Callable[[tuple], list[str]]) -> ScenarioError:
    """One error naming file:line, key path and what was expected for each problem pydantic found (at most 6);
    ``allowed_keys(loc)`` lists the keys allowed in the mapping at ``loc`` (for unknown-key suggestions)."""
    messages = []
    first: tuple = ()
    for err in exc.errors()[:6]:
        # drop pydantic's union-member and validator labels from the location: users see their own keys only
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and ("[" in p or p in (
            "int", "str", "float", "bool", "function-after", "function-before") or p in _MODEL_NAMES)))
        if not messages:
            first = loc
        kind = err["type"]
        if kind == "extra_forbidden":
            allowed = allowed_keys(loc[:-1])
            msg = f"unknown key{did_you_mean(str(loc[-1]), allowed)}; allowed here: {', '.join(sorted(allowed))}"
        elif kind == "missing":
            msg = "required key is missing"
        elif kind == "value_error":
            msg = str(err["msg"]).removeprefix("Value error, ")
        else:
            msg = f"{err['msg']}, got {err.get('input')!r}"
        line = _line_of(lines, loc)
        where = f"{_file_of(line, file)}:{line}" if line else file
        messages.append(f"{where}: {_key_text(loc)}: {msg}" if loc else f"{where}: {msg}")
    if len(exc.errors()) > 6:
        messages.append(f"... and {len(exc.errors()) - 6} more problems")
    line = _line_of(lines, first)
    error = ScenarioError(_file_of(line, file), _key_text(first), "", line)
    error.args = ("\n".join(messages),)
    return error


def _allowed_keys(loc: tuple) -> list[str]:
    pattern = tuple("*" if isinstance(p, int) or (i == 1 and loc[0] in ("components", "channels")) else p
                    for i, p in enumerate(loc))
    model = _FIELDS.get(pattern)
    if model is None:
        return []
    # (base: is merged away before validation, and allowed at the top level all the same)
    return [f.alias or name for name, f in model.model_fields.items()] + (["base"] if not loc else [])
