"""The campaign report, computed from the store alone: ``report/margins.csv``, ``margins.md``, ``runs.csv`` and PNG
plots (matplotlib Agg).

Everything is derived from the stored runs, sorted, and replayed through the same search, so the report of a
campaign that was killed and resumed is byte for byte the report of an uninterrupted one, whatever the number
of workers or the scheduler. Wall times and worker names stay in the store and are left out here for that reason.

Margins are reported as the configured link delay and as the total loop latency: delay + the master's
algorithmic lag around the loop + fixed delays on the way back + the hold (half the slower step of the link's
ends, the mean delay of a zero-order hold), which is what theory's delay means.
"""
from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from typing import Any

from .search import SearchSpec, SearchState, as_search, plan
from .store import Store

REPORT_DIR = "report"
_TMP = re.compile(r"/tmp/qcs_fmus_\w+")


def _num(x: Any, digits: int = 10) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return f"{x:.{digits}g}"
    return str(x)


def _shown(value: Any) -> str:
    from .spec import display

    return display(value)


def _clean(text: str | None) -> str:
    if not text:
        return ""
    return _TMP.sub("<fmu>", text.splitlines()[0])[:300]


def describe_margin(st: SearchState, resolution: float, info: dict) -> str:
    d = lambda u: float(f"{u * resolution:.12g}")  # noqa: E731
    extra = info.get("lag_s", 0.0) + info.get("return_delay_s", 0.0) + info.get("hold_s", 0.0)
    if st.status == "found":
        lo, hi = st.bracket
        text = (f"margin {d(lo):.6g} s (bracket {d(lo):.6g} .. {d(hi):.6g} s); total loop latency "
                f"{d(lo) + extra:.6g} s (lag {info.get('lag_s', 0):.6g} + hold {info.get('hold_s', 0):.6g} s)")
    elif st.status == "above_range":
        text = f"stable over the whole range: margin >= {d(st.margin):.6g} s (total latency >= {d(st.margin) + extra:.6g} s)"
    elif st.status == "below_range":
        text = f"not stable even at the bottom of the range, {d(st.bracket[1]):.6g} s"
    elif st.status == "error":
        text = f"search stopped by a failed run (error or timeout) at {d(st.error_at):.6g} s"
    else:
        text = "incomplete"
    if st.non_monotone:
        text += f"; NON-MONOTONE at {', '.join(f'{d(u):.6g}' for u in st.non_monotone)} s"
    return text


def summarize(store: Store) -> tuple[dict, list[dict], list[dict]]:
    """(report meta, one row per variation, the runs), deterministic and order-independent."""
    import json

    meta = json.loads(store.meta("report") or "{}")
    stability = meta.get("stability", {})
    undecided, on_error = stability.get("undecided", "unstable"), stability.get("on_error", "stop")
    runs = store.runs()
    by_var: dict[int, list[dict]] = {}
    for r in runs:
        by_var.setdefault(r["variation"], []).append(r)
    rows = []
    for v in store.variations():
        spec = SearchSpec(*v["search"][:5], tuple(v["search"][5]))
        vr = by_var.get(v["id"], [])
        known = {r["delay_units"]: as_search(r["verdict"], undecided, on_error) for r in vr}
        st = plan(spec, known)
        res = v["resolution_s"]
        d = (lambda u: None if u is None else float(f"{u * res:.12g}"))
        info = v["info"]
        lag, hold, back = info.get("lag_s", 0.0), info.get("hold_s", 0.0), info.get("return_delay_s", 0.0)
        margin = d(st.margin) if st.status in ("found", "above_range") else None
        counts = {f"n_{k}": sum(1 for r in vr if r["verdict"] == k) for k in ("stable", "undecided", "diverged",
                                                                               "error", "timeout")}
        first_error = next((r for r in vr if r["verdict"] in ("error", "timeout")), None)
        rows.append({
            "variation": v["id"], "label": v["label"], "params": v["params"], "theory": v["theory"],
            "status": st.status if st.done else "incomplete", "state": st,
            "margin_s": margin, "bracket_lo_s": d(st.bracket[0]), "bracket_hi_s": d(st.bracket[1]),
            "tolerance_s": d(spec.tol), "resolution_s": res, "algorithm": info.get("algorithm"),
            "lag_s": lag, "return_delay_s": back, "hold_s": hold,
            "total_latency_s": None if margin is None else float(f"{margin + lag + back + hold:.12g}"),
            "search_runs": len(set(st.used)), "runs": len(vr), **counts,
            "non_monotone_s": [d(u) for u in st.non_monotone],
            "error_text": _clean(first_error["reason"]) if first_error else "",
            "error_delay_s": first_error["delay_s"] if first_error else None,
            "run_list": vr,
        })
    return meta, rows, runs


def report_write_error(folder: Path, exc: OSError):
    """The one-paragraph error for a report that could not be written (the store is not affected)."""
    from ..errors import UserError
    from .store import disk_full

    what = "no space left on device" if disk_full(exc) else "error"
    return UserError(f"cannot write the report in {Path(folder) / REPORT_DIR}: {what} ({exc}). Every run is stored; "
                     f"write the report later with: orchestrator report {folder}")


def write_report(folder: Path, store: Store | None = None) -> list[Path]:
    folder = Path(folder)
    own = store is None
    if own:
        store = Store.open(folder, readonly=True)
    try:
        meta, rows, runs = summarize(store)
    finally:
        if own:
            store.close()
    out = folder / REPORT_DIR
    out.mkdir(exist_ok=True)
    files: dict[str, bytes] = {}
    dims = meta.get("dimensions", [])
    theory_names = sorted({k for r in rows for k in r["theory"]})
    files["margins.csv"] = _margins_csv(rows, dims, theory_names)
    files["margins.md"] = _margins_md(meta, rows, dims, theory_names).encode()
    files["runs.csv"] = _runs_csv(rows)
    files.update(_plots(meta, rows, dims, theory_names))
    written = []
    for name, data in sorted(files.items()):
        tmp = out / (name + ".tmp")
        try:
            tmp.write_bytes(data)
            tmp.replace(out / name)
        except OSError:
            tmp.unlink(missing_ok=True)  # a full disk: the previous file stays whole, no half-written copy
            raise
        written.append(out / name)
    for stale in out.iterdir():
        if stale.suffix in (".png", ".csv", ".md") and stale.name not in files:
            stale.unlink()
    return written


# ------------------------------------------------------------------------------------------------ tables
_COLUMNS = ["status", "margin_s", "bracket_lo_s", "bracket_hi_s", "tolerance_s", "resolution_s", "algorithm",
            "lag_s", "return_delay_s", "hold_s", "total_latency_s", "search_runs", "runs", "n_stable",
            "n_undecided", "n_diverged", "n_error", "n_timeout"]


def _margins_csv(rows, dims, theory_names) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["variation", "label"] + dims + _COLUMNS + ["non_monotone_s", "error_text"]
               + [f"theory_{t}_s" for t in theory_names])
    for r in rows:
        w.writerow([r["variation"], r["label"]] + [_shown(r["params"].get(k, "")) for k in dims]
                   + [_num(r[c]) for c in _COLUMNS]
                   + [";".join(_num(x) for x in r["non_monotone_s"]), r["error_text"]]
                   + [_num(r["theory"].get(t)) for t in theory_names])
    return buf.getvalue().encode()


def _runs_csv(rows) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    keys = ["t_end", "fraction_run", "final_envelope", "previous_envelope", "growth_ratio", "peak", "deviation"]
    w.writerow(["variation", "label", "delay_units", "delay_s", "verdict", "status"] + keys + ["reason"])
    for r in rows:
        for x in r["run_list"]:
            w.writerow([r["variation"], r["label"], x["delay_units"], _num(x["delay_s"]), x["verdict"], x["status"]]
                       + [_num(x["metrics"].get(k)) for k in keys] + [_clean(x["reason"])])
    return buf.getvalue().encode()


def _margins_md(meta, rows, dims, theory_names) -> str:
    st = meta.get("stability", {})
    delay = meta.get("delay", {})
    links = ", ".join(f"{l['label']} (x{l['scale']:g})" for l in meta.get("links", []))
    lines = [f"# Delay margins: {meta.get('name', '')}", ""]
    if meta.get("thesis"):
        lines += [f"Thesis: {meta['thesis']}", ""]
    if meta.get("description"):
        lines += [str(meta["description"]).strip(), ""]
    lines += [f"Varied delay: {links}; search {delay.get('method')} over {delay.get('range')} s to "
              f"{delay.get('tolerance')} s" + (f", {delay.get('points')} delays per round"
                                                if delay.get("method") == "multisection" else "")
              + (f", {delay.get('spot_check')} spot checks below each margin" if delay.get("spot_check") else "")
              + ".",
              f"Stable: the error ({', '.join(st.get('signals', []))}, 2-norm) stays within {st.get('bound')} over "
              f"the final {st.get('window')} s and grows at most {st.get('growth')}x over the window before; "
              f"diverged beyond {st.get('diverge_above')}"
              + (f" or growing {st['growth_stop']['factor']}x per window over {st['growth_stop']['windows']} windows"
                 if st.get("growth_stop") else "")
              + f"; undecided runs count as {st.get('undecided')}.",
              "Total latency = margin + algorithmic lag of the master around the loop + fixed delays on the way "
              "back + hold (half the slower step of the link's ends).", ""]
    head = ["variation"] + ["status", "margin [s]", "bracket [s]", "lag [s]", "hold [s]", "total latency [s]",
                            "runs (search)", "monotone"] + [f"{t} [s]" for t in theory_names]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join("---" for _ in head) + "|")
    for r in rows:
        bracket = (f"{_num(r['bracket_lo_s'], 6)} .. {_num(r['bracket_hi_s'], 6)}"
                   if r["bracket_lo_s"] is not None or r["bracket_hi_s"] is not None else "")
        margin = _num(r["margin_s"], 6)
        if r["status"] == "above_range":
            margin = ">= " + margin
        cells = [r["label"], r["status"], margin, bracket, _num(r["lag_s"], 6), _num(r["hold_s"], 6),
                 _num(r["total_latency_s"], 6), f"{r['runs']} ({r['search_runs']})",
                 "yes" if not r["non_monotone_s"] else "NO: " + ", ".join(_num(x, 6) for x in r["non_monotone_s"])]
        cells += [_num(r["theory"].get(t), 6) for t in theory_names]
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    errors = [r for r in rows if r["error_text"]]
    if errors:
        lines += ["", "Runs that failed (recorded as their result):", ""]
        for r in errors:
            lines.append(f"- {r['label']}, delay {_num(r['error_delay_s'], 6)} s: {r['error_text']}")
    n_timeout = sum(r["n_timeout"] for r in rows)
    if n_timeout:
        lines += ["", f"{n_timeout} run(s) had no result within run_timeout and were killed (verdict timeout in "
                      f"runs.csv; counted like errors, as stability.on_error says)."]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------ plots
def _plots(meta, rows, dims, theory_names) -> dict[str, bytes]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files: dict[str, bytes] = {}
    with plt.rc_context({"figure.dpi": 100, "font.size": 9, "svg.hashsalt": "qcs"}):
        for dim in dims:
            values = []
            for r in rows:
                v = r["params"].get(dim)
                if v not in values:
                    values.append(v)
            if len(values) > 1:
                files[f"margin_vs_{_slug(dim)}.png"] = _png(_margin_vs(plt, meta, rows, dims, dim, values,
                                                                       theory_names))
        if any(r["theory"] for r in rows):
            files["theory_comparison.png"] = _png(_theory_plot(plt, meta, rows, theory_names))
        if any(x["metrics"].get("deviation") is not None for r in rows for x in r["run_list"]):
            files["deviation_vs_delay.png"] = _png(_deviation_plot(plt, meta, rows))
    return files


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_") or "dim"


def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _is_numeric(values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def _margin_vs(plt, meta, rows, dims, dim, values, theory_names):
    n_groups = len({tuple(_shown(r["params"].get(d)) for d in dims if d != dim) for r in rows})
    fig, ax = plt.subplots(figsize=(7, 4.4 + 0.18 * (n_groups + len(theory_names)) / 2))
    numeric = _is_numeric(values)
    xs = {(_shown(v)): (v if numeric else i) for i, v in enumerate(values)}
    others = [d for d in dims if d != dim]
    groups: dict[str, list[dict]] = {}
    for r in rows:
        name = ", ".join(f"{d}={_shown(r['params'].get(d))}" for d in others) or "margin"
        groups.setdefault(name, []).append(r)
    top = max([r["bracket_hi_s"] or r["margin_s"] or 0 for r in rows] + [0])
    for gi, (name, rs) in enumerate(groups.items()):
        rs = sorted(rs, key=lambda r: xs[_shown(r["params"].get(dim))])
        x = [xs[_shown(r["params"].get(dim))] for r in rs]
        y = [r["margin_s"] if r["margin_s"] is not None else math.nan for r in rs]
        up = [((r["bracket_hi_s"] - r["margin_s"]) if (r["bracket_hi_s"] is not None and r["margin_s"] is not None)
               else 0.0) for r in rs]
        line = ax.errorbar(x, y, yerr=[[0.0] * len(y), up], marker="o", capsize=3, label=name)
        color = line[0].get_color()
        for ti, t in enumerate(theory_names):
            ty = [r["theory"].get(t, math.nan) for r in rows_sorted(rs, xs, dim)]
            if not all(math.isnan(v) for v in ty):
                ax.plot(x, ty, _THEORY_STYLES[ti % len(_THEORY_STYLES)], color=color, lw=1, markersize=4,
                        fillstyle="none")
                top = max([top] + [v for v in ty if not math.isnan(v)])
        for xi, r in zip(x, rs):
            if r["status"] == "above_range":
                ax.plot([xi], [r["margin_s"]], marker="^", color=color, markersize=9)
            elif r["status"] == "below_range":
                ax.plot([xi], [r["bracket_hi_s"]], marker="v", color=color, markersize=9)
    for ti, t in enumerate(theory_names):
        if any(t in r["theory"] for r in rows):
            ax.plot([], [], _THEORY_STYLES[ti % len(_THEORY_STYLES)], color="0.3", fillstyle="none",
                    label=f"theory: {t}")
    if not numeric:
        ax.set_xticks(list(range(len(values))), [_shown(v) for v in values])
    ax.set_xlabel(dim)
    ax.set_ylabel("delay margin [s] (configured link delay)")
    ax.set_ylim(bottom=0, top=top * 1.1 if top > 0 else None)
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{meta.get('name', '')}: margin against {dim}")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    fig.tight_layout()
    return fig


_THEORY_STYLES = ["s--", "D:", "v-.", "p--", "h:"]


def rows_sorted(rs, xs, dim):
    return sorted(rs, key=lambda r: xs[_shown(r["params"].get(dim))])


def _theory_plot(plt, meta, rows, theory_names):
    import numpy as np

    series = [("co-simulation margin (configured delay)", lambda r: r["margin_s"], {}),
              ("co-simulation total loop latency", lambda r: r["total_latency_s"], {})]
    series += [(f"theory: {t}", (lambda r, t=t: r["theory"].get(t)), {"hatch": "//", "alpha": 0.85})
               for t in theory_names]
    n = len(series)
    height = max(3.0, 0.3 * n * len(rows) + 1.6)
    fig, ax = plt.subplots(figsize=(8.5, min(height, 40)))
    y = np.arange(len(rows))[::-1].astype(float)
    w = 0.8 / n
    top = 0.0
    for j, (label, get, style) in enumerate(series):
        vals = [get(r) for r in rows]
        pos = y + (n / 2 - j - 0.5) * w
        ax.barh(pos, [0.0 if v is None else v for v in vals], height=w, label=label, **style)
        for yi, v, r in zip(pos, vals, rows):
            if v is not None:
                mark = ">= " if j < 2 and r["status"] == "above_range" else ""
                ax.text(v, yi, f" {mark}{v:.4g}", va="center", fontsize=6)
                top = max(top, v)
    ax.set_yticks(y, [r["label"] for r in rows], fontsize=7)
    ax.set_xlim(0, top * 1.15 if top > 0 else 1)
    ax.set_xlabel("delay [s]")
    ax.set_title(f"{meta.get('name', '')}: co-simulation margins and theory")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.08 * 8 / min(height, 40)), ncol=2)
    fig.tight_layout()
    return fig


def _deviation_plot(plt, meta, rows):
    fig, ax = plt.subplots(figsize=(7, 4.6 + 0.1 * len(rows)))
    markers = {"stable": "o", "undecided": "^", "diverged": "x", "error": "s", "timeout": "D"}
    for r in rows:
        pts = sorted((x["delay_s"], x["metrics"].get("deviation"), x["verdict"]) for x in r["run_list"]
                     if x["metrics"].get("deviation") is not None)
        if not pts:
            continue
        line, = ax.plot([p[0] for p in pts], [max(p[1], 1e-12) for p in pts], "-", lw=0.8, label=r["label"])
        for verdict, m in markers.items():
            sel = [p for p in pts if p[2] == verdict]
            if sel:
                ax.plot([p[0] for p in sel], [max(p[1], 1e-12) for p in sel], m, color=line.get_color(),
                        markersize=5, fillstyle="none" if verdict != "diverged" else "full")
    for verdict, m in markers.items():
        ax.plot([], [], m, color="0.3", fillstyle="none" if verdict != "diverged" else "full", label=verdict)
    ax.set_yscale("log")
    ax.set_xlabel("configured delay [s]")
    ax.set_ylabel("largest deviation over the final part of the run")
    ax.set_title(f"{meta.get('name', '')}: deviation against delay (cf. Figure 5.6)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    return fig
