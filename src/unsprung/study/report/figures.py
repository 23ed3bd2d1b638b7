"""The comparison's figures: per road and speed, and one overview of every case.

- ``fig_<road>_<speed>.png``: each controller's KPIs relative to passive (bars) with the
  thesis's (black marks), like thesis Figs. 6.1–6.8, and below them the absolute values
  with units, ours against the thesis's;
- ``fig_overview.png``: a heat map of the KPI ratios to passive, scenarios × controllers,
  for each KPI, ours beside the thesis's.

All at 150 dpi, written atomically; with seeds, of the means over seeds.
"""

from __future__ import annotations

import functools
import gc
import math
from pathlib import Path

import numpy as np

from unsprung.fileio import write_bytes
from unsprung.metrics.doubt import ratio_doubt, worst
from unsprung.study.columns import doubt_of
from unsprung.study.ensemble import run_ok
from unsprung.study.report.style import PASSIVE_COLOUR, law_colour, png_bytes, pyplot
from unsprung.study.report.summary import (
    FINDING_KEYS,
    LABELS,
    NAMES,
    by_case,
    display_name,
)
from unsprung.study.thesis import COLUMNS, CONTROLLER_ROW, full_car_table

DPI = 150


def _collected(draw):
    """``draw`` (a figure function), then a collection of the figure it drew.

    A closed figure is a web of reference cycles that only the cycle collector frees, and
    it may not run for a long while: a worker drawing its signal figures held 60 MB more at
    its peak (measured). Collected once the function has returned: its frame held the
    figure and its axes until then.
    """

    @functools.wraps(draw)
    def drawn(*args, **kwargs):
        try:
            return draw(*args, **kwargs)
        finally:
            # twice: after one pass the figure is still there, after two it is gone
            # (measured; tests/test_report.py)
            gc.collect()
            gc.collect()

    return drawn


def _png(fig) -> bytes:
    # no bbox_inches="tight": it would draw each figure twice to find its bounds. The
    # per-case figures have fixed margins (their layout is the same for every case), the
    # overview lays itself out (constrained layout, one more draw)
    return png_bytes(fig, DPI)


@_collected
def figure_png(road: str, speed: float, group: dict[str, dict]) -> bytes | None:
    """Ratios to passive and absolute values of one road and speed (None without passive)."""
    passive = group.get("passive")
    if not run_ok(passive):
        return None
    controllers = [c for c in group if c != "passive" and run_ok(group[c])]
    if not controllers:  # nothing to show relative to passive
        return None
    plt = pyplot()
    thesis = full_car_table(road, speed)
    # fixed margins, from the longest name: room for the legend on the right and the bottom
    # row's turned names (a constrained layout drew the figure once more: a third of its
    # time, measured)
    longest = max(len(display_name(c)) for c in ["passive", *controllers])
    fig = plt.figure(figsize=(11, 7.5))
    grid = fig.add_gridspec(
        2, 4, height_ratios=[1.2, 1], left=0.06, right=0.945 - 0.0068 * (longest + 2),
        top=0.955, bottom=0.035 + 0.0075 * longest, hspace=0.3, wspace=0.34,
    )  # fmt: skip
    ax = fig.add_subplot(grid[0, :])
    width = 0.8 / len(controllers)
    x = np.arange(len(FINDING_KEYS))
    for i, c in enumerate(controllers):
        pos = x - 0.4 + width * (i + 0.5)
        mark = ratio_doubt(group[c], passive).mark  # a ratio inherits passive's doubt
        mark = f" {mark}" if mark else ""
        ax.bar(pos, [group[c][k] / passive[k] for k in FINDING_KEYS], width,
               label=display_name(c) + mark, color=law_colour(i))  # fmt: skip
        label = CONTROLLER_ROW.get(c)
        if thesis and label:
            t = thesis[1]
            ref = [
                t[label][COLUMNS.index(k)] / t["Nominal"][COLUMNS.index(k)] for k in FINDING_KEYS
            ]
            first = not any(ln.get_label() == "thesis" for ln in ax.lines)
            ax.plot(pos, ref, "k_", markersize=14, mew=2, label="thesis" if first else None)
    ax.axhline(1.0, color="0.3", ls="--", lw=0.8)
    ax.set_xticks(x, [f"{NAMES[k]} / passive" for k in FINDING_KEYS])
    ax.set_ylabel("ratio to passive (–)")
    title = f"{road}, {speed:g} km/h" + (f" (thesis Fig./Table {thesis[0]})" if thesis else "")
    doubt = worst(*(doubt_of(r) for r in group.values() if run_ok(r)))
    ax.set_title(title + (f"; {doubt.mark} {doubt.level} doubt" if doubt.mark else ""))
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.grid(axis="y", alpha=0.3)
    names = ["passive", *controllers]
    for j, k in enumerate(FINDING_KEYS):
        sub = fig.add_subplot(grid[1, j])
        values = [group[c][k] for c in names]
        sub.bar(
            range(len(names)),
            values,
            color=["0.6"] + [law_colour(i) for i in range(len(controllers))],
        )
        if thesis:
            ref = [
                thesis[1][CONTROLLER_ROW[c]][COLUMNS.index(k)] if c in CONTROLLER_ROW else math.nan
                for c in names
            ]
            sub.plot(range(len(names)), ref, "k_", markersize=10, mew=2)
        sub.set_xticks(range(len(names)), [display_name(c) for c in names], rotation=60, fontsize=7)
        sub.set_title(LABELS[k], fontsize=9)
        sub.grid(axis="y", alpha=0.3)
    return _png(fig)


@_collected
def overview_png(groups: dict) -> bytes | None:
    """Heat map: KPI ratios to passive, scenarios × controllers, ours beside the thesis's."""
    scenarios = [s for s, g in groups.items() if run_ok(g.get("passive"))]
    controllers = list(dict.fromkeys(c for s in scenarios for c in groups[s] if c != "passive"))
    if not scenarios or not controllers:
        return None
    plt = pyplot()
    size = (4 + 4.4 * len(controllers), 3 + 0.9 * len(scenarios))
    fig, axes = plt.subplots(2, 4, figsize=size, squeeze=False, layout="constrained")
    norm = _norm()
    image = None
    for j, k in enumerate(FINDING_KEYS):
        ours = np.full((len(scenarios), len(controllers)), np.nan)
        theirs = np.full_like(ours, np.nan)
        for a, s in enumerate(scenarios):
            g = groups[s]
            t = full_car_table(*s)
            for b, c in enumerate(controllers):
                if run_ok(g.get(c)):
                    ours[a, b] = g[c][k] / g["passive"][k]
                if t and c in CONTROLLER_ROW:
                    i = COLUMNS.index(k)
                    theirs[a, b] = t[1][CONTROLLER_ROW[c]][i] / t[1]["Nominal"][i]
        for row, (data, who) in enumerate(((ours, "ours"), (theirs, "thesis"))):
            ax = axes[row, j]
            image = ax.imshow(data, cmap="RdBu_r", norm=norm, aspect="auto")
            for (a, b), v in np.ndenumerate(data):
                if math.isfinite(v):
                    ax.text(b, a, f"{v:.2f}", ha="center", va="center", fontsize=7)
            ax.set_title(f"{NAMES[k]} / passive, {who}", fontsize=9)
            ax.set_xticks(
                range(len(controllers)),
                [display_name(c) for c in controllers],
                rotation=60,
                fontsize=7,
            )
            ticks = [f"{r.removeprefix('gerotek_')} {v:g}" for r, v in scenarios]
            ax.set_yticks(range(len(scenarios)), ticks if j == 0 else [], fontsize=7)
    bar = fig.colorbar(image, ax=axes, shrink=0.6, label="ratio to passive (–): blue better")
    ticks = [0.5, 0.7, 1.0, 1.4, 2.0]
    bar.set_ticks(ticks, labels=[f"{t:g}" for t in ticks])
    bar.minorticks_off()
    fig.suptitle("Every case: each controller's KPIs relative to the passive car")
    return _png(fig)


def _norm():
    from matplotlib.colors import LogNorm

    return LogNorm(vmin=0.5, vmax=2.0)


@_collected
def signals_png(road: str, speed: float, signals: dict) -> bytes | None:
    """Time histories and spectra of one road and speed, every controller (first seed).

    Top: the Wv-weighted CoG acceleration over the scored section, and the body's pitch and
    roll rates. Bottom: the PSDs of the CoG and of the unsprung acceleration, with the Wv
    weighting's magnitude on the right axis of the first.
    """
    from unsprung.metrics.weighting import get_weighting

    shown = {c: s for c, s in signals.items() if s is not None}
    if not shown:
        return None
    plt = pyplot()
    # fixed margins, as figure_png's (a constrained layout drew it once more); the legend
    # goes below the panels
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    fig.subplots_adjust(left=0.065, right=0.955, top=0.92, bottom=0.13, hspace=0.36, wspace=0.3)
    for i, (c, s) in enumerate(shown.items()):
        colour = (
            PASSIVE_COLOUR if c == "passive" else law_colour(i - 1 if "passive" in shown else i)
        )
        name = display_name(c)
        axes[0, 0].plot(s["t"], s["a_wv"], color=colour, lw=0.7, label=name)
        axes[0, 1].plot(s["t"], s["pitch_rate"], color=colour, lw=0.7, label=f"{name} pitch")
        axes[0, 1].plot(s["t"], s["roll_rate"], color=colour, lw=0.7, ls=":", label=f"{name} roll")
        axes[1, 0].semilogy(s["f"], s["psd_body"], color=colour, lw=0.9, label=name)
        axes[1, 1].semilogy(s["f"], s["psd_hub"], color=colour, lw=0.9, label=name)
    f = next(iter(shown.values()))["f"]
    twin = axes[1, 0].twinx()
    twin.plot(f, get_weighting("wv").magnitude(np.maximum(f, 1e-3)), "k--", lw=0.8)
    twin.set_ylabel("|Wv| (–), dashed")
    titles = [
        ("Wv-weighted CoG acceleration", "time in the scored section (s)", "a_wv (m/s²)"),
        ("body pitch (solid) and roll (dotted) rate", "time in the scored section (s)",
         "rate (deg/s)"),
        ("PSD of the CoG acceleration", "frequency (Hz)", "PSD ((m/s²)²/Hz)"),
        ("PSD of the unsprung acceleration (mean of the corners)", "frequency (Hz)",
         "PSD ((m/s²)²/Hz)"),
    ]  # fmt: skip
    for ax, (title, xlabel, ylabel) in zip(axes.flat, titles, strict=True):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    # one legend for the four panels, outside them: nine laws do not fit inside one
    handles, labels = axes[1, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(shown), 9), fontsize=8)
    fig.suptitle(f"{road}, {speed:g} km/h: time histories and spectra (first road seed)")
    return _png(fig)


def write_figures(
    means: list[dict], out: Path, only: set | None = None, overview: bool = True
) -> None:
    """Write ``fig_<road>_<speed>.png`` for every road and speed with a passive run and
    (with ``overview``) ``fig_overview.png``; ``only`` limits the per-case figures to those
    ``(road, speed)``. (Each case's ``fig_<road>_<speed>_signals.png``, of
    :func:`signals_png`, is drawn where its runs are.)"""
    groups = by_case(means)
    for (road, speed), group in groups.items():
        if only is not None and (road, speed) not in only:
            continue
        png = figure_png(road, speed, group)
        if png is not None:
            write_bytes(out / f"fig_{road}_{speed:g}.png", png)
    png = overview_png(groups) if overview else None
    if png is not None:
        write_bytes(out / "fig_overview.png", png)
