"""Thesis-style figures of a results folder (Figures 3.3-3.12 and 5.2-5.10).

The components are found by the model identifier of their FMU in summary.json (QuadrotorPlant, Reference,
OuterLoop), whatever the scenario named them. Each figure is drawn only when its columns were recorded; what is
skipped is logged (logger ``orchestrator.plots``). As in the thesis, desired values are dash-dot blue and actual
values solid red. Heights: p is in NED, so the 3D view plots -p3 upward.

The figures have fixed names inside the results folder, which this module owns: every file it writes carries
the marker ``orchestrator.plots`` in its metadata, and a file of the same name without it (one the user made)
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

from .errors import InputFileError, UserError, did_you_mean
from .files import MAX_TABLE_BYTES, file_kind, read_bounded
from .results import PLOT_MARK, SERIES_FILE, SUMMARY_FILE, read_series, written_by_plot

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
        """A dotted vertical line at each event, labelled above the top plot (scenario events, events.csv)."""
        for n, (t, label) in enumerate(self.events):
            for ax in axes:
                ax.axvline(t, **EVENT)
            axes[0].annotate(label, xy=(t, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2 - 9 * (n % 3)),
                             textcoords="offset points", fontsize="x-small", color=EVENT["color"], va="top")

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
        summary = _read_summary(folder / SUMMARY_FILE)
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
        names = [n for n, c in comps.items() if isinstance(c, dict) and c.get("model_identifier") == kind]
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


def _read_summary(path: Path) -> dict:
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


def _deviation_circle(ax, t: np.ndarray, p: np.ndarray, p_d: np.ndarray) -> None:
    """Figure 5.6: a circle about the hover point with the largest deviation over the final half as radius."""
    since = t[-1] - 0.5 * (t[-1] - t[0])
    window = p_d[t >= since]
    window = window[np.all(np.isfinite(window), axis=1)]
    if _moves(*window.T):
        log.info("plane_p1p2: no deviation circle (the reference moves over the final half: not a hover)")
        return
    r = deviation_radius(t, p, p_d)
    if not window.size or not np.isfinite(r):
        log.info("plane_p1p2: no deviation circle (no finite samples over the final half)")
        return
    centre = window[-1]
    phi = np.linspace(0.0, 2.0 * np.pi, 241)
    ax.plot(centre[0] + r * np.cos(phi), centre[1] + r * np.sin(phi), color="0.2", linewidth=1.0, linestyle=":",
            label=f"max deviation, final half: r = {r:.3g} m")
    log.info("plane_p1p2: deviation radius %.6g m about (%.6g, %.6g) m over t >= %.6g s", r, *centre, since)


def _plane_p1p2(d: _Data):
    p = d.get(PLANT, "p", 3)[:, :2]
    p_d = d.opt(REFERENCE, "p_d", 3)
    p_d = None if p_d is None else p_d[:, :2]
    fig = _new_figure()
    ax = fig.add_subplot()
    if p_d is not None:
        _reference(ax, p_d[:, 0], p_d[:, 1])
    ax.plot(p[:, 0], p[:, 1], label=r"actual $p$", **ACTUAL)
    _markers(ax, p[:, 0], p[:, 1])
    if p_d is None:
        log.info("plane_p1p2: no deviation circle (no Reference p_d recorded)")
    else:
        _deviation_circle(ax, d.time, p, p_d)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(r"$p_1$ (m)")
    ax.set_ylabel(r"$p_2$ (m)")
    ax.legend(loc="best")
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
    ax.set_xlabel("time (s)")
    ax.set_ylabel("thrust $T$ (N)")
    ax.legend(loc="best")
    ax.set_title(d.title("thrust $T$"))
    d.mark_events([ax])
    return fig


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
    from .scenario import load_yaml_file

    try:
        summary = d.summary
        try:
            scenario, _ = load_yaml_file(Path(summary["scenario"]["file"]), "scenario")
        except UserError as exc:
            log.info("image_points: no desired image points drawn: %s", exc)
            return None
        params = scenario["components"][cam].get("parameters") or {}
        if "desired_image" in params:
            desired = np.asarray(params["desired_image"], dtype=float)
        else:
            from .fmu import load_model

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
    formats = list(dict.fromkeys(formats))
    for fmt in formats:
        if fmt not in FORMATS:
            raise UserError(f"unknown plot format {fmt!r}; formats: {', '.join(FORMATS)}")
    folder = Path(folder)
    figures = make_figures(folder, only=only, components=components)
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
