"""The Monte-Carlo part of a campaign report (``repetitions:``): per variation and tested value, how many of its
repetitions were stable: ``report/fractions.csv``, a section of ``margins.md`` and ``fraction_stable.png``.

A run counts as stable here exactly as it does for the search (stable, or undecided under ``undecided: stable``);
a value counts as stable when at least ``stable_fraction`` of its repetitions are, and the margin is the largest
value the search found stable in that sense (README.md, "Delay-margin campaigns").

With ``stability.deviation`` the spread of the runs goes with it: per value, quantiles of each run's deviation
(the largest deviation over the final part of the run) over its repetitions, in ``report/deviations.csv`` and a
table of ``margins.md``; a run that diverged or failed before the final part has no deviation and is counted
apart (its loss is already in the fraction stable).
"""
from __future__ import annotations

import csv
import io
import math

from orchestrator.campaign.report_cells import _num, _shown, value_columns


def repetitions_text(rows) -> str:
    r = max(rows, key=lambda r: r["repetitions"])
    seeds = r["seeds"]
    seed_text = f"seeds {seeds[0]} .. {seeds[-1]}" if seeds else "one seed per repetition"
    return (f"Each value runs {r['repetitions']} times ({seed_text}: the scenario's seed + the repetition, the "
            f"same at every value and variation); a value counts as stable when at least "
            f"{r['stable_fraction']:g} of its runs are, and the margin is the largest value stable in that sense.")


def fractions_csv(meta, rows, dims) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["variation", "label"] + dims + value_columns(meta) + ["runs", "n_stable", "fraction_stable",
                                                                   "counts_as"])
    for r in rows:
        for f in r["fractions"]:
            w.writerow([r["variation"], r["label"]] + [_shown(r["params"].get(k, "")) for k in dims]
                       + [f["units"], _num(f["value"]), f["runs"], f["stable"], _num(f["fraction"]),
                          f["counts_as"]])
    return buf.getvalue().encode()


def fractions_md(rows, name: str) -> list[str]:
    lines = ["", f"Fraction of stable repetitions per {name} tried (stable runs / runs; what the search counted "
                 f"the value as):", ""]
    for r in rows:
        cells = [f"{_num(f['value'], 6)}: {f['stable']}/{f['runs']} ({f['counts_as']})" for f in r["fractions"]]
        lines.append(f"- {r['label']}: " + ("; ".join(cells) if cells else "no runs"))
    return lines


def fraction_plot(plt, meta, rows, what: tuple[str, str]):
    name, unit = what
    fig, ax = plt.subplots(figsize=(7, 4.4 + 0.1 * len(rows)))
    for r in rows:
        pts = [(f["value"], f["fraction"]) for f in r["fractions"]]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", markersize=4, lw=1, label=r["label"])
    required = max(r["stable_fraction"] for r in rows)
    ax.axhline(required, color="0.4", ls="--", lw=0.8, label=f"required fraction {required:g}")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel(f"{name}{f' [{unit.strip()}]' if unit else ''}")
    ax.set_ylabel("fraction of stable repetitions")
    ax.set_title(f"{meta.get('name', '')}: fraction of stable runs")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    return fig


#: the quantiles of the deviation over a value's repetitions (0.5: the median; 1: the largest)
DEVIATION_QUANTILES = (0.5, 0.9, 0.99, 1.0)


def has_deviations(rows) -> bool:
    return any(x["metrics"].get("deviation") is not None for r in rows for x in r["run_list"])


def _quantile(ordered: list[float], q: float) -> float:
    """The q-quantile of sorted values, linear between order statistics (numpy's default), exactly the largest
    for q = 1."""
    pos = q * (len(ordered) - 1)
    i = math.floor(pos)
    if i + 1 >= len(ordered):
        return ordered[-1]
    return ordered[i] + (ordered[i + 1] - ordered[i]) * (pos - i)


def deviation_rows(rows) -> list[dict]:
    """Per variation and value tried: runs, stable ones, runs with a deviation, and its quantiles."""
    out = []
    for r in rows:
        by_value: dict[int, list[dict]] = {}
        for x in r["run_list"]:
            by_value.setdefault(x["delay_units"], []).append(x)
        fractions = {f["units"]: f for f in r["fractions"]}
        for units, runs in sorted(by_value.items()):
            devs = sorted(x["metrics"]["deviation"] for x in runs if x["metrics"].get("deviation") is not None
                          and math.isfinite(x["metrics"]["deviation"]))
            f = fractions.get(units, {})
            out.append({"variation": r["variation"], "label": r["label"], "params": r["params"], "units": units,
                        "value": f.get("value", runs[0]["delay_s"]), "runs": len(runs),
                        "stable": f.get("stable", 0), "fraction": f.get("fraction"), "with_deviation": len(devs),
                        "quantiles": [_quantile(devs, q) if devs else None for q in DEVIATION_QUANTILES]})
    return out


def _quantile_name(q: float) -> str:
    return "max" if q == 1.0 else "median" if q == 0.5 else f"q{round(q * 100):d}"


def deviations_csv(meta, rows, dims) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["variation", "label"] + dims + value_columns(meta) + ["runs", "n_stable", "fraction_stable",
                                                                   "n_with_deviation"]
               + [f"deviation_{_quantile_name(q)}" for q in DEVIATION_QUANTILES])
    for d in deviation_rows(rows):
        w.writerow([d["variation"], d["label"]] + [_shown(d["params"].get(k, "")) for k in dims]
                   + [d["units"], _num(d["value"]), d["runs"], d["stable"], _num(d["fraction"]),
                      d["with_deviation"]] + [_num(x) for x in d["quantiles"]])
    return buf.getvalue().encode()


def deviations_md(rows, what: tuple[str, str], signals: list[str], fraction: float) -> list[str]:
    name, unit = what
    u = f" [{unit.strip()}]" if unit else ""
    heads = ["median", "90 %", "99 %", "largest"]
    lines = ["", f"Deviation over the repetitions: per {name}, the share of stable runs and quantiles over the runs "
                 f"of each run's largest deviation ({', '.join(signals)}, 2-norm) over its final "
                 f"{fraction:.3g} of the run (runs that ended before it have none):", ""]
    several = len(rows) > 1
    head = (["variation"] if several else []) + [f"{name}{u}", "runs", "fraction stable", "with deviation"] + heads
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join("---" for _ in head) + "|")
    for d in deviation_rows(rows):
        cells = ([d["label"]] if several else []) + [
            _num(d["value"], 6), str(d["runs"]), f"{_num(d['fraction'], 4)}", str(d["with_deviation"])] + [
            "-" if x is None else f"{x:.4g}" for x in d["quantiles"]]
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return lines
