"""The campaign report, computed from the store alone: ``report/margins.csv``, ``margins.md``, ``runs.csv`` and PNG
plots (matplotlib Agg).

Everything is derived from the stored runs, sorted, and replayed through the same search, so the report of a
campaign that was killed and resumed is byte for byte the report of an uninterrupted one, whatever the number
of workers or the scheduler. Wall times and worker names stay in the store and are left out here for that reason.

Margins are reported as the configured link delay and as the total loop latency: delay + the master's
algorithmic lag around the loop + fixed delays on the way back + the hold (half the slower step of the link's
ends, the mean delay of a zero-order hold), which is what theory's delay means. A ``search:`` campaign reports
the largest stable value of its parameter instead (no latency columns, no unit suffixes), and a campaign with
repetitions the fraction of stable runs per value (report_fractions.py).
"""
from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path
from typing import Any

from orchestrator.campaign.search import SearchSpec, SearchState, as_search, plan, value_verdicts
from orchestrator.campaign.report_cells import _num, _shown, value_columns
from orchestrator.campaign.report_fractions import (deviations_csv, deviations_md, fraction_plot, fractions_csv,
                                                   fractions_md, has_deviations, repetitions_text)
from orchestrator.campaign.store import Store

REPORT_DIR = "report"
_TMP = re.compile(r"/tmp/qcs_fmus_\w+")


def _clean(text: str | None) -> str:
    if not text:
        return ""
    return _TMP.sub("<fmu>", text.splitlines()[0])[:300]


def quantity(meta: dict) -> tuple[str, str]:
    """(what the campaign searches, its unit as a suffix): ("delay", " s"), or a search: campaign's parameter."""
    search = meta.get("search")
    return (search["parameter"], "") if search else ("delay", " s")


def describe_margin(st: SearchState, resolution: float, info: dict) -> str:
    d = lambda u: float(f"{u * resolution:.12g}")  # noqa: E731
    name = info.get("parameter")  # a search: campaign's parameter (no unit, no loop latency), else the delay
    unit, at = ("", f"{name} = ") if name else (" s", "")
    extra = info.get("lag_s", 0.0) + info.get("return_delay_s", 0.0) + info.get("hold_s", 0.0)
    if st.status == "found":
        lo, hi = st.bracket
        text = (f"largest stable {name} " if name else "margin ") + \
            f"{d(lo):.6g}{unit} (bracket {d(lo):.6g} .. {d(hi):.6g}{unit})"
        if not name:
            text += (f"; total loop latency {d(lo) + extra:.6g} s (lag {info.get('lag_s', 0):.6g} + hold "
                     f"{info.get('hold_s', 0):.6g} s)")
    elif st.status == "above_range":
        text = "stable over the whole range: " + (f"{name} >= {d(st.margin):.6g}" if name else
                                                  f"margin >= {d(st.margin):.6g} s (total latency >= "
                                                  f"{d(st.margin) + extra:.6g} s)")
    elif st.status == "below_range":
        text = f"not stable even at the bottom of the range, {at}{d(st.bracket[1]):.6g}{unit}"
    elif st.status == "error":
        text = f"search stopped by a failed run (error or timeout) at {at}{d(st.error_at):.6g}{unit}"
    else:
        text = "incomplete"
    if st.non_monotone:
        text += f"; NON-MONOTONE at {', '.join(f'{d(u):.6g}' for u in st.non_monotone)}{unit}"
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
        info = v["info"]
        count, fraction = info.get("repetitions", 1), info.get("stable_fraction", 1.0)
        by_value: dict[int, dict[int, str]] = {}
        for r in vr:
            by_value.setdefault(r["delay_units"], {})[r["repetition"]] = as_search(r["verdict"], undecided, on_error)
        known = value_verdicts(by_value, count, fraction)
        st = plan(spec, known)
        res = v["resolution_s"]
        d = (lambda u: None if u is None else float(f"{u * res:.12g}"))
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
            "total_latency_s": (None if margin is None or info.get("parameter") else
                                float(f"{margin + lag + back + hold:.12g}")),
            "search_runs": len(set(st.used)), "runs": len(vr), **counts,
            "non_monotone_s": [d(u) for u in st.non_monotone],
            "error_text": _clean(first_error["reason"]) if first_error else "",
            "error_delay_s": first_error["delay_s"] if first_error else None,
            "run_list": vr, "parameter": info.get("parameter"), "repetitions": count, "stable_fraction": fraction,
            "seeds": info.get("seeds", []),
            "fractions": [{"units": u, "value": d(u), "runs": len(reps),
                           "stable": sum(1 for x in reps.values() if x == "stable"),
                           "fraction": sum(1 for x in reps.values() if x == "stable") / len(reps),
                           "counts_as": known.get(u, "incomplete")} for u, reps in sorted(by_value.items())],
        })
        rows[-1]["fraction_stable_at_margin"] = next((f["fraction"] for f in rows[-1]["fractions"]
                                               if margin is not None and f["units"] == st.margin), None)
        rows[-1]["spot_checks"] = len(st.spot) if st.done else 0
        rows[-1]["monotone"] = ("no" if st.non_monotone else "yes" if rows[-1]["spot_checks"] else "not checked")
        bound = stability.get("bound")
        for r in vr:
            r["note"] = near_bound_note(r, bound)
        near = [r for r in vr if r["note"]]
        rows[-1]["n_stable_near_bound"] = len(near)
        rows[-1]["margin_near_bound"] = any(r["delay_units"] == st.margin for r in near) if margin is not None \
            else False
    return meta, rows, runs


#: a stable run whose final envelope is above this share of the bound gets a note: it passed, but narrowly
NEAR_BOUND_SHARE = 0.9


def near_bound_note(run: dict, bound: float | None) -> str:
    """The note on a stable verdict within 10 % of its bound ("" for any other run)."""
    envelope = run["metrics"].get("final_envelope")
    if run["verdict"] != "stable" or bound is None or envelope is None or not envelope >= NEAR_BOUND_SHARE * bound:
        return ""
    return (f"stable within 10 % of its bound: final envelope {envelope:.4g} is {100 * envelope / bound:.0f} % of "
            f"bound {bound:g}")


def margin_text(row: dict) -> str:
    """What a variation's search found, in words, with no empty values: the margin and its bracket when there is
    one, else why there is none (below the range, a failed run, or a search that was interrupted)."""
    unit = "" if row["parameter"] else " s"
    lo, hi = row["bracket_lo_s"], row["bracket_hi_s"]
    status = row["status"]
    if status == "found":
        text = f"margin {_num(row['margin_s'], 6)}{unit}, bracket [{_num(lo, 6)}, {_num(hi, 6)}]"
    elif status == "above_range":
        text = f"margin >= {_num(row['margin_s'], 6)}{unit} (stable over the whole range)"
    elif status == "below_range":
        text = f"margin not found: not stable even at the bottom of the range, {_num(hi, 6)}{unit}"
    elif status == "error":
        text = (f"margin not found: search stopped by a failed run at {_num(row['error_delay_s'], 6)}{unit}"
                if row["error_delay_s"] is not None else "margin not found: search stopped by a failed run")
    else:
        st = row["state"]
        total = row["runs"] + row["repetitions"] * st.remaining
        text = (f"margin not found (interrupted after {row['runs']} of about {total} runs; bracket so far "
                f"[{_num(lo, 6)}, {_num(hi, 6)}]{unit})")
    if row["total_latency_s"] is not None:
        text += f", total latency {'>= ' if status == 'above_range' else ''}{_num(row['total_latency_s'], 6)} s"
    return text


def report_write_error(folder: Path, exc: OSError):
    """The one-paragraph error for a report that could not be written (the store is not affected)."""
    from orchestrator.errors import UserError
    from orchestrator.campaign.store import disk_full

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
    files["margins.csv"] = _margins_csv(meta, rows, dims, theory_names)
    files["margins.md"] = _margins_md(meta, rows, dims, theory_names).encode()
    files["runs.csv"] = _runs_csv(meta, rows)
    if _repeated(rows):
        files["fractions.csv"] = fractions_csv(meta, rows, dims)
        if has_deviations(rows):
            files["deviations.csv"] = deviations_csv(meta, rows, dims)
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
            "n_undecided", "n_diverged", "n_error", "n_timeout", "spot_checks", "monotone", "n_stable_near_bound",
            "margin_near_bound"]


#: what a parameter search has no use for: the loop latency belongs to a delay
_LATENCY_COLUMNS = ("algorithm", "lag_s", "return_delay_s", "hold_s", "total_latency_s")


def _repeated(rows) -> bool:
    return any(r["repetitions"] > 1 for r in rows)


def _header(meta, name: str) -> str:
    """A column name; a parameter search's numbers have no unit, so they lose the _s suffix."""
    return name[:-2] if meta.get("search") and name.endswith("_s") else name


def _columns(meta, rows) -> list[str]:
    cols = [c for c in _COLUMNS if not (meta.get("search") and c in _LATENCY_COLUMNS)]
    return cols + (["repetitions", "stable_fraction", "fraction_stable_at_margin"] if _repeated(rows) else [])


def _margins_csv(meta, rows, dims, theory_names) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = _columns(meta, rows)
    w.writerow(["variation", "label"] + dims + [_header(meta, c) for c in cols + ["non_monotone_s"]]
               + ["error_text"] + [_header(meta, f"theory_{t}_s") for t in theory_names])
    for r in rows:
        w.writerow([r["variation"], r["label"]] + [_shown(r["params"].get(k, "")) for k in dims]
                   + [_num(r[c]) for c in cols]
                   + [";".join(_num(x) for x in r["non_monotone_s"]), r["error_text"]]
                   + [_num(r["theory"].get(t)) for t in theory_names])
    return buf.getvalue().encode()


def _runs_csv(meta, rows) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    keys = ["t_end", "fraction_run", "final_envelope", "previous_envelope", "growth_ratio", "peak", "deviation"]
    reps = ["repetition", "seed"] if _repeated(rows) else []
    w.writerow(["variation", "label"] + value_columns(meta) + reps + ["verdict", "status"] + keys
               + ["reason", "note"])
    for r in rows:
        for x in r["run_list"]:
            seed = ([x["repetition"], r["seeds"][x["repetition"]] if x["repetition"] < len(r["seeds"]) else ""]
                    if reps else [])
            w.writerow([r["variation"], r["label"], x["delay_units"], _num(x["delay_s"])] + seed
                       + [x["verdict"], x["status"]]
                       + [_num(x["metrics"].get(k)) for k in keys] + [_clean(x["reason"]), x["note"]])
    return buf.getvalue().encode()


def _searched_text(meta) -> str:
    """The sentence saying what the search varies, over which range, to which tolerance."""
    delay, search = meta.get("delay") or {}, meta.get("search")
    spec = search if search else delay
    if search:
        what = (f"Searched: the largest {search['parameter']} at which the loop is stable; search "
                f"{spec.get('method')} over {spec.get('range')} to {spec.get('tolerance')}")
    else:
        links = ", ".join(f"{l['label']} (x{l['scale']:g}" + (f", the base delay of channel {l['channel']}"
                                                               if l.get("channel") else "") + ")"
                          for l in meta.get("links", []))
        what = (f"Varied delay: {links}; search {spec.get('method')} over {spec.get('range')} s to "
                f"{spec.get('tolerance')} s")
    return (what + (f", {spec.get('points')} values per round" if spec.get("method") == "multisection" else "")
            + (f", {spec.get('spot_check')} spot checks below each margin" if spec.get("spot_check") else "") + ".")


def _margins_md(meta, rows, dims, theory_names) -> str:
    st = meta.get("stability", {})
    name, unit = quantity(meta)
    param = bool(meta.get("search"))
    lines = [f"# Margins in {name}: {meta.get('name', '')}" if param else f"# Delay margins: {meta.get('name', '')}",
             ""]
    if meta.get("thesis"):
        lines += [f"Thesis: {meta['thesis']}", ""]
    if meta.get("description"):
        lines += [str(meta["description"]).strip(), ""]
    if meta.get("implementations"):  # older stores do not say
        lines += ["Implementations: " + "; ".join(f"{c} {what}" for c, what in meta["implementations"].items()),
                  ""]
    lines += [_searched_text(meta),
              f"Stable: the error ({', '.join(st.get('signals', []))}, 2-norm) stays within {st.get('bound')} over "
              f"the final {st.get('window')} s and grows at most {st.get('growth')}x over the window before; "
              f"diverged beyond {st.get('diverge_above')}"
              + (f" or growing {st['growth_stop']['factor']}x per window over {st['growth_stop']['windows']} windows"
                 if st.get("growth_stop") else "")
              + f"; undecided runs count as {st.get('undecided')}."]
    if not param:
        lines.append("Total latency = margin + algorithmic lag of the master around the loop + fixed delays on the "
                     "way back + hold (half the slower step of the link's ends).")
    if _repeated(rows):
        lines.append(repetitions_text(rows))
    lines.append("")
    u = f" [{unit.strip()}]" if unit else ""
    head = (["variation", "status", f"margin{u}", f"bracket{u}"]
            + ([] if param else ["lag [s]", "hold [s]", "total latency [s]"])
            + (["stable at margin"] if _repeated(rows) else [])
            + ["runs (search)", "monotone"] + [f"{t}{u}" for t in theory_names])
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join("---" for _ in head) + "|")
    for r in rows:
        cells = ([r["label"], r["status"], _margin_cell(r), _bracket_cell(r)]
                 + ([] if param else [_num(r["lag_s"], 6), _num(r["hold_s"], 6), _cell(r["total_latency_s"])])
                 + ([_cell(r["fraction_stable_at_margin"], 4)] if _repeated(rows) else [])
                 + [f"{r['runs']} ({r['search_runs']})", _monotone_cell(r)])
        cells += [_cell(r["theory"].get(t)) for t in theory_names]
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    if any(r["margin_near_bound"] for r in rows):
        lines += ["", "(near bound): the run at the margin was stable within 10 % of the stability bound."]
    incomplete = [r for r in rows if r["status"] == "incomplete"]
    if incomplete:
        lines += [""] + [f"- {r['label']}: {margin_text(r)}" for r in incomplete]
    lines += _margin_against_tables(meta, rows, dims)
    notes = [(r, x) for r in rows for x in r["run_list"] if x["note"]]
    if notes:
        lines += ["", "Stable verdicts within 10 % of the bound (they passed narrowly: a longer run or a tighter "
                      "bound may judge them otherwise):", ""]
        lines += [f"- {r['label']}, {name} {_num(x['delay_s'], 6)}{unit}"
                  + (f" (repetition {x['repetition']})" if r["repetitions"] > 1 else "") + f": {x['note']}"
                  for r, x in notes]
    if _repeated(rows):
        lines += fractions_md(rows, name)
        if has_deviations(rows):
            dev = st.get("deviation") or {}
            lines += deviations_md(rows, (name, unit), dev.get("signals") or st.get("signals", []),
                                   dev.get("fraction", 0.5))
    errors = [r for r in rows if r["error_text"]]
    if errors:
        lines += ["", "Runs that failed (recorded as their result):", ""]
        for r in errors:
            lines.append(f"- {r['label']}, {name} {_num(r['error_delay_s'], 6)}{unit}: {r['error_text']}")
    n_timeout = sum(r["n_timeout"] for r in rows)
    if n_timeout:
        lines += ["", f"{n_timeout} run(s) had no result within run_timeout and were killed (verdict timeout in "
                      f"runs.csv; counted like errors, as stability.on_error says)."]
    return "\n".join(lines) + "\n"


def _cell(x: Any, digits: int = 6) -> str:
    """A number in a Markdown table; a missing one says so rather than leaving the cell blank."""
    return "n/a" if x is None else _num(x, digits)


def _margin_cell(r) -> str:
    if r["margin_s"] is None:
        return "not found"
    return (">= " if r["status"] == "above_range" else "") + _num(r["margin_s"], 6) + \
        (" (near bound)" if r["margin_near_bound"] else "")


def _bracket_cell(r) -> str:
    lo, hi = r["bracket_lo_s"], r["bracket_hi_s"]
    if lo is None and hi is None:
        return "n/a"
    if hi is None:
        return f">= {_num(lo, 6)} (top of the range stable)"
    if lo is None:
        return f"< {_num(hi, 6)} (bottom of the range unstable)"
    return f"{_num(lo, 6)} .. {_num(hi, 6)}"


def _monotone_cell(r) -> str:
    if r["non_monotone_s"]:
        return "NO: " + ", ".join(_num(x, 6) for x in r["non_monotone_s"])
    if r["monotone"] == "yes":
        return f"yes ({r['spot_checks']} spot checks)"
    return "not checked (no spot_check)" if r["status"] != "incomplete" else "not checked (incomplete)"


def _margin_against_tables(meta, rows, dims) -> list[str]:
    """For each numeric grid dimension with several values (a loss rate): the margin against it, one row per
    value, the other dimensions as columns."""
    name, unit = quantity(meta)
    u = f" [{unit.strip()}]" if unit else ""
    out = []
    for dim in [d for d in dims if d != "case"]:
        values = sorted({r["params"].get(dim) for r in rows if _is_numeric([r["params"].get(dim)])})
        if len(values) < 2 or len(values) != len({_shown(r["params"].get(dim)) for r in rows}):
            continue
        others = [d for d in dims if d != dim]
        out += ["", f"Margin in {name} against {dim}:", ""]
        head = [dim] + others + ["status", f"margin{u}", f"bracket{u}"] + (["stable at margin"] if _repeated(rows)
                                                                           else [])
        out += ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
        for r in sorted(rows, key=lambda r: (r["params"].get(dim), r["variation"])):
            cells = ([_shown(r["params"].get(dim))] + [_shown(r["params"].get(o)) for o in others]
                     + [r["status"], _margin_cell(r), _bracket_cell(r)]
                     + ([_cell(r["fraction_stable_at_margin"], 4)] if _repeated(rows) else []))
            out.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return out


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
        if _repeated(rows):
            files["fraction_stable.png"] = _png(fraction_plot(plt, meta, rows, quantity(meta)))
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


def _margin_label(meta) -> str:
    if meta.get("search"):
        return f"margin: largest stable {meta['search']['parameter']}"
    channels = sorted({l["channel"] for l in meta.get("links", []) if l.get("channel")})
    if channels:
        return f"delay margin [s] (base delay of channel {', '.join(channels)})"
    return "delay margin [s] (configured link delay)"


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
    ax.set_ylabel(_margin_label(meta))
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
    if meta.get("search"):  # no latency to a parameter
        series = [("co-simulation margin", lambda r: r["margin_s"], {})]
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
    ax.set_xlabel(quantity(meta)[0] if meta.get("search") else "delay [s]")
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
    name, unit = quantity(meta)
    ax.set_xlabel("configured delay [s]" if not meta.get("search") else name)
    ax.set_ylabel("largest deviation over the final part of the run")
    ax.set_title(f"{meta.get('name', '')}: deviation against delay (cf. Figure 5.6)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    return fig
