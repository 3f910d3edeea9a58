"""Thesis-style figures of a results folder (Figures 3.3-3.12 and 5.2-5.10).

The components are found by the model identifier of their FMU in summary.json (QuadrotorPlant, Reference,
OuterLoop), whatever the scenario named them. Each figure is drawn only when its columns were recorded; what is
skipped is logged (logger ``orchestrator.analysis.plots``). As in the thesis, desired values are dash-dot blue and actual
values solid red. Heights: p is in NED, so the 3D view plots -p3 upward.

The figures have fixed names inside the results folder, which this module owns: every file it writes carries
the marker ``orchestrator.analysis.plots`` in its metadata, and a file of the same name without it (one the user made)
is never replaced. Output is deterministic: fixed style, size and dpi, no timestamps in the files.
"""
from __future__ import annotations

import contextlib
import json
import logging
import os
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from orchestrator.errors import InputFileError, UserError, did_you_mean
from orchestrator.files import MAX_TABLE_BYTES, file_kind, read_bounded
from orchestrator.engine.results import PLOT_MARK, SERIES_FILE, SUMMARY_FILE, read_series, written_by_plot

log = logging.getLogger(__name__)

PLANT, REFERENCE, OUTER, ATTITUDE = "QuadrotorPlant", "Reference", "OuterLoop", "AttitudeController"
CAMERA = "Camera"
KINDS = (PLANT, REFERENCE, OUTER, ATTITUDE, CAMERA)
MARK = PLOT_MARK
FIGSIZE = (8.0, 6.0)  # inches
DPI = 120
FORMATS = ("png", "svg", "pdf")
_METADATA = {"png": {"Software": MARK},
             "svg": {"Creator": MARK, "Date": None},
             "pdf": {"Creator": MARK, "Producer": MARK, "CreationDate": None}}
_RC = {"svg.hashsalt": MARK, "figure.dpi": DPI, "savefig.dpi": DPI, "axes.grid": True, "grid.alpha": 0.3,
       "legend.fontsize": "small", "legend.framealpha": 0.85, "figure.constrained_layout.use": True}

DESIRED = {"color": "tab:blue", "linestyle": "-.", "linewidth": 1.4}
ACTUAL = {"color": "tab:red", "linestyle": "-", "linewidth": 1.4}
BOUND = {"color": "0.35", "linestyle": "--", "linewidth": 1.0}
EVENT = {"color": "tab:green", "linestyle": ":", "linewidth": 1.0}
EVENT_ROW_GAP_PT = 1.5  # between rows of event labels
EVENT_LABEL_BOX = {"boxstyle": "square,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.85}
CIRCLE = {"color": "0.15", "linestyle": "--", "linewidth": 1.4}
ZOOM_BELOW = 0.15  # circles that reach less than this share of the plotted span get an inset
ZOOM_BOX = (0.6, 0.04, 0.38, 0.38)  # axes fraction: lower right
ZOOM_LABEL = "deviation zoom"
ZOOM_TICKS = 3  # at most this many tick intervals per inset axis
HOVER_THRUST = {"color": "0.35", "linestyle": ":", "linewidth": 1.0}
START = {"marker": "o", "color": "k", "markerfacecolor": "none", "markersize": 8, "linestyle": "none"}
HOVER_POINT = {"marker": "+", "color": "tab:blue", "markersize": 14, "markeredgewidth": 2, "linestyle": "none"}
END = {"marker": "^", "color": "k", "markerfacecolor": "none", "markersize": 8, "linestyle": "none"}
_HOVER_TOLERANCE = 1e-6  # m: a reference that moves less than this over the final window is a hover point
#: a run's summary.json is tens of kB (its event list and round-trip statistics grow it); far larger is not one
MAX_SUMMARY_BYTES = 16 << 20


class _Missing(Exception):
    """A figure lacks a column it needs; the message says which."""


def deviation_radius(t, p, p_d, final_fraction: float = 0.5) -> float:
    """Largest distance |p - p_d| over the final ``final_fraction`` of the run (t >= t_end - f·(t_end - t0)).

    ``p`` is (N,) or (N, k); ``p_d`` has the same shape or is one point (k,). NaN samples are ignored.
    Figure 5.6 draws a circle of this radius about the desired hover point in the p1-p2 plane."""
    if not 0.0 < final_fraction <= 1.0:
        raise ValueError(f"final_fraction must be in (0, 1], got {final_fraction}")
    t = np.asarray(t, dtype=float)
    d = np.asarray(p, dtype=float) - np.asarray(p_d, dtype=float)
    window = d[t >= t[-1] - final_fraction * (t[-1] - t[0])]
    dist = np.abs(window) if window.ndim == 1 else np.sqrt(np.sum(window ** 2, axis=1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN window: the result is NaN
        return float(np.nanmax(dist))


@dataclass
class _Data:
    folder: Path
    time: np.ndarray
    columns: dict[str, np.ndarray]
    components: dict[str, str]  # model identifier -> component name
    available: dict[str, str]  # every component of the run -> its model identifier
    scenario: str
    status: str  # "" for a completed run, else e.g. " (diverged at t = 3.2 s)"
    events: list[tuple[float, str]] = ()  # (time, label) of the scenario events that fired
    summary: Mapping = field(default_factory=dict)  # the run's summary.json, {} when it has none

    def mark_events(self, axes) -> None:
        """A dotted vertical line at each event, labelled inside the top plot (scenario events, events.csv).

        A label starts at the top of the plot, right of its line (left of it where it would run past the right
        edge), and moves down a row until it clears the labels placed before it and the legend: text extents
        measured after layout, so events close in time do not print over each other. Its white backing keeps the
        curves and the other events' lines from running through the text."""
        if not self.events:
            return
        for t, _ in self.events:
            for ax in axes:
                ax.axvline(t, **EVENT)
        top = axes[0]
        fig = top.figure
        fig.canvas.draw()  # the layout fixes where the labels go; their extents are measured from it
        renderer = fig.canvas.get_renderer()
        right = top.get_window_extent(renderer).x1
        legend = top.get_legend()
        taken = [legend.get_window_extent(renderer)] if legend is not None else []
        for t, label in sorted(self.events, key=lambda e: e[0]):
            text = top.annotate(label, xy=(t, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2),
                                textcoords="offset points", fontsize="x-small", color=EVENT["color"], va="top",
                                bbox=EVENT_LABEL_BOX)
            dx = 2
            if text.get_window_extent(renderer).x1 > right:
                text.set_horizontalalignment("right")
                dx = -2
            row_pt = text.get_window_extent(renderer).height * 72 / fig.dpi + EVENT_ROW_GAP_PT
            row = 0
            while True:
                text.set_position((dx, -2 - row_pt * row))
                box = text.get_window_extent(renderer).padded(1.0)
                if not any(box.overlaps(other) for other in taken):
                    break
                row += 1
            taken.append(box)

    def _name(self, kind: str) -> str:
        if kind not in self.components:
            raise _Missing(f"no {kind} component")
        return self.components[kind]

    def get(self, kind: str, var: str, n: int | None = None) -> np.ndarray:
        """Column ``comp.var`` or, with n, the (N, n) vector ``comp.var[1..n]``; _Missing when not recorded."""
        comp = self._name(kind)
        labels = [f"{comp}.{var}"] if n is None else [f"{comp}.{var}[{i}]" for i in range(1, n + 1)]
        if any(label not in self.columns for label in labels):
            what = labels[0] if n is None else f"{comp}.{var}[1..{n}]"
            raise _Missing(f"{what} not recorded")
        cols = [self.columns[label] for label in labels]
        return cols[0] if n is None else np.column_stack(cols)

    def opt(self, kind: str, var: str, n: int | None = None) -> np.ndarray | None:
        try:
            return self.get(kind, var, n)
        except _Missing:
            return None

    def title(self, what: str) -> str:
        return f"{self.scenario}: {what}{self.status}"

    def parameter(self, kind: str, name: str):
        """A parameter of the component of this kind as the run had it: the scenario file with the run's
        overrides, else the FMU's start value. None (logged) when the file is gone or no longer the one that ran
        (its hash differs from summary.json's)."""
        from orchestrator.fmi.fmu import load_model
        from orchestrator.scenario.schema import load_scenario

        comp = self._name(kind)
        info = self.summary.get("scenario") or {}
        try:
            loaded = load_scenario(Path(info["file"]), list(info.get("overrides") or []))
        except (KeyError, TypeError, UserError) as exc:
            log.info("parameter %s.%s unknown: the run's scenario cannot be read (%s)", comp, name, exc)
            return None
        if loaded.hash() != info.get("sha256"):
            log.info("parameter %s.%s unknown: %s changed since the run", comp, name, loaded.path)
            return None
        params = (loaded.raw.get("components", {}).get(comp) or {}).get("parameters") or {}
        if name in params:
            return params[name]
        try:
            variable = load_model(Path(self.summary["components"][comp]["fmu"])).variables.get(name)
        except (KeyError, TypeError, OSError, UserError) as exc:
            log.info("parameter %s.%s unknown: the run's FMU cannot be read (%s)", comp, name, exc)
            return None
        return None if variable is None else variable.start

    def hover_thrust(self) -> float | None:
        """m g of the plant, None when its mass or gravity is unknown."""
        try:
            m, g = float(self.parameter(PLANT, "mass")), float(self.parameter(PLANT, "g"))
        except (TypeError, ValueError, _Missing):
            return None
        return m * g


def _load(folder: Path, components: Mapping[str, str] | None) -> _Data:
    folder = Path(folder)
    try:
        kind = file_kind(folder.stat().st_mode)
    except OSError:
        raise UserError(f"no results folder {folder}") from None
    if kind != "a directory":
        raise UserError(f"{folder} is {kind or 'a file'}, not a results folder (a folder written by "
                        f"'orchestrator run')")
    if not os.path.lexists(folder / SERIES_FILE):
        raise UserError(f"{folder} is not a results folder: it has no {SERIES_FILE}")
    summary: dict = {}
    if os.path.lexists(folder / SUMMARY_FILE):
        summary = read_summary(folder / SUMMARY_FILE)
    elif not components:
        raise UserError(f"{folder} has no {SUMMARY_FILE}, which tells what kind of FMU each component is")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # numpy's "input contained no data"
        try:
            labels, rows = read_series(folder)
        except InputFileError:  # not a regular file, or too large: its message names the file already
            raise
        except ValueError as exc:
            raise UserError(f"{folder / SERIES_FILE} cannot be read: {exc}") from None
    if rows.size == 0 or rows.shape[1] != len(labels):
        raise UserError(f"{folder / SERIES_FILE} has no recorded rows to plot")
    rows = np.where(np.isfinite(rows), rows, np.nan)  # a diverged run may end in inf: plot it as a gap
    columns = {label: rows[:, i] for i, label in enumerate(labels)}

    comps = summary.get("components") or {}
    found: dict[str, str] = {}
    for kind in KINDS:
        names = [n for n, c in comps.items()  # the FMU or its native twin (kind + "C", issue 21)
                 if isinstance(c, dict) and c.get("model_identifier") in (kind, kind + "C")]
        if len(names) > 1 and kind not in (components or {}):
            log.info("%d %s components (%s); plotting the first, %r (choose another with components=)",
                     len(names), kind, ", ".join(names), names[0])
        if names:
            found[kind] = names[0]
    known = set(comps) | {label.split(".", 1)[0] for label in labels[1:]}
    for kind, name in (components or {}).items():
        if kind not in KINDS:
            raise UserError(f"unknown component kind {kind!r}{did_you_mean(kind, KINDS)}; kinds: {', '.join(KINDS)}")
        if name not in known:
            raise UserError(f"{folder} has no component {name!r}{did_you_mean(name, known)}")
        found[kind] = name

    scenario = (summary.get("scenario") or {}).get("name") or folder.name
    outcome = summary.get("outcome") or {}
    status = outcome.get("status", "completed")
    suffix = ""
    if status != "completed":
        at = outcome.get("time_s")
        suffix = f" ({status}" + (f" at t = {at:.4g} s)" if isinstance(at, (int, float)) else ")")
    available = {n: str(c.get("model_identifier", "?")) for n, c in comps.items() if isinstance(c, dict)}
    events = _events(folder, summary)
    return _Data(folder, columns[labels[0]], columns, found, available, scenario, suffix, events, summary)


def read_summary(path: Path) -> dict:
    """summary.json of a results folder, a regular file within MAX_SUMMARY_BYTES holding a JSON object."""
    try:
        summary = json.loads(read_bounded(path, MAX_SUMMARY_BYTES, "run summary"))
    except InputFileError:
        raise
    except ValueError as exc:  # (UnicodeDecodeError and JSONDecodeError are ValueErrors)
        raise UserError(f"{path} cannot be read: expected the JSON summary 'orchestrator run' writes: {exc}") from None
    if not isinstance(summary, dict):
        raise UserError(f"{path}: expected the JSON object 'orchestrator run' writes, not a {type(summary).__name__}")
    return summary


def _events(folder: Path, summary: dict) -> list[tuple[float, str]]:
    """(time, label) of the events that fired: events.csv, written as they fire (so a crashed run has it too),
    else summary.json's list."""
    import csv
    import io

    rows: list = []
    path = folder / "events.csv"
    if os.path.lexists(path):
        try:
            text = read_bounded(path, MAX_TABLE_BYTES, "table of fired events").decode("utf-8")
            rows = list(csv.DictReader(io.StringIO(text, newline="")))
        except (InputFileError, UnicodeDecodeError, csv.Error) as exc:  # the events are marks, not the plot
            log.info("the events are not marked: %s", exc)
            rows = []
    if not rows:
        rows = [e for e in summary.get("events") or [] if isinstance(e, dict)]
    out = []
    for e in rows:
        try:
            t = float(e["time"])
        except (KeyError, TypeError, ValueError):
            continue
        out.append((t, e.get("description") or e.get("actions") or f"event {e.get('event')}"))
    return out


# ---- the figures: each takes the data and returns a matplotlib Figure, or raises _Missing ----

def _new_figure():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGSIZE, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _moves(*paths: np.ndarray) -> bool:
    """Whether any coordinate moves by more than _HOVER_TOLERANCE (NaN samples ignored)."""
    finite = [c[np.isfinite(c)] for c in paths]
    return any(c.size > 0 and c.max() - c.min() > _HOVER_TOLERANCE for c in finite)


def _reference(ax, *xyz: np.ndarray) -> None:
    """The desired path p_d: a line, or a cross at the hover point when it does not move."""
    if _moves(*xyz):
        ax.plot(*xyz, label=r"desired $p_d$", **DESIRED)
    else:
        ok = np.all(np.isfinite(np.column_stack(xyz)), axis=1)
        ax.plot(*[c[ok][:1] for c in xyz], label=r"desired $p_d$", **HOVER_POINT)


def _markers(ax, *xyz: np.ndarray) -> None:
    """Start (circle) and end (triangle) of a trajectory, as Figure 5.6."""
    ok = np.all(np.isfinite(np.column_stack(xyz)), axis=1)
    if ok.any():
        first, last = np.argmax(ok), len(ok) - 1 - np.argmax(ok[::-1])
        ax.plot(*[c[first:first + 1] for c in xyz], label="start", **START)
        ax.plot(*[c[last:last + 1] for c in xyz], label="end", **END)


def _trajectory_3d(d: _Data):
    p = d.get(PLANT, "p", 3)
    p_d = d.opt(REFERENCE, "p_d", 3)
    fig = _new_figure()
    ax = fig.add_subplot(projection="3d")
    if p_d is not None:
        _reference(ax, p_d[:, 0], p_d[:, 1], -p_d[:, 2])
    ax.plot(p[:, 0], p[:, 1], -p[:, 2], label=r"actual $p$", **ACTUAL)
    _markers(ax, p[:, 0], p[:, 1], -p[:, 2])
    ax.set_xlabel(r"$p_1$ (m)")
    ax.set_ylabel(r"$p_2$ (m)")
    ax.set_zlabel(r"height $-p_3$ (m, NED $p_3$ down)")
    ax.legend(loc="upper left")
    ax.set_title(d.title("3D trajectory"))
    return fig


def _deviation_circle(ax, t: np.ndarray, p: np.ndarray, p_d: np.ndarray, style: Mapping | None = None,
                      label: str = "max deviation, final half") -> tuple[np.ndarray, float] | None:
    """Figure 5.6: a circle about the hover point with the largest deviation over the final half as radius.
    Returns (centre, radius), or None when there is no hover point or no finite sample to measure."""
    since = t[-1] - 0.5 * (t[-1] - t[0])
    window = p_d[t >= since]
    window = window[np.all(np.isfinite(window), axis=1)]
    if _moves(*window.T):
        log.info("plane_p1p2: no deviation circle (the reference moves over the final half: not a hover)")
        return None
    r = deviation_radius(t, p, p_d)
    if not window.size or not np.isfinite(r):
        log.info("plane_p1p2: no deviation circle (no finite samples over the final half)")
        return None
    centre = window[-1]
    x, y = _circle(centre, r)
    ax.plot(x, y, **{**CIRCLE, **(style or {})}, label=f"{label}: r = {r:.3g} m")
    log.info("plane_p1p2: deviation radius %.6g m about (%.6g, %.6g) m over t >= %.6g s", r, *centre, since)
    return centre, r


def _circle(centre: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray]:
    phi = np.linspace(0.0, 2.0 * np.pi, 241)
    return centre[0] + r * np.cos(phi), centre[1] + r * np.sin(phi)


def _zoom_on_circles(ax, circles: Sequence[tuple[np.ndarray, float, Mapping]],
                     paths: Sequence[tuple[np.ndarray, np.ndarray, Mapping]]) -> None:
    """An inset that shows the deviation circles (centre, radius, style) at a readable size when they are small
    in the main axes (a hover that converged from a distant start), with the paths (x, y, style) around them."""
    if not circles:
        return
    span = max(max(np.nanmax(c) - np.nanmin(c) for c in xy[:2]) for xy in paths)
    reach = max(float(np.hypot(*(c[0][:2] - circles[0][0][:2]))) + c[1] for c in circles)
    if not span > 0 or reach >= ZOOM_BELOW * span:
        return
    inset = ax.inset_axes(ZOOM_BOX)
    for x, y, style in paths:
        inset.plot(x, y, **style)
    for centre, r, style in circles:
        inset.plot(*_circle(centre, r), **{**CIRCLE, **style})
    half = 1.25 * reach
    cx, cy = circles[0][0][:2]
    inset.set_xlim(cx - half, cx + half)
    inset.set_ylim(cy - half, cy + half)
    inset.set_aspect("equal", adjustable="box")
    from matplotlib.ticker import MaxNLocator

    for axis in (inset.xaxis, inset.yaxis):  # a small box: matplotlib's default 5+ ticks print into each other
        axis.set_major_locator(MaxNLocator(ZOOM_TICKS))
    inset.tick_params(labelsize="x-small")
    inset.set_title(f"zoom: ±{half:.2g} m about the hover point", fontsize="x-small")
    inset.set_label(ZOOM_LABEL)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")


def _plane_p1p2(d: _Data):
    p = d.get(PLANT, "p", 3)[:, :2]
    p_d = d.opt(REFERENCE, "p_d", 3)
    p_d = None if p_d is None else p_d[:, :2]
    fig = _new_figure()
    ax = fig.add_subplot()
    paths = []
    if p_d is not None:
        _reference(ax, p_d[:, 0], p_d[:, 1])
        paths.append((p_d[:, 0], p_d[:, 1], DESIRED))
    ax.plot(p[:, 0], p[:, 1], label=r"actual $p$", **ACTUAL)
    paths.append((p[:, 0], p[:, 1], ACTUAL))
    _markers(ax, p[:, 0], p[:, 1])
    if p_d is None:
        log.info("plane_p1p2: no deviation circle (no Reference p_d recorded)")
    else:
        circle = _deviation_circle(ax, d.time, p, p_d)
        _zoom_on_circles(ax, [(*circle, {})] if circle else [], paths)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$p_1$ (m)")
    ax.set_ylabel(r"$p_2$ (m)")
    ax.legend(loc="upper left")
    ax.set_title(d.title(r"trajectory in the $p_1$-$p_2$ plane"))
    return fig


def _time_rows(d: _Data, what: str, rows: Sequence[tuple[str, np.ndarray | None, np.ndarray]],
               bounds: Sequence[tuple[str, np.ndarray | None]] = ()):
    """One subplot per row (label, desired or None, actual) against time, with optional (label, ±bound) lines."""
    fig = _new_figure()
    axes = fig.subplots(len(rows), 1, sharex=True, squeeze=False)[:, 0]
    for i, (ax, (label, desired, actual)) in enumerate(zip(axes, rows)):
        if desired is not None:
            ax.plot(d.time, desired, label="desired", **DESIRED)
        ax.plot(d.time, actual, label="actual", **ACTUAL)
        bound_label, bound = bounds[i] if i < len(bounds) else ("", None)
        if bound is not None:
            ax.plot(d.time, bound, label=bound_label, **BOUND)
            ax.plot(d.time, -bound, **BOUND)
        ax.set_ylabel(label)
        if desired is not None or bound is not None:
            ax.legend(loc="upper right")
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(d.title(what))
    d.mark_events(axes)
    return fig


def _positions(d: _Data):
    p = d.get(PLANT, "p", 3)
    p_d = d.opt(REFERENCE, "p_d", 3)
    return _time_rows(d, "position $p$", [(f"$p_{i + 1}$ (m)", None if p_d is None else p_d[:, i], p[:, i])
                                          for i in range(3)])


def _tracking_error(d: _Data):
    e = d.get(PLANT, "p", 3) - d.get(REFERENCE, "p_d", 3)
    return _time_rows(d, r"tracking error $p - p_d$",
                      [(f"$p_{i + 1} - p_{{d,{i + 1}}}$ (m)", None, e[:, i]) for i in range(3)])


def _euler_angles(d: _Data):
    eta = np.degrees(d.get(PLANT, "eta", 3))
    psi_d = d.opt(OUTER, "psi_d_out")
    desired = [d.opt(OUTER, "phi_d"), d.opt(OUTER, "theta_d"), psi_d if psi_d is not None else d.opt(REFERENCE, "psi_d")]
    bounds = [d.opt(OUTER, "phi_m"), d.opt(OUTER, "theta_m")]
    deg = [None if x is None else np.degrees(x) for x in desired + bounds]
    names = [r"roll $\phi$ (deg)", r"pitch $\theta$ (deg)", r"yaw $\psi$ (deg)"]
    return _time_rows(d, r"Euler angles $\phi$, $\theta$, $\psi$",
                      [(names[i], deg[i], eta[:, i]) for i in range(3)],
                      bounds=[(r"bound $\pm\phi_m$", deg[3]), (r"bound $\pm\theta_m$", deg[4])])


def _thrust(d: _Data):
    T = d.get(OUTER, "T")
    T_max = d.opt(OUTER, "T_max")
    fig = _new_figure()
    ax = fig.add_subplot()
    ax.plot(d.time, T, label="$T$", **ACTUAL)
    if T_max is not None:
        ax.plot(d.time, T_max, label=r"bound $T_{\max}$", **BOUND)
    _hover_thrust(ax, d)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("thrust $T$ (N)")
    ax.legend(loc="best")
    ax.set_title(d.title("thrust $T$"))
    d.mark_events([ax])
    return fig


def _hover_thrust(ax, d: _Data) -> None:
    """The hover thrust m g of the plant (its mass and gravity as the run had them): the level T settles to."""
    mg = d.hover_thrust()
    if mg is not None:
        ax.axhline(mg, label=f"$m g$ = {mg:.4g} N", **HOVER_THRUST)


def _image_points(d: _Data):
    """Figure 4.8: the target points in the virtual image plane, from start (circle) to end (triangle), and the
    desired image positions (crosses) when the scenario file gives them."""
    cam = d._name(CAMERA)
    n = 0
    while f"{cam}.yv1[{n + 1}]" in d.columns and f"{cam}.yv2[{n + 1}]" in d.columns:
        n += 1
    if n == 0:
        raise _Missing(f"{cam}.yv1[i], {cam}.yv2[i] not recorded")
    fig = _new_figure()
    ax = fig.add_subplot()
    for i in range(1, n + 1):
        y1, y2 = d.columns[f"{cam}.yv1[{i}]"], d.columns[f"{cam}.yv2[{i}]"]
        ok = np.isfinite(y1) & np.isfinite(y2)
        if not ok.any() or not (np.any(y1[ok] != 0.0) or np.any(y2[ok] != 0.0)):
            continue  # an unused point slot of the camera (beyond n_points) stays at 0
        ax.plot(y1[ok], y2[ok], label="point trajectories" if i == 1 else None, **ACTUAL)
        ax.plot(y1[ok][0], y2[ok][0], "o", mfc="none", mec="k", label="start" if i == 1 else None)
        ax.plot(y1[ok][-1], y2[ok][-1], "^", mfc="none", mec="k", label="end" if i == 1 else None)
    desired = _desired_image(d, cam)
    if desired is not None:
        ax.plot(desired[:, 0], desired[:, 1], "x", color="tab:blue", markersize=9, label="desired")
    ax.set_xlabel("virtual image $y_1$ (normalised)")
    ax.set_ylabel("virtual image $y_2$ (normalised)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best")
    ax.set_title(d.title("points in the virtual image plane"))
    return fig


def _desired_image(d: _Data, cam: str) -> np.ndarray | None:
    """Desired image positions: the scenario's ``desired_image`` of the camera, else the FMU's default."""
    from orchestrator.scenario.schema import load_document

    try:
        summary = d.summary
        try:  # (with its base chain merged: the camera's parameters may be in a base)
            scenario, _, _ = load_document(Path(summary["scenario"]["file"]), "scenario")
        except UserError as exc:
            log.info("image_points: no desired image points drawn: %s", exc)
            return None
        params = scenario["components"][cam].get("parameters") or {}
        if "desired_image" in params:
            desired = np.asarray(params["desired_image"], dtype=float)
        else:
            from orchestrator.fmi.fmu import load_model

            variables = load_model(Path(summary["components"][cam]["fmu"])).variables
            n = int(params.get("n_points", variables["n_points"].start))
            desired = np.array([[float(variables[f"desired_image[{i},{j}]"].start) for j in (1, 2)]
                                for i in range(1, n + 1)])
        return desired[:, :2] if desired.ndim == 2 and desired.shape[1] >= 2 else None
    except Exception:  # a plot without desired markers rather than a failed plot
        return None


FIGURES: dict[str, Callable[[_Data], object]] = {
    "trajectory_3d": _trajectory_3d,   # Figure 3.3
    "plane_p1p2": _plane_p1p2,         # Figures 3.9, 5.6
    "positions": _positions,           # Figures 3.7, 3.10, 3.11, 5.2, 5.4, 5.5, 5.7, 5.9, 5.10
    "tracking_error": _tracking_error,  # Figure 3.4
    "euler_angles": _euler_angles,     # Figures 3.5, 3.6, 3.8, 3.12, 5.3, 5.8
    "thrust": _thrust,                 # Figures 3.7, 3.11
    "image_points": _image_points,     # Figure 4.8
}


@contextlib.contextmanager
def _style() -> Iterator[None]:
    """Matplotlib's defaults plus ours, whatever the user's matplotlibrc says: the same bytes everywhere."""
    import matplotlib
    import matplotlib.style

    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        yield


def _selection(only: Sequence[str] | None) -> list[str]:
    if not only:
        return list(FIGURES)
    names = []
    for name in only:
        base = name.rsplit(".", 1)[0] if name.rsplit(".", 1)[-1] in FORMATS else name
        if base not in FIGURES:
            raise UserError(f"no figure {name!r}{did_you_mean(base, FIGURES)}; figures: {', '.join(FIGURES)}")
        names.append(base)
    return [n for n in FIGURES if n in names]


def make_figures(folder: Path, *, only: Sequence[str] | None = None,
                 components: Mapping[str, str] | None = None) -> dict[str, object]:
    """The figures that the folder's data allows, by name (matplotlib Figures, not saved); logs each skip.

    ``components`` maps a model identifier to the component to use ({"QuadrotorPlant": "uav2"}); by default the
    first component of each kind in summary.json. Raises UserError when no figure can be drawn."""
    names = _selection(only)
    data = _load(folder, components)
    figures, missing = {}, []
    with _style():
        for name in names:
            try:
                figures[name] = FIGURES[name](data)
            except _Missing as exc:
                missing.append((name, str(exc)))
    if not figures:
        reasons = "; ".join(dict.fromkeys(reason for _, reason in missing))
        comps = ", ".join(f"{n} ({mi})" for n, mi in data.available.items()) or "none listed"
        raise UserError(f"{folder}: nothing to plot, no quadrotor data recorded ({reasons}); the run's "
                        f"components: {comps}")
    for name, reason in missing:  # logged only when something is drawn: else the error says it in one line
        log.info("%s: skipped, %s", name, reason)
    return figures


def _ours(path: Path) -> bool:
    return not os.path.lexists(path) or written_by_plot(path)


def plot_results(folder: Path, *, formats: Sequence[str] = ("png",), only: Sequence[str] | None = None,
                 components: Mapping[str, str] | None = None) -> list[Path]:
    """Write the thesis figures of a results folder into it (``<name>.<format>``) and return the files written.

    Figures whose columns were not recorded are skipped (logged); a folder with nothing to plot raises UserError,
    and so does a file of one of these names that this module did not write (it is left alone)."""
    formats = _check_formats(formats)
    folder = Path(folder)
    figures = make_figures(folder, only=only, components=components)
    return _save(figures, folder, formats)


def _check_formats(formats: Sequence[str]) -> list[str]:
    formats = list(dict.fromkeys(formats))
    for fmt in formats:
        if fmt not in FORMATS:
            raise UserError(f"unknown plot format {fmt!r}; formats: {', '.join(FORMATS)}")
    return formats


def _save(figures: Mapping[str, object], folder: Path, formats: Sequence[str]) -> list[Path]:
    """Write each figure as ``<name>.<format>`` into the folder, atomically; refuses (UserError) before writing
    anything when one of those files exists and was not written by this module."""
    targets = [(name, fmt, folder / f"{name}.{fmt}") for name in figures for fmt in formats]
    foreign = [str(path) for _, _, path in targets if not _ours(path)]
    if foreign:
        raise UserError(f"not replacing {', '.join(foreign)}: not written by orchestrator plot (move it away "
                        f"or use --only to plot the other figures)")
    written = []
    with _style():
        for name, fmt, path in targets:
            partial = path.with_name(f".{path.name}.partial")
            try:
                figures[name].savefig(partial, format=fmt, metadata=_METADATA[fmt])
                os.replace(partial, path)
            finally:
                partial.unlink(missing_ok=True)
            written.append(path)
    return written


# ---- overlays: several runs in one figure per kind of plot they share ----

#: the thesis' line styles for compared runs, in order (Figure 5.6: red solid, black dash, blue dash-dot)
OVERLAY_STYLES = (
    {"color": "tab:red", "linestyle": "-", "linewidth": 1.4},
    {"color": "k", "linestyle": "--", "linewidth": 1.2},
    {"color": "tab:blue", "linestyle": "-.", "linewidth": 1.2},
    {"color": "tab:green", "linestyle": ":", "linewidth": 1.4},
    {"color": "tab:purple", "linestyle": "-", "linewidth": 1.0},
    {"color": "tab:orange", "linestyle": "--", "linewidth": 1.0},
)
OVERLAY_DESIRED = {"color": "0.45", "linestyle": "-.", "linewidth": 1.0}
LINESTYLES = ("-", "--", "-.", ":")
OVERLAY_FIGURES = ("trajectory_3d", "plane_p1p2", "positions", "tracking_error", "euler_angles", "thrust")


@dataclass
class _Run:
    data: _Data
    label: str
    style: dict


def check_style(style: Mapping, where: str) -> dict:
    """A run's line style from a comparison file or the API: ``color`` (any matplotlib colour) and
    ``linestyle`` (one of LINESTYLES), both optional."""
    from matplotlib.colors import is_color_like

    if not isinstance(style, Mapping):
        raise UserError(f"{where}: expected a mapping with color and/or linestyle, got {style!r}")
    unknown = set(style) - {"color", "linestyle"}
    if unknown:
        raise UserError(f"{where}: unknown key {sorted(unknown)[0]!r}; a style takes color and linestyle")
    if "color" in style and not is_color_like(style["color"]):
        raise UserError(f"{where}.color: {style['color']!r} is not a matplotlib colour (e.g. red, k, tab:blue, "
                        f"#1f77b4)")
    if "linestyle" in style and style["linestyle"] not in LINESTYLES:
        raise UserError(f"{where}.linestyle: expected one of {', '.join(map(repr, LINESTYLES))}, got "
                        f"{style['linestyle']!r}")
    return dict(style)


def _runs(folders: Sequence[Path], labels: Sequence[str] | None, styles: Sequence[Mapping | None] | None,
          components: Mapping[str, str] | None) -> list[_Run]:
    if len(folders) < 2:
        raise UserError(f"an overlay needs at least two results folders, got {len(folders)}")
    if labels is not None and len(labels) != len(folders):
        raise UserError(f"{len(labels)} labels for {len(folders)} results folders: give one --label per folder, "
                        f"in the same order")
    data = [_load(Path(f), components) for f in folders]
    if labels is None:
        names = [d.scenario for d in data]
        labels = [n if names.count(n) == 1 else _label_with_overrides(d) for n, d in zip(names, data)]
    out = []
    for i, (d, label) in enumerate(zip(data, labels)):
        style = dict(OVERLAY_STYLES[i % len(OVERLAY_STYLES)])
        style.update((styles or [None] * len(data))[i] or {})
        out.append(_Run(d, str(label) + d.status, style))
    return out


def _label_with_overrides(d: _Data) -> str:
    """A scenario name shared by several runs, told apart by their overrides (else their folder)."""
    overrides = (d.summary.get("scenario") or {}).get("overrides") or []
    return f"{d.scenario} ({', '.join(overrides)})" if overrides else f"{d.scenario} ({d.folder.name})"


def _shared_reference(runs: Sequence[_Run], n: int = 3) -> np.ndarray | None:
    """The first run's p_d[:, :n] when every run recorded it; the overlays draw one desired path (grey)."""
    refs = [r.data.opt(REFERENCE, "p_d", 3) for r in runs]
    if any(ref is None for ref in refs):
        return None
    return refs[0][:, :n]


def _overlay_3d(runs: Sequence[_Run], title: str):
    ps = [r.data.get(PLANT, "p", 3) for r in runs]
    fig = _new_figure()
    ax = fig.add_subplot(projection="3d")
    ref = _shared_reference(runs)
    if ref is not None:
        ax.plot(ref[:, 0], ref[:, 1], -ref[:, 2], label=r"desired $p_d$", **OVERLAY_DESIRED)
    for run, p in zip(runs, ps):
        ax.plot(p[:, 0], p[:, 1], -p[:, 2], label=run.label, **run.style)
    ax.set_xlabel(r"$p_1$ (m)")
    ax.set_ylabel(r"$p_2$ (m)")
    ax.set_zlabel(r"height $-p_3$ (m, NED $p_3$ down)")
    ax.legend(loc="upper left")
    ax.set_title(f"{title}: 3D trajectory")
    return fig


def _overlay_plane(runs: Sequence[_Run], title: str):
    ps = [r.data.get(PLANT, "p", 3) for r in runs]
    fig = _new_figure()
    ax = fig.add_subplot()
    ref = _shared_reference(runs, 2)
    paths, circles = [], []
    if ref is not None and _moves(ref[:, 0], ref[:, 1]):
        ax.plot(ref[:, 0], ref[:, 1], label=r"desired $p_d$", **OVERLAY_DESIRED)
        paths.append((ref[:, 0], ref[:, 1], OVERLAY_DESIRED))
    for run, p in zip(runs, ps):
        ax.plot(p[:, 0], p[:, 1], label=run.label, **run.style)
        paths.append((p[:, 0], p[:, 1], run.style))
        ok = np.all(np.isfinite(p[:, :2]), axis=1)
        if ok.any():  # start (circle) and end (triangle) of each run in its colour, as Figure 5.6
            first, last = np.argmax(ok), len(ok) - 1 - np.argmax(ok[::-1])
            ax.plot(p[first, 0], p[first, 1], **{**START, "color": run.style["color"], "label": None})
            ax.plot(p[last, 0], p[last, 1], **{**END, "color": run.style["color"], "label": None})
        p_d = run.data.opt(REFERENCE, "p_d", 3)
        if p_d is not None:
            circle_style = {"color": run.style["color"], "linestyle": run.style["linestyle"], "linewidth": 1.0}
            circle = _deviation_circle(ax, run.data.time, p[:, :2], p_d[:, :2], circle_style,
                                       label=f"{run.label}, max deviation")
            if circle:
                circles.append((*circle, circle_style))
    if ref is not None and not _moves(ref[:, 0], ref[:, 1]):
        ok = np.all(np.isfinite(ref), axis=1)
        ax.plot(ref[ok][:1, 0], ref[ok][:1, 1], label=r"desired $p_d$", **HOVER_POINT)
    _zoom_on_circles(ax, circles, paths)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$p_1$ (m)")
    ax.set_ylabel(r"$p_2$ (m)")
    ax.legend(loc="upper left")
    ax.set_title(f"{title}: " + r"$p_1$-$p_2$ plane (start ○, end △)")
    return fig


def _overlay_rows(runs: Sequence[_Run], title: str, ylabels: Sequence[str],
                  actual: Callable[[_Data], np.ndarray], desired: Callable[[_Data], np.ndarray | None] | None = None,
                  hover_thrust: bool = False):
    """One subplot per column of ``actual(data)`` against time, every run in its style; the legend (run labels)
    on the top subplot. The first run's desired values (grey) when ``desired`` gives them."""
    values = [actual(r.data) for r in runs]
    fig = _new_figure()
    axes = fig.subplots(len(ylabels), 1, sharex=True, squeeze=False)[:, 0]
    ref = desired(runs[0].data) if desired is not None else None
    for i, (ax, ylabel) in enumerate(zip(axes, ylabels)):
        if ref is not None and ref[:, i] is not None and np.any(np.isfinite(ref[:, i])):
            ax.plot(runs[0].data.time, ref[:, i], label="desired", **OVERLAY_DESIRED)
        for run, v in zip(runs, values):
            ax.plot(run.data.time, v[:, i], label=run.label, **run.style)
        ax.set_ylabel(ylabel)
    if hover_thrust:
        levels = {r.data.hover_thrust() for r in runs}
        if len(levels) == 1 and None not in levels:
            axes[0].axhline(levels.pop(), label=f"$m g$ = {runs[0].data.hover_thrust():.4g} N", **HOVER_THRUST)
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(title)
    return fig


def _overlay_angles_desired(d: _Data) -> np.ndarray | None:
    psi_d = d.opt(OUTER, "psi_d_out")
    psi_d = psi_d if psi_d is not None else d.opt(REFERENCE, "psi_d")
    cols = [d.opt(OUTER, "phi_d"), d.opt(OUTER, "theta_d"), psi_d]
    if all(c is None for c in cols):
        return None
    return np.degrees(np.column_stack([np.full(d.time.shape, np.nan) if c is None else c for c in cols]))


OVERLAYS: dict[str, Callable[[Sequence[_Run], str], object]] = {
    "trajectory_3d": _overlay_3d,  # Figure 4.13
    "plane_p1p2": _overlay_plane,  # Figure 5.6
    "positions": lambda runs, title: _overlay_rows(  # Figure 4.4
        runs, f"{title}: position $p$", [f"$p_{i}$ (m)" for i in (1, 2, 3)], lambda d: d.get(PLANT, "p", 3),
        lambda d: d.opt(REFERENCE, "p_d", 3)),
    "tracking_error": lambda runs, title: _overlay_rows(
        runs, f"{title}: tracking error $p - p_d$", [f"$p_{i} - p_{{d,{i}}}$ (m)" for i in (1, 2, 3)],
        lambda d: d.get(PLANT, "p", 3) - d.get(REFERENCE, "p_d", 3)),
    "euler_angles": lambda runs, title: _overlay_rows(
        runs, rf"{title}: Euler angles (deg)", [r"roll $\phi$", r"pitch $\theta$", r"yaw $\psi$"],
        lambda d: np.degrees(d.get(PLANT, "eta", 3)), _overlay_angles_desired),
    "thrust": lambda runs, title: _overlay_rows(
        runs, f"{title}: thrust $T$", ["thrust $T$ (N)"], lambda d: d.get(OUTER, "T")[:, None], hover_thrust=True),
}


def make_overlays(folders: Sequence[Path], *, labels: Sequence[str] | None = None,
                  styles: Sequence[Mapping | None] | None = None, only: Sequence[str] | None = None,
                  components: Mapping[str, str] | None = None, title: str | None = None) -> dict[str, object]:
    """The figures every run's data allows, each drawing all runs with a legend (labels: ``labels``, else the
    scenario names), by name (matplotlib Figures, not saved). A figure some run lacks the data for is skipped
    (logged); none at all raises UserError. Event marks are left out (each run has its own)."""
    names = [n for n in _selection(only) if n in OVERLAYS]
    if only and not names:
        raise UserError(f"no overlay of {', '.join(only)}; overlays: {', '.join(OVERLAYS)}")
    runs = _runs(folders, labels, styles, components)
    title = title or f"{len(runs)} runs"
    figures, missing = {}, []
    with _style():
        for name in names:
            try:
                figures[name] = OVERLAYS[name](runs, title)
            except _Missing as exc:
                missing.append((name, str(exc)))
    if not figures:
        reasons = "; ".join(dict.fromkeys(reason for _, reason in missing))
        raise UserError(f"nothing to overlay: the runs share no figure ({reasons})")
    for name, reason in missing:
        log.info("%s: no overlay, %s in one of the runs", name, reason)
    return figures


def plot_overlays(folders: Sequence[Path], out: Path, *, labels: Sequence[str] | None = None,
                  styles: Sequence[Mapping | None] | None = None, formats: Sequence[str] = ("png",),
                  only: Sequence[str] | None = None, components: Mapping[str, str] | None = None,
                  title: str | None = None) -> list[Path]:
    """Write the overlays of several results folders into ``out`` (created if missing) and return the files.
    As for plot_results, a file of one of these names that this module did not write is left alone (UserError)."""
    formats = _check_formats(formats)
    out = Path(out)
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise UserError(f"--out {out} is not a folder (a symbolic link or a file); give a folder for the overlays")
    figures = make_overlays(folders, labels=labels, styles=styles, only=only, components=components, title=title)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create the overlay folder {out}: {exc.strerror or exc}") from None
    return _save(figures, out, formats)


# ---- comparison files: the runs of a thesis figure, with labels and styles ----

#: a comparison file is a few lines; anything far larger is not one
MAX_COMPARISON_BYTES = 1 << 20
_COMPARISON_KEYS = {"name", "thesis", "title", "figures", "runs"}
_RUN_KEYS = {"scenario", "set", "label", "style"}


@dataclass
class ComparisonRun:
    scenario: Path  # resolved against the comparison file's folder
    overrides: dict
    label: str
    style: dict | None
    key: str  # the run's results folder inside the comparison's output folder


@dataclass
class Comparison:
    path: Path
    name: str
    title: str
    figures: list[str] | None
    runs: list[ComparisonRun]


def load_comparison(path: str | Path) -> Comparison:
    """A comparison file (scenarios/comparisons/*.yaml): ``runs`` (each a ``scenario`` relative to the file, an
    optional ``set`` mapping as a campaign's, a ``label`` for the legend and an optional ``style``), an optional
    ``title`` and ``figures`` (default: every figure the runs share). Bad keys raise UserError naming file and
    key."""
    import re

    from orchestrator.scenario.schema import load_yaml_file

    path = Path(path)
    raw, lines = load_yaml_file(path, "comparison")

    def error(key: str, problem: str) -> UserError:
        line = lines.get(tuple(int(k) if k.isdigit() else k for k in key.split("."))) if key else None
        return UserError(f"{path}{f':{line}' if line else ''}: {key + ': ' if key else ''}{problem}")

    if not isinstance(raw, dict):
        raise error("", "expected a mapping with runs: [{scenario, label, set}, ...]")
    unknown = sorted(set(raw) - _COMPARISON_KEYS)
    if unknown:
        raise error(unknown[0], f"unknown key{did_you_mean(unknown[0], _COMPARISON_KEYS)}; a comparison has "
                                f"{', '.join(sorted(_COMPARISON_KEYS))}")
    runs = raw.get("runs")
    if not isinstance(runs, list) or len(runs) < 2:
        raise error("runs", "expected a list of at least two runs, each {scenario: FILE, label: TEXT}")
    figures = raw.get("figures")
    if figures is not None:
        if not isinstance(figures, list) or not all(isinstance(f, str) and f in OVERLAYS for f in figures):
            raise error("figures", f"expected a list of overlay names from {', '.join(OVERLAYS)}, got {figures!r}")
    out = []
    for i, run in enumerate(runs):
        where = f"runs.{i}"
        if not isinstance(run, dict):
            raise error(where, "expected a mapping {scenario: FILE, label: TEXT, set: {...}}")
        unknown = sorted(set(run) - _RUN_KEYS)
        if unknown:
            raise error(f"{where}.{unknown[0]}", f"unknown key{did_you_mean(unknown[0], _RUN_KEYS)}; a run has "
                                                 f"{', '.join(sorted(_RUN_KEYS))}")
        if not isinstance(run.get("scenario"), str):
            raise error(f"{where}.scenario", "expected the scenario file, relative to this file")
        if not isinstance(run.get("label"), str) or not run["label"].strip():
            raise error(f"{where}.label", "expected the text of the run's legend entry")
        overrides = run.get("set") or {}
        if not isinstance(overrides, dict):
            raise error(f"{where}.set", "expected a mapping {COMP.NAME: VALUE} as --set takes")
        style = None if run.get("style") is None else check_style(run["style"], f"{path}: {where}.style")
        key = f"{i + 1:02d}-" + (re.sub(r"[^A-Za-z0-9._]+", "-", run["label"]).strip("-")[:60] or "run")
        out.append(ComparisonRun((path.parent / run["scenario"]).resolve(), dict(overrides), run["label"], style,
                                 key))
    title = raw.get("title") or raw.get("name") or path.stem
    return Comparison(path, str(raw.get("name") or path.stem), str(title), figures, out)
