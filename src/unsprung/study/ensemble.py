"""Seed ensembles: KPIs over road realisations, ratios to passive with 95 % intervals.

A road's random layer is one realisation of its PSD; another seed is another road with the
same statistics. With several seeds every controller drives the same realisations as the
passive car (paired), so the ratio controller / passive is formed per seed and its
interval holds the seed-to-seed spread of that difference, not the roads' spread in
level. The interval is Student's t over seeds: mean ± t(0.975, n−1)·s/√n.

A thesis finding (a controller better or worse than passive in a KPI) is then
*reproduced* when the interval lies on the thesis's side of 1, *contradicted* when it lies
on the other side, and *undecided* when it includes 1. With one seed the interval is the
single ratio, so the verdict is its side of 1, as before ensembles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from unsprung.metrics.doubt import assess

REPRODUCED, CONTRADICTED, UNDECIDED = "reproduced", "contradicted", "undecided"


@dataclass(frozen=True)
class Interval:
    """Mean and 95 % interval of a quantity over ``n`` seeds."""

    mean: float
    low: float
    high: float
    n: int


def interval(values) -> Interval:
    """The mean and Student-t 95 % interval of ``values`` (finite ones)."""
    from scipy.stats import t

    x = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    if x.size == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    mean = float(x.mean())
    if x.size == 1:
        return Interval(mean, mean, mean, 1)
    half = float(t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return Interval(mean, mean - half, mean + half, int(x.size))


def verdict(thesis_better: bool, ratio: Interval) -> str:
    """Reproduced, contradicted or undecided (see the module docstring)."""
    if not math.isfinite(ratio.mean):
        return UNDECIDED
    if ratio.high < 1.0:
        return REPRODUCED if thesis_better else CONTRADICTED
    if ratio.low > 1.0:
        return CONTRADICTED if thesis_better else REPRODUCED
    return UNDECIDED


def run_ok(row: dict | None) -> bool:
    """Whether a run's row is there and its run ended well."""
    return row is not None and row.get("status") == "ok"


def paired_ratios(rows: list[dict], keys, reference: str = "passive") -> dict:
    """``{(road, speed, controller): {key: Interval}}`` of controller / ``reference`` ratios,
    paired by seed; a seed where either run failed is left out."""
    ref = {
        (r["road"], r["speed_kmh"], r.get("seed")): r
        for r in rows
        if r["controller"] == reference and run_ok(r)
    }
    per: dict[tuple, dict[str, list]] = {}
    for r in rows:
        base = ref.get((r["road"], r["speed_kmh"], r.get("seed")))
        if base is None or not run_ok(r):
            continue
        bucket = per.setdefault((r["road"], r["speed_kmh"], r["controller"]), {})
        for k in keys:
            bucket.setdefault(k, []).append(r[k] / base[k] if base[k] else math.nan)
    return {group: {k: interval(v) for k, v in d.items()} for group, d in per.items()}


def seed_means(rows: list[dict], keys) -> list[dict]:
    """One row per (road, speed, controller): every key's mean over the seeds that ran.

    The row is ``ok`` when every seed ran; otherwise it carries the first failure's error
    (and the means of the seeds that ran). ``n_seeds`` counts the seeds that ran.
    """
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["road"], r["speed_kmh"], r["controller"]), []).append(r)
    out = []
    for members in groups.values():
        ok = [r for r in members if run_ok(r)]
        row = dict(members[0])
        for k in keys:
            values = [r[k] for r in ok if isinstance(r.get(k), int | float)]
            if len(values) == 1:
                row[k] = values[0]  # one seed: the run's own value (and type)
            else:
                row[k] = float(np.mean(values)) if values else math.nan
        failed = [r for r in members if not run_ok(r)]
        if failed:
            row["status"], row["error"] = failed[0]["status"], failed[0]["error"]
        row["n_seeds"] = len(ok)
        if "doubt" in row:  # the mean's own doubt, not the first seed's
            d = assess(row)
            row["doubt"], row["doubt_reasons"] = d.level, d.reasons_text
        out.append(row)
    return out
