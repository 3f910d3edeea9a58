"""The Monte-Carlo part of a campaign report (``repetitions:``): per variation and tested value, how many of its
repetitions were stable: ``report/fractions.csv``, a section of ``margins.md`` and ``fraction_stable.png``.

A run counts as stable here exactly as it does for the search (stable, or undecided under ``undecided: stable``);
a value counts as stable when at least ``stable_fraction`` of its repetitions are, and the margin is the largest
value the search found stable in that sense (README.md, "Delay-margin campaigns").
"""
from __future__ import annotations

import csv
import io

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
