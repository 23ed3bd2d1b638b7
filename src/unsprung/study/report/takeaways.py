"""The comparison's takeaways: a few sentences, each generated from the results it states.

What each law does against passive to comfort (VDV_v) and road holding (σ_Fz) as a range
over the scenarios, with the count of scenarios where it is lower (with seeds: where the 95 %
interval of the paired ratio lies below 1) and its peak force; which model is most
comfortable where; how many thesis findings are reproduced and the one furthest from the
thesis; how many runs carry a major doubt. Percentages are whole: one road realisation
does not support more, and with seeds the intervals are in the tables.
"""

from __future__ import annotations

import math
from collections import Counter

from unsprung.metrics.doubt import checks_named
from unsprung.study.columns import ROW_KEYS, doubt_of
from unsprung.study.ensemble import CONTRADICTED, REPRODUCED, paired_ratios, run_ok, seed_means

#: The KPIs a law's sentence ranges over, and how the sentence names them.
SENTENCE_KPIS = (("vdv_v", "VDV_v"), ("sigma_fz", "σ_Fz"))
NAMES = {"a_peak": "a_peak", "vdv_v": "VDV_v", "vdv_ms": "VDV_ms", "sigma_fz": "σ_Fz"}


def _percent(ratio: float) -> str:
    """A ratio as a signed whole percentage change, with a typographic minus."""
    p = round(100 * (ratio - 1.0))
    return f"{'+' if p > 0 else '−' if p < 0 else '±'}{abs(p)} %"


def _span(ratios: list[float]) -> str:
    low, high = _percent(min(ratios)), _percent(max(ratios))
    return low if low == high else f"{low} to {high}"


def law_sentence(law: str, name: str, intervals: dict, e_c: list[float]) -> str:
    """One law against passive: ``intervals`` maps each KPI to its per-scenario Intervals."""
    parts = []
    for key, label in SENTENCE_KPIS:
        ivs = [iv for iv in intervals.get(key, []) if math.isfinite(iv.mean)]
        if not ivs:
            continue
        n = len(ivs)
        if max(iv.n for iv in ivs) > 1:  # seeds: lower where the whole interval is
            lower = sum(iv.high < 1.0 for iv in ivs)
            higher = sum(iv.low > 1.0 for iv in ivs)
            count = f"lower on {lower}, higher on {higher} of {n} scenarios at 95 %"
        else:
            count = f"lower on {sum(iv.mean < 1.0 for iv in ivs)} of {n} scenarios"
        parts.append(f"{label} {_span([iv.mean for iv in ivs])} ({count})")
    if not parts:
        return ""
    text = f"{name} against passive: " + ", ".join(parts)
    force = [f for f in e_c if math.isfinite(f)]
    if force:
        low, high = round(min(force), -1), round(max(force), -1)
        text += f"; its peak force e_c {low:.0f} N" + (f" to {high:.0f} N" if high != low else "")
    return text + "."


def takeaways(rows: list, found: list[dict], display=lambda c: c) -> list[str]:
    """The sentences (see the module docstring) of a comparison's ``rows`` (every seed) and
    its thesis ``found``-ings (:func:`unsprung.study.report.summary.findings`, each with its
    road, speed and ``doubtful``); ``display`` names a law."""
    ratios = paired_ratios(rows, [k for k, _ in SENTENCE_KPIS])
    means = [r for r in seed_means(rows, ROW_KEYS) if run_ok(r)]
    laws = [c for c in dict.fromkeys(r["controller"] for r in means) if c != "passive"]
    out = []
    for law in laws:
        cases = [key for key in ratios if key[2] == law]
        intervals = {k: [ratios[c][k] for c in cases] for k, _ in SENTENCE_KPIS}
        e_c = [r["e_c"] for r in means if r["controller"] == law]
        sentence = law_sentence(law, display(law), intervals, e_c)
        if sentence:
            out.append(sentence)
    out += _passive_gap(means)
    out += _most_comfortable(means, display)
    out += _thesis(found, display)
    out += _doubt(means)
    return out


def _passive_gap(means: list[dict]) -> list[str]:
    """Our passive car over the thesis's (Tables 6.1–6.8): per KPI the geometric mean and
    the range of ours ÷ thesis over the scenarios it tabulates."""
    from unsprung.study.thesis import COLUMNS, full_car_table

    ratios: dict[str, list[float]] = {k: [] for k in NAMES}
    for r in means:
        table = full_car_table(r["road"], r["speed_kmh"]) if r["controller"] == "passive" else None
        if not table:
            continue
        for k in NAMES:
            theirs = table[1]["Nominal"][COLUMNS.index(k)]
            if isinstance(r.get(k), float) and math.isfinite(r[k]) and theirs:
                ratios[k].append(r[k] / theirs)
    if not any(ratios.values()):
        return []
    parts = []
    for k, values in ratios.items():
        if values:
            mean = math.exp(sum(map(math.log, values)) / len(values))
            parts.append(f"{NAMES[k]} {mean:.2f} ({min(values):.2f}–{max(values):.2f})")
    n = max(len(v) for v in ratios.values())
    return [
        f"The passive car against the thesis's (ours ÷ thesis, geometric mean and range over"
        f" {n} scenarios): " + ", ".join(parts) + "."
    ]


def _most_comfortable(means: list[dict], display) -> list[str]:
    best: dict[tuple, dict] = {}
    for r in means:
        case = (r["road"], r["speed_kmh"])
        if case not in best or r["vdv_v"] < best[case]["vdv_v"]:
            best[case] = r
    if not best or len({r["controller"] for r in means}) < 2:
        return []
    tally = Counter(r["controller"] for r in best.values()).most_common()
    n = len(best)
    listed = ", ".join(f"{display(c)} on {k}" for c, k in tally)
    return [f"Lowest VDV_v of the {n} scenarios: {listed}."]


def _thesis(found: list[dict], display) -> list[str]:
    if not found:
        return []
    sound = [f for f in found if not f.get("doubtful")]
    agree = sum(f["verdict"] == REPRODUCED for f in sound)
    out = [
        f"Of the thesis's better/worse-than-passive findings, {agree} of {len(sound)} are"
        f" reproduced on runs without a major doubt"
        f" ({sum(f['verdict'] == REPRODUCED for f in found)} of {len(found)} on all runs)."
    ]
    groups: dict[tuple, list[dict]] = {}
    for f in found:
        groups.setdefault((f["controller"], f["kpi"]), []).append(f)
    worst = max(groups.items(), key=lambda kv: sum(f["verdict"] == CONTRADICTED for f in kv[1]))
    (law, kpi), fs = worst
    against = sum(f["verdict"] == CONTRADICTED for f in fs)
    if against:
        ours = sum(f["ours_better"] for f in fs)
        theirs = sum(f["thesis_better"] for f in fs)
        out.append(
            f"Furthest from the thesis: {display(law)}'s {NAMES[kpi]}, lower than passive on"
            f" {ours} of {len(fs)} scenarios here and on {theirs} of {len(fs)} in the thesis"
            f" ({against} findings contradicted)."
        )
    return out


def _doubt(means: list[dict]) -> list[str]:
    major = [r for r in means if doubt_of(r).major]
    what = "runs" if all(r.get("n_seeds", 1) == 1 for r in means) else "seed-mean results"
    if not major:
        return [f"None of the {len(means)} {what} carries a major doubt."]
    speeds = sorted({r["speed_kmh"] for r in major})
    where = (
        f"all at {speeds[0]:g} km/h"
        if len(speeds) == 1
        else "at " + ", ".join(f"{s:g}" for s in speeds) + " km/h"
    )
    checks = checks_named(reason for r in major for reason in doubt_of(r).reasons)
    return [
        f"{len(major)} of {len(means)} {what} {'carries' if len(major) == 1 else 'carry'} a"
        f" major doubt ({where}; {', '.join(checks)}): their thesis findings are counted apart."
    ]
