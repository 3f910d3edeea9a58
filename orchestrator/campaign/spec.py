"""Campaign files: YAML, validated against a schema, expanded into variations, each checked against its scenario.

A campaign names a base scenario, the connection delays to vary, the search range and tolerance, the variations
of other parameters and the stability criterion; README.md, "Delay-margin campaigns", documents the keys.
Errors name the campaign file, the line and the key path, like scenario errors (orchestrator/scenario/schema.py).
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from orchestrator.errors import ScenarioError, UserError, did_you_mean
from orchestrator.scenario.schema import (COMPONENT_KEYS, NAME, Scenario, _key_text, _line_of, _load_yaml,
                                          dump_document, format_validation_error, load_yaml_file, merge_bases,
                                          read_text_file)
from orchestrator.campaign.search import SearchSpec
from orchestrator.engine.stability import Criterion
from orchestrator.scenario.values import parse_signal

GRID_TOL = 1e-9


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class LinkSpec(_Strict):
    connection: int | str = Field(description="index of the scenario connection (0-based), or 'FROM -> TO'")
    scale: float = Field(1.0, gt=0, description="this link's delay is scale x the searched delay")


class _GridSearchSpec(_Strict):
    """What the delay search and a parameter search share: a bracket on a grid, bisected or multisected."""

    range: list[float] = Field(min_length=2, max_length=2, description="[low, high] search bracket")
    tolerance: float = Field(gt=0, description="width of the final bracket")
    method: Literal["bisection", "multisection"] = "bisection"
    points: int = Field(1, ge=1, le=64, description="multisection: values per round")
    spot_check: int = Field(0, ge=0, le=20, description="values sampled below the margin (monotonicity check)")
    extra: list[float] = Field(default_factory=list, description="values run for every variation besides the "
                                                                 "search (trend plots)")

    @model_validator(mode="after")
    def _check(self):
        lo, hi = self.range
        if lo < 0 or hi <= lo:
            raise ValueError(f"range must be [low, high] with 0 <= low < high, got {self.range}")
        if self.method == "bisection" and self.points != 1:
            raise ValueError("points applies to method: multisection (bisection tests one value per round)")
        if any(d < 0 for d in self.extra):
            raise ValueError(f"extra values must be >= 0, got {self.extra}")
        return self


class DelaySpec(_GridSearchSpec):
    links: list[LinkSpec] = Field(min_length=1, description="connections whose delay is varied, scaled together "
                                                            "(a connection with a channel: the channel's delay)")
    resolution: float | None = Field(None, gt=0, description="delay grid [s] (default: the coarsest that keeps "
                                                             "every link on its receiver's step)")

    @field_validator("links", mode="before")
    @classmethod
    def _links(cls, value):
        if isinstance(value, (int, str)) and not isinstance(value, bool):
            value = [value]
        if isinstance(value, list):
            return [{"connection": v} if isinstance(v, (int, str)) and not isinstance(v, bool) else v for v in value]
        return value


class ParameterSearchSpec(_GridSearchSpec):
    """The largest value of one scenario number (a channel's loss rate, jitter spread, sawtooth high end, a
    gain) at which the loop is still stable, instead of the delay."""

    parameter: str = Field(min_length=1, description="what --set would name: channels.NAME.KEY[.KEY], "
                                                     "COMPONENT.PARAMETER or a top-level key")
    resolution: float | None = Field(None, gt=0, description="grid of the values tried (default: tolerance)")


#: the most repetitions of one value (a Monte-Carlo campaign of more runs has more values or variations)
MAX_REPETITIONS = 1000


class RepetitionsSpec(_Strict):
    count: int = Field(ge=1, le=MAX_REPETITIONS, description="runs per variation and value, seeds S, S+1, ... S+count-1 "
                                                  "(S: the scenario's seed)")
    stable_fraction: float = Field(1.0, gt=0, le=1, description="a value counts as stable when at least this "
                                                                "fraction of its repetitions is stable")

    @model_validator(mode="before")
    @classmethod
    def _count(cls, value):
        if isinstance(value, int) and not isinstance(value, bool):
            return {"count": value}
        return value


class GrowthStopSpec(_Strict):
    factor: float = Field(gt=1, description="the envelope grew at least this much ...")
    windows: int = Field(2, ge=1, description="... over each of this many consecutive windows")
    window: float | None = Field(None, gt=0, description="window length [s] (default: stability.window)")
    after: float = Field(0.0, ge=0, description="not before this time [s] after the start (transients)")


class DeviationSpec(_Strict):
    signals: list[str] = Field(min_length=1)
    fraction: float = Field(0.5, gt=0, le=1, description="over the final fraction of the run")


class StabilitySpec(_Strict):
    signals: list[str] = Field(min_length=1, description="recorded variables, or 'A - B' differences (vectors "
                                                          "element by element); the error is their 2-norm")
    diverge_above: float = Field(gt=0, description="error beyond this: diverged (the run stops there)")
    window: float = Field(gt=0, description="length of the final window [s]")
    bound: float = Field(gt=0, description="error envelope over the final window within this: bounded")
    growth: float = Field(1.0, gt=0, description="... and at most growth x the envelope of the window before")
    check_every: float | None = Field(None, gt=0, description="early-stop check interval [s] (default window/10)")
    growth_stop: GrowthStopSpec | None = None
    failure_divergence: float = Field(0.1, ge=0, description="an FMU failure counts as divergence when the error "
                                                             "envelope before it reached this x diverge_above")
    undecided: Literal["unstable", "stable"] = Field("unstable", description="how the search counts undecided")
    on_error: Literal["stop", "unstable"] = Field("stop", description="an error run ends its variation's search, "
                                                                       "or counts as unstable")
    record_interval: float | None = Field(None, gt=0)
    deviation: DeviationSpec | None = None

    @field_validator("signals")
    @classmethod
    def _signals(cls, value):
        for s in value:
            parse_signal(s)
        return value


class CaseSpec(_Strict):
    name: str = Field(min_length=1)
    set_: dict[str, Any] = Field(default_factory=dict, alias="set")
    theory: dict[str, float] = Field(default_factory=dict)


class VariationsSpec(_Strict):
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    cases: list[CaseSpec] = Field(default_factory=list)


class TheoryEntry(_Strict):
    when: dict[str, Any] = Field(default_factory=dict)
    values: dict[str, float]


class Campaign(_Strict):
    name: str | None = None
    description: str | None = None
    thesis: str | None = None
    scenario: str = Field(description="base scenario file, relative to the campaign file")
    set_: dict[str, Any] = Field(default_factory=dict, alias="set")
    add_connections: list[dict[str, Any]] = Field(default_factory=list)
    delay: DelaySpec | None = Field(None, description="search the delay of some connections (or their channels)")
    search: ParameterSearchSpec | None = Field(None, description="search another scenario number instead")
    repetitions: RepetitionsSpec = Field(default_factory=lambda: RepetitionsSpec(count=1),
                                         description="Monte-Carlo runs over seeds per variation and value")
    variations: VariationsSpec = Field(default_factory=VariationsSpec)
    stability: StabilitySpec
    theory: list[TheoryEntry] = Field(default_factory=list)
    run_timeout: float | None = Field(None, gt=0, allow_inf_nan=False,
                                      description="wall-clock limit of one run [s]; a run past it is killed and "
                                                  "stored as timeout (default: default_run_timeout)")

    @field_validator("theory", mode="before")
    @classmethod
    def _theory(cls, value):
        if isinstance(value, dict):
            return [{"when": {}, "values": value}]
        return value

    @model_validator(mode="after")
    def _one_search(self):
        if (self.delay is None) == (self.search is None):
            raise ValueError("give either delay: (search the delay of some links) or search: (search another "
                             "parameter, e.g. {parameter: channels.radio.loss.rate, range: [0, 0.5], tolerance: "
                             "0.01})" + ("" if self.delay is None else ", not both"))
        return self

    @property
    def searched(self) -> _GridSearchSpec:
        return self.delay if self.delay is not None else self.search


_FIELDS = {(): Campaign, ("delay",): DelaySpec, ("delay", "links", "*"): LinkSpec, ("search",): ParameterSearchSpec,
           ("repetitions",): RepetitionsSpec, ("stability",): StabilitySpec,
           ("stability", "growth_stop"): GrowthStopSpec, ("stability", "deviation"): DeviationSpec,
           ("variations",): VariationsSpec, ("variations", "cases", "*"): CaseSpec, ("theory", "*"): TheoryEntry}


# ---------------------------------------------------------------------------------------------- loading
@dataclass
class LoadedCampaign:
    spec: Campaign
    path: Path  # resolved
    raw: dict
    lines: dict[tuple, int]
    shown: str = ""  # the path as the user gave it, for messages

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem

    def error(self, key: tuple, problem: str) -> ScenarioError:
        return ScenarioError(self.shown or str(self.path), _key_text(key), problem, _line_of(self.lines, key))


def load_campaign(path: str | Path, overrides: list[str] | tuple[str, ...] = (),
                  repetitions: int | None = None) -> LoadedCampaign:
    """The campaign file, validated. ``overrides``: the command line's ``--set TARGET=VALUE``, added to the
    file's ``set:`` (after it, so they win; e.g. ``implementation=native``); ``repetitions``: ``--repetitions
    N``, the file's ``repetitions.count`` replaced (its stable_fraction kept). Either makes another campaign
    (another store hash) than the file alone."""
    path = Path(path)
    raw, lines = load_yaml_file(path, "campaign")  # a missing or not regular file: a UserError saying which
    if not isinstance(raw, dict):
        raise ScenarioError(str(path), "", f"expected a mapping of campaign keys at the top level, got "
                                           f"{type(raw).__name__}")
    if overrides or repetitions is not None:
        raw = _command_line_overrides(raw, str(path), overrides, repetitions)
    try:
        spec = Campaign.model_validate(raw)
    except ValidationError as exc:
        raise format_validation_error(exc, str(path), lines, _allowed_keys) from None
    return LoadedCampaign(spec, path.resolve(), raw, lines, str(path))


def _command_line_overrides(raw: dict, file: str, overrides, repetitions: int | None) -> dict:
    from orchestrator.scenario.schema import parse_yaml_value

    raw = dict(raw)
    given = raw.get("set")
    if given is not None and not isinstance(given, dict):
        raise ScenarioError(file, "set", f"expected a mapping of TARGET: value, got {type(given).__name__} (--set "
                                         f"adds to it)")
    merged = dict(given or {})
    for item in overrides:
        target, eq, text = item.partition("=")
        target = target.strip()
        if not eq or not target:
            raise UserError(f"--set {item!r}: expected TARGET=VALUE, e.g. --set implementation=native or --set "
                            f"channels.vicon_radio.loss.rate=0.1 (what the campaign's set: takes)")
        if not is_target(target):
            raise UserError(f"--set {item!r}: {_target_problem(target)}")
        merged.pop(target, None)  # re-inserted last: the command line wins, and the order says so
        merged[target] = parse_yaml_value(text, f"--set {item!r}")
    if overrides:
        raw["set"] = merged
    if repetitions is not None:
        if not 1 <= repetitions <= MAX_REPETITIONS:
            raise UserError(f"--repetitions {repetitions}: expected a whole number from 1 to {MAX_REPETITIONS}")
        reps = raw.get("repetitions")
        raw["repetitions"] = ({**reps, "count": repetitions} if isinstance(reps, dict) else {"count": repetitions})
    return raw


def _allowed_keys(loc: tuple) -> list[str]:
    pattern = tuple("*" if isinstance(p, int) else p for p in loc)
    model = _FIELDS.get(pattern)
    if model is None:
        return []
    return [f.alias or name for name, f in model.model_fields.items()]


# ---------------------------------------------------------------------------------------------- variations
TOP_LEVEL_TARGETS = tuple(k for k in Scenario.model_fields if k not in ("components", "connections", "record"))


@dataclass
class Override:
    target: str  # COMPONENT.PARAMETER or a top-level scenario key
    value: Any
    key: tuple  # where in the campaign file it was given

    def text(self) -> str:
        return f"{self.target}={yaml_value(self.value)}"


@dataclass
class Variation:
    index: int
    label: str
    params: dict[str, Any]  # dimension (or "case") -> display value, in file order
    overrides: list[Override]
    theory: dict[str, float]
    key: tuple  # campaign key path for errors about this variation
    # filled by prepare():
    search: SearchSpec | None = None
    resolution: float = 0.0
    info: dict[str, Any] = field(default_factory=dict)  # lag, hold, receiver steps
    base: dict[str, Any] = field(default_factory=dict)  # what a worker needs to build the scenario
    run_timeout: float = 0.0  # s of wall time
    seeds: list[int] = field(default_factory=list)  # scenario seed of each repetition (empty: one run, as is)
    #: component -> what runs it: "native (QuadrotorPlantC)", "python (Predictor)", "file (...)", "remote (...)"
    implementations: dict[str, str] = field(default_factory=dict)
    #: component -> GUID of the FMU its runs load (a variation may choose another implementation than the first)
    fmus: dict[str, str] = field(default_factory=dict)


def yaml_value(value: Any) -> str:
    """A value as YAML text for a --set override (round-trips floats exactly)."""
    import yaml

    text = yaml.safe_dump(value, default_flow_style=True, width=1 << 30).strip()
    if text.endswith("\n..."):
        text = text[:-4].strip()
    elif text == "...":
        text = ""
    return text


#: the parsed base scenario of a campaign, by (text hash, path): every run of a process parses it once
_parsed: dict[tuple[str, str], tuple[dict, dict]] = {}


def build_scenario(base: dict[str, Any], value: float | None, lines: dict | None = None, seed: int | None = None):
    """The variation's LoadedScenario with the searched number at ``value`` (None: as the scenario and the
    variation have it), the campaign's extra connections and the recording the criterion needs.

    The delay search puts ``value`` x each link's scale into the connection's ``delay``, or, for a connection
    with a channel, into the channel's (constant) delay: its own channel's, or the named channel's
    (``channels.NAME.delay``, after the variation's overrides, like the searched parameter of a parameter
    search). ``seed``: the scenario's seed for this repetition (None: the scenario's own)."""
    from orchestrator.scenario.schema import scenario_from_mapping

    text, path = base["scenario_text"], base["scenario_path"]
    key = (hashlib.sha256(text.encode()).hexdigest(), path)
    if key not in _parsed:
        _parsed[key] = _load_yaml(text, path)
    raw0, lines0 = _parsed[key]
    raw = copy.deepcopy(raw0)
    conns = raw["connections"] if base["links"] else raw.get("connections")
    last: list[str] = []  # applied after the variation's overrides
    for index, scale in base["links"] if value is not None else ():
        delay = float(f"{scale * value:.12g}")
        channel = conns[index].get("channel")
        if isinstance(channel, str):
            last.append(f"channels.{channel}.delay={yaml_value(delay)}")
        elif isinstance(channel, dict):
            channel["delay"] = delay
        else:
            conns[index]["delay"] = delay
    if base.get("parameter") and value is not None:
        last.append(f"{base['parameter']}={yaml_value(value)}")
    if seed is not None:
        last.append(f"seed={seed}")
    if base["add_connections"]:
        raw.setdefault("connections", []).extend(copy.deepcopy(base["add_connections"]))
    record = raw.get("record") if isinstance(raw.get("record"), dict) else {}
    interval = base["record"]["interval"] or record.get("interval")
    raw["record"] = {"variables": list(base["record"]["variables"])}
    if interval is not None:
        raw["record"]["interval"] = interval
    return scenario_from_mapping(raw, path, lines if lines is not None else lines0,
                                 base["overrides"] + sorted(set(last), key=last.index))


def display(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, dict)):
        return json.dumps(value, separators=(",", ":"))
    return str(value)


def is_target(name: str) -> bool:
    """COMPONENT.PARAMETER, a top-level scenario key, channels.NAME.KEY[.KEY...] (a key of a named channel) or
    components.NAME.KEY (a key of a component: its implementation)."""
    parts = name.split(".")
    if name in TOP_LEVEL_TARGETS or (len(parts) == 2 and all(NAME.match(p) for p in parts)):
        return True
    if len(parts) == 3 and parts[0] == "components":  # components.NAME.KEY: a key of the component itself
        return NAME.match(parts[1]) is not None and parts[2] in COMPONENT_KEYS
    return len(parts) >= 3 and parts[0] == "channels" and all(NAME.match(p) for p in parts)


def expand_variations(loaded: LoadedCampaign) -> list[Variation]:
    spec = loaded.spec
    err = loaded.error
    base = [Override(t, v, ("set", t)) for t, v in spec.set_.items()]
    for o in base:
        if not is_target(o.target):
            raise err(o.key, _target_problem(o.target))
    dims: list[tuple[str, list[tuple[Any, list[Override], dict]]]] = []
    for name, values in spec.variations.grid.items():
        key = ("variations", "grid", name)
        if not values:
            raise err(key, "a grid dimension needs at least one value")
        options = []
        seen = []
        for i, v in enumerate(values):
            vkey = key + (i,)
            if isinstance(v, dict):
                extra = set(v) - {"value", "set", "theory"}
                if extra or "set" not in v or "value" not in v:
                    raise err(vkey, "a grid value given as a mapping needs the keys value (what the report shows) "
                                    "and set (a mapping of COMPONENT.PARAMETER: value), and optionally theory"
                              + (f"; unknown: {', '.join(sorted(map(str, extra)))}" if extra else ""))
                if not isinstance(v["set"], dict) or not v["set"]:
                    raise err(vkey + ("set",), "expected a non-empty mapping of COMPONENT.PARAMETER: value")
                theory = v.get("theory") or {}
                if not isinstance(theory, dict) or not all(_is_number(x) for x in theory.values()):
                    raise err(vkey + ("theory",), "expected a mapping of name: number")
                ovs = []
                for t, x in v["set"].items():
                    if not is_target(t):
                        raise err(vkey + ("set", t), _target_problem(t))
                    ovs.append(Override(t, x, vkey + ("set", t)))
                shown = v["value"]
                options.append((shown, ovs, {k: float(x) for k, x in theory.items()}))
            else:
                if not is_target(name):
                    raise err(key, f"{_target_problem(name)}; or keep the name and give each value as a mapping "
                                   f"{{value: ..., set: {{COMPONENT.PARAMETER: ...}}}}")
                shown = v
                options.append((v, [Override(name, v, vkey)], {}))
            if shown in seen:
                raise err(vkey, f"value {display(shown)} is given twice")
            seen.append(shown)
        dims.append((name, options))
    cases = spec.variations.cases or [None]
    names = [c.name for c in spec.variations.cases]
    for i, c in enumerate(spec.variations.cases):
        if names.count(c.name) > 1:
            raise err(("variations", "cases", i, "name"), f"case name {c.name!r} is given twice")
        for t in c.set_:
            if not is_target(t):
                raise err(("variations", "cases", i, "set", t), _target_problem(t))
    variations: list[Variation] = []
    for combo in itertools.product(*[opts for _, opts in dims]):
        for ci, case in enumerate(cases):
            params: dict[str, Any] = {}
            overrides = list(base)
            theory_local: dict[str, float] = {}
            for (name, _), (shown, ovs, th) in zip(dims, combo):
                params[name] = shown
                overrides += ovs
                theory_local.update(th)
            key: tuple = ("variations",)
            if case is not None:
                params["case"] = case.name
                overrides += [Override(t, v, ("variations", "cases", ci, "set", t)) for t, v in case.set_.items()]
                theory_local.update(case.theory)
                key = ("variations", "cases", ci)
            theory: dict[str, float] = {}
            for entry in spec.theory:
                if all(name in params and params[name] == want for name, want in entry.when.items()):
                    theory.update(entry.values)
            theory.update(theory_local)
            label = ", ".join(f"{k}={display(v)}" for k, v in params.items()) or "base"
            variations.append(Variation(len(variations), label, params, overrides, theory, key))
    for i, entry in enumerate(spec.theory):
        for name in entry.when:
            if name not in [d for d, _ in dims] + (["case"] if spec.variations.cases else []):
                raise err(("theory", i, "when", name), f"{name!r} is not a variation dimension"
                          f"{did_you_mean(name, [d for d, _ in dims])}; dimensions: "
                          f"{', '.join([d for d, _ in dims] + (['case'] if spec.variations.cases else [])) or 'none'}")
    return variations


def _target_problem(name: str) -> str:
    return (f"{name!r} is neither COMPONENT.PARAMETER nor a top-level scenario key"
            f"{did_you_mean(name, TOP_LEVEL_TARGETS)} ({', '.join(TOP_LEVEL_TARGETS)}), nor channels.NAME.KEY "
            f"(a key of a named channel), nor components.NAME.KEY ({', '.join(COMPONENT_KEYS)})")


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


# ---------------------------------------------------------------------------------------------- preparation
@dataclass
class PreparedCampaign:
    loaded: LoadedCampaign
    scenario_path: Path
    scenario_text: str
    criterion: Criterion
    variations: list[Variation]
    fmus: dict[str, str]  # component -> GUID (of the first variation)
    hash: str

    @property
    def name(self) -> str:
        return self.loaded.name

    def implementations(self) -> dict[str, str]:
        """Component -> the implementation its runs use; "A or B (by variation)" where a variation chooses."""
        out: dict[str, list[str]] = {}
        for var in self.variations:
            for name, what in var.implementations.items():
                if what not in out.setdefault(name, []):
                    out[name].append(what)
        return {name: whats[0] if len(whats) == 1 else " or ".join(whats) + " (by variation)"
                for name, whats in out.items()}

    def report_meta(self) -> dict[str, Any]:
        """What the report shows besides the runs: refreshed in the store at every campaign run."""
        spec = self.loaded.spec
        dims = list(spec.variations.grid) + (["case"] if spec.variations.cases else [])
        return {"name": self.name, "description": spec.description, "thesis": spec.thesis,
                "campaign_file": str(self.loaded.path), "scenario_file": str(self.scenario_path),
                "dimensions": dims, "delay": spec.delay.model_dump(mode="json") if spec.delay else None,
                "search": spec.search.model_dump(mode="json") if spec.search else None,
                "repetitions": spec.repetitions.model_dump(mode="json"),
                "stability": spec.stability.model_dump(mode="json"),
                "implementations": self.implementations(), "links": [
                    v for v in ((self.variations[0].info.get("links") or []) if self.variations else [])]}


def prepare(loaded: LoadedCampaign, fmu_cache: Path | None = None) -> PreparedCampaign:
    """Expand the variations and check each against its scenario (resolving it, FMUs included), so that a bad
    campaign fails before the first run: every problem here is a UserError (exit 2)."""
    from orchestrator.scenario.system import resolve

    spec = loaded.spec
    err = loaded.error
    scenario_path = Path(spec.scenario).expanduser()
    if not scenario_path.is_absolute():
        scenario_path = loaded.path.parent / scenario_path
    try:
        text = read_text_file(scenario_path, "scenario")
    except UserError as exc:
        raise err(("scenario",), str(exc)) from None
    scenario_path = scenario_path.resolve()
    raw, lines = _load_yaml(text, str(scenario_path))
    if isinstance(raw, dict) and "base" in raw:  # the runs get the merged scenario: its hash covers the bases
        raw, lines, _ = merge_bases(raw, lines, scenario_path)
        text = dump_document(raw)
    if not isinstance(raw, dict) or (spec.delay is not None and not isinstance(raw.get("connections"), list)):
        raise err(("scenario",), f"{scenario_path} has no connections list, so there is no delay to vary")
    links = _delay_links(loaded, raw["connections"], scenario_path) if spec.delay is not None else []
    # what the search sets, as --set targets: a variation that sets one of them would be overwritten by it
    channel_of = {i: _channel_of(raw["connections"][i]) for i, _ in links}
    searched = ([spec.search.parameter] if spec.search is not None else
                sorted({f"channels.{name}.delay" for kind, name in channel_of.values() if kind == "named"}))
    if spec.search is not None and not is_target(spec.search.parameter):
        raise err(("search", "parameter"), _target_problem(spec.search.parameter))
    criterion = Criterion.from_spec(spec.stability)
    record_vars = criterion.variables()
    variations = expand_variations(loaded)
    if not variations:
        raise err(("variations",), "no variations")
    fmus: dict[str, str] = {}
    d = spec.searched
    where = "delay" if spec.delay is not None else "search"
    reps = spec.repetitions
    for var in variations:
        for o in var.overrides:
            hit = next((t for t in searched if o.target == t or o.target.startswith(t + ".")), None)
            if hit is not None:
                raise err(o.key, f"variation {var.label}: {o.target} is what the "
                                 f"{'delay' if spec.delay is not None else 'parameter'} search sets"
                                 f"{f' (it sets {hit})' if hit != o.target else ''}; vary it with the search's "
                                 f"range instead")
        texts = [o.text() for o in var.overrides]
        base = {"scenario_text": text, "scenario_path": str(scenario_path), "overrides": texts,
                "links": links, "add_connections": copy.deepcopy(spec.add_connections),
                "record": {"interval": spec.stability.record_interval, "variables": record_vars}}
        if spec.search is not None:
            base["parameter"] = spec.search.parameter
        var.base = base
        # the scenario as this variation runs it (at the low end of the range), resolved against its FMUs
        try:
            loaded_s = build_scenario(base, d.range[0], lines=lines)
            unsearched = build_scenario(base, None, lines=lines).spec if channel_of else None
        except UserError as exc:
            raise _variation_error(loaded, var, exc) from None
        if unsearched is not None:
            _check_channel_delays(loaded, var, unsearched, channel_of)
        sspec = loaded_s.spec
        steps = {name: (c.step if c.step is not None else sspec.base_step) for name, c in sspec.components.items()}
        receivers = []
        for index, scale in links:
            target = str(sspec.connections[index].to).split(".")[0]
            if target not in steps:
                raise err(("delay", "links"), f"connection {index} goes to unknown component {target!r}")
            # a channel's link runs on the base step (arrival rounded up to it) and its receiver reads the value
            # held at its own communication points: the channel's delay need only be on the base step
            step = sspec.base_step if channel_of[index][0] != "plain" else steps[target]
            receivers.append((index, scale, step))
        if spec.delay is None:
            resolution = d.resolution if d.resolution is not None else d.tolerance
        else:
            resolution = d.resolution if d.resolution is not None else _default_resolution(sspec.base_step,
                                                                                           receivers)
        for index, scale, step in receivers:
            if _multiple(scale * resolution, step) is None:
                whose = ("the base step (a channel delay is rounded up to it)" if channel_of[index][0] != "plain"
                         else "its receiver's step")
                raise err(("delay", "resolution") if d.resolution is not None else ("delay", "links"),
                          f"variation {var.label}: the delay of connection {index} (scale {scale:g} x a multiple "
                          f"of the resolution {resolution:g} s) is not a multiple of {whose} "
                          f"{step:g} s; choose delay.resolution so that scale x resolution is a multiple of the "
                          f"step")
        total = sspec.stop_time - sspec.start_time
        if total < 2 * criterion.window - GRID_TOL:
            raise err(("stability", "window"), f"variation {var.label}: the run ({total:g} s) is shorter than two "
                                               f"windows of {criterion.window:g} s; the criterion compares the "
                                               f"final window with the one before")
        lo = math.ceil(d.range[0] / resolution - GRID_TOL)
        hi = math.floor(d.range[1] / resolution + GRID_TOL)
        if hi <= lo:
            raise err((where, "range"), f"the range {d.range} holds fewer than two values of the grid "
                                        f"{resolution:g}")
        try:
            system = resolve(loaded_s, fmu_cache)
        except UserError as exc:
            raise _variation_error(loaded, var, exc) from None
        if spec.search is not None or any(kind != "plain" for kind, _ in channel_of.values()):
            # a parameter or a channel's delay: the scenario's checks (loss rate < 1, max_delay) at the high end
            top = float(f"{hi * resolution:.12g}")
            try:
                resolve(build_scenario(base, top, lines=lines), fmu_cache)
            except UserError as exc:
                raise err((where, "range"), f"variation {var.label}: at the high end of the range, {top:g}: "
                                            f"{exc}") from None
        labels = [f"{c}.{v.name}" for c, v in system.record]
        try:
            criterion.columns(labels)
        except ValueError as exc:
            raise err(("stability", "signals"), f"variation {var.label}: {exc}") from None
        if not fmus:
            fmus = {name: c.model.guid for name, c in system.components.items()}
        var.implementations = {name: f"{c.implementation or 'file'} ({c.model.model_name})"
                               for name, c in system.components.items()}
        var.fmus = {name: c.model.guid for name, c in system.components.items()}
        tol = max(1, math.floor(d.tolerance / resolution + GRID_TOL))
        extra = []
        for j, x in enumerate(d.extra):
            units = _multiple(x, resolution)
            if units is None:
                raise err((where, "extra", j), f"value {x:g} is not on the search grid ({resolution:g})")
            extra.append(units)
        var.search = SearchSpec(lo, hi, tol, d.points, d.spot_check, tuple(sorted(set(extra))))
        var.run_timeout = (spec.run_timeout if spec.run_timeout is not None else
                           default_run_timeout(sum(system.n_steps // c.step_ratio
                                                   for c in system.components.values())))
        var.resolution = resolution
        var.info = (loop_info(system, links, resolution) if links else
                    {"parameter": spec.search.parameter, "resolution_s": resolution})
        if reps.count > 1:
            _check_seeds(loaded, var, system, sspec.seed)
            var.seeds = [sspec.seed + r for r in range(reps.count)]
            var.info.update(repetitions=reps.count, stable_fraction=reps.stable_fraction, seeds=var.seeds)
    payload = {"format": 1, "scenario_text": text, "fmus": fmus, "criterion": criterion.as_dict(),
               "variations": [{"overrides": v.base["overrides"], "links": links, "search": list(v.search.key()),
                               "resolution": v.resolution, **({"seeds": v.seeds} if v.seeds else {})}
                              for v in variations],
               "add_connections": spec.add_connections, "record": variations[0].base["record"],
               "undecided": spec.stability.undecided, "on_error": spec.stability.on_error}
    if spec.search is not None:  # only when used, so that a plain campaign's hash (and its old stores) is kept
        payload["parameter"] = spec.search.parameter
    if reps.count > 1:
        payload["repetitions"] = [reps.count, reps.stable_fraction]
    digest = hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str).encode())
    return PreparedCampaign(loaded, scenario_path, text, criterion, variations, fmus, digest.hexdigest())


def _delay_links(loaded: LoadedCampaign, conns: list, scenario_path: Path) -> list[tuple[int, float]]:
    """(connection index, scale) of every link the delay search varies."""
    err = loaded.error
    links: list[tuple[int, float]] = []
    for i, link in enumerate(loaded.spec.delay.links):
        key = ("delay", "links", i, "connection")
        if isinstance(link.connection, int):
            if not 0 <= link.connection < len(conns):
                raise err(key, f"connection index {link.connection} is out of range: {scenario_path.name} has "
                               f"{len(conns)} connections (0 .. {len(conns) - 1})")
            index = link.connection
        else:
            labels = [f"{c.get('from')} -> {c.get('to')}" if isinstance(c, dict) else "" for c in conns]
            want = " -> ".join(p.strip() for p in link.connection.split("->"))
            if want not in labels:
                raise err(key, f"no connection {link.connection!r} in {scenario_path.name}"
                               f"{did_you_mean(want, labels)}; give 'FROM -> TO' as written there, or its index")
            index = labels.index(want)
        if index in [l[0] for l in links]:
            raise err(key, f"connection {index} is listed twice")
        links.append((index, link.scale))
    named: dict[str, float] = {}
    for i, (index, scale) in enumerate(links):
        kind, name = _channel_of(conns[index])
        if kind == "named":
            if named.setdefault(name, scale) != scale:
                raise err(("delay", "links", i), f"connection {index} names channel {name!r}, which another link "
                                                 f"of the search names with scale {named[name]:g}: a channel has "
                                                 f"one delay, so its links need the same scale")
    return links


def _channel_of(conn: Any) -> tuple[str, str | None]:
    """('named', NAME) for a connection naming a channel, ('inline', None) for its own channel, else ('plain',
    None): where the delay search puts the link's delay."""
    channel = conn.get("channel") if isinstance(conn, dict) else None
    if isinstance(channel, str):
        return "named", channel
    return ("inline", None) if isinstance(channel, dict) else ("plain", None)


def _check_channel_delays(loaded: LoadedCampaign, var: Variation, sspec: Scenario, channel_of: dict) -> None:
    """The delay search sets a channel's constant delay: a table or sawtooth d(t) has no one base delay to set."""
    for index, (kind, name) in channel_of.items():
        if kind == "plain":
            continue
        channel = sspec.channels.get(name) if kind == "named" else sspec.connections[index].channel
        if channel is not None and not isinstance(channel.delay, (int, float)):
            what = f"channel {name!r}" if kind == "named" else f"the channel of connection {index}"
            raise loaded.error(("delay", "links"), f"variation {var.label}: {what} has a time-varying delay "
                                                   f"(table or sawtooth), not one base delay the delay search can "
                                                   f"set; search one of its numbers instead, e.g. search: "
                                                   f"{{parameter: channels.{name or 'NAME'}.delay.sawtooth.high, "
                                                   f"...}}")


def _check_seeds(loaded: LoadedCampaign, var: Variation, system, scenario_seed: int) -> None:
    """Repetitions differ by the scenario's seed: a channel with a seed of its own would repeat one realisation."""
    from orchestrator.scenario.channels import channel_seed

    fixed = [c for c in system.channels.values() if c.seed != channel_seed(scenario_seed, c.name)]
    if fixed:
        raise loaded.error(("repetitions",), f"variation {var.label}: channel {fixed[0].name!r} has a seed of its "
                                             f"own, so every repetition would draw the same packets; remove its "
                                             f"seed (repetitions vary the scenario's seed, from which channel "
                                             f"seeds derive)")
    # a component's seed parameter set by hand (not derived from the scenario's seed) would not vary either
    own = [n for n, c in system.components.items() if c.seed is None and "seed" in c.values]
    if own:
        raise loaded.error(("repetitions",), f"variation {var.label}: component {own[0]!r} has its seed parameter "
                                             f"set, so every repetition would draw the same noise; remove it "
                                             f"(repetitions vary the scenario's seed, from which component seeds "
                                             f"derive)")


#: default run_timeout = RUN_TIMEOUT_FLOOR_S + RUN_TIMEOUT_PER_FMU_STEP_S x the FMU steps of the run (every
#: component's run length / step, summed). A step of this project's FMUs costs 5-125 us (the scalar system to the
#: full quadrotor loop of Chapter 5, measured on a busy 2-core machine) and a run's set-up (FMU extraction,
#: instantiation) under a second, so this is 40x or more what a run needs, and a hanging run still frees its
#: worker within minutes.
RUN_TIMEOUT_FLOOR_S = 60.0
RUN_TIMEOUT_PER_FMU_STEP_S = 0.005


def default_run_timeout(fmu_steps: int) -> float:
    return float(f"{RUN_TIMEOUT_FLOOR_S + RUN_TIMEOUT_PER_FMU_STEP_S * fmu_steps:.6g}")


def _variation_error(loaded: LoadedCampaign, var: Variation, exc: UserError) -> UserError:
    """A scenario problem caused by one variation: cite the campaign key that set it when it can be found."""
    import re

    message = str(exc)
    m = re.search(r"record\.variables\[(\d+)\]", message)
    if m and int(m.group(1)) < len(var.base["record"]["variables"]):
        name = var.base["record"]["variables"][int(m.group(1))]
        st = loaded.spec.stability
        for key, signals in ((("stability", "signals"), st.signals),
                             (("stability", "deviation", "signals"), st.deviation.signals if st.deviation else [])):
            for j, sig in enumerate(signals):
                if name in parse_signal(sig):
                    return loaded.error(key + (j,), f"signal {sig!r}: {name} cannot be recorded: "
                                                    f"{message.split(': ', 2)[-1]}")
    for o in reversed(var.overrides):
        comp, _, name = o.target.partition(".")
        if (name and (f"components.{comp}.parameters.{name}" in message or f"components.{comp}.start.{name}" in
                      message or f"--set {o.text()!r}" in message)) or (not name and f"{o.target}:" in message):
            return loaded.error(o.key, f"variation {var.label}: {message}")
    return loaded.error(var.key, f"variation {var.label}: {message}")


def _multiple(value: float, unit: float) -> int | None:
    ratio = value / unit
    n = round(ratio)
    return n if abs(ratio - n) <= GRID_TOL * max(1.0, abs(ratio)) else None


def _default_resolution(base_step: float, receivers) -> float:
    for n in range(1, 100001):
        res = n * base_step
        if all(_multiple(scale * res, step) is not None for _, scale, step in receivers):
            return float(f"{res:.12g}")
    raise UserError("no delay grid puts every scaled link on its receiver's step; set delay.resolution")


def loop_info(system, links: list[tuple[int, float]], resolution: float) -> dict[str, Any]:
    """Latency around the loop the first varied link closes: the master's algorithmic lag on the link and on the
    fastest way back (fewest seconds of delay + lag), fixed delays on that way back, and the hold."""
    import heapq

    from orchestrator.scenario.system import connection_lag

    h = system.base_step
    varied = {i for i, _ in links}
    first = links[0][0]
    elems = [c for c in system.connections if c.index == first]
    link_lag = max(connection_lag(system, c) for c in elems)
    src, dst = elems[0].source, elems[0].target
    # Dijkstra from the link's receiver back to its source over the other connections
    best = {dst: (0.0, 0, 0.0)}  # component -> (seconds, lag steps, fixed delay s)
    heap = [(0.0, 0, 0.0, dst)]
    while heap:
        total, lag, fixed, comp = heapq.heappop(heap)
        if best.get(comp, (math.inf,))[0] < total:
            continue
        for c in system.connections:
            if c.source != comp or c.index in varied:
                continue
            l = connection_lag(system, c)
            cand = (total + c.delay + l * h, lag + l, fixed + c.delay)
            if cand[0] < best.get(c.target, (math.inf,))[0]:
                best[c.target] = cand
                heapq.heappush(heap, (cand[0], cand[1], cand[2], c.target))
    back = best.get(src)
    steps = {n: c.step for n, c in system.components.items()}
    hold = max(steps[src], steps[dst]) / 2
    lag_steps = link_lag + (back[1] if back else 0)

    def label(index: int) -> str:
        cs = [c for c in system.connections if c.index == index]
        if len(cs) == 1:
            return cs[0].label
        vector = lambda name: name.rsplit("[", 1)[0]  # noqa: E731
        return f"{cs[0].source}.{vector(cs[0].source_var.name)} -> {cs[0].target}.{vector(cs[0].target_var.name)}"

    def channel(index: int) -> dict[str, str]:
        c = next(c for c in system.connections if c.index == index)
        return {"channel": c.channel.name} if c.channel is not None else {}

    return {"links": [{"connection": i, "scale": s, "label": label(i), **channel(i)} for i, s in links],
            "algorithm": system.algorithm, "base_step_s": h, "resolution_s": resolution,
            "link_lag_steps": link_lag, "loop_lag_steps": lag_steps, "lag_s": lag_steps * h,
            "return_path": back is not None, "return_delay_s": back[2] if back else 0.0, "hold_s": hold}
