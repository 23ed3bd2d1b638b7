"""The largest KPI differences between two runs of one study (two ``results.json`` files).

For raising a dependency's bound: run ``unsprung compare --no-rrd --out A`` on the old
version and ``--out B`` on the new one, then

    python scripts/kpi_diff.py A/results.json B/results.json [--tolerance 1e-3]

prints each KPI's largest relative difference ``|a − b| / max(|a|, |b|)`` over the runs (with
the run it is in) and both files' software versions, and exits 1 if one exceeds the tolerance.
``--side-by-side KEY …`` prints instead a Markdown table of those KPIs of every run in both
(``--controller`` to keep one law's runs), with each run's doubt flags, for a change that is
meant to move them:

    python scripts/kpi_diff.py A/results.json B/results.json --side-by-side a_peak vdv_v
        sigma_fz --controller passive
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from unsprung.car.vehicle import CORNERS
from unsprung.study.columns import IDENTITY, difference_table, doubt_of, largest_differences


def _rows(path: Path) -> tuple[list[dict], dict]:
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise SystemExit(f"kpi_diff: error: {path}: {exc}") from None
    # results.json keeps NaN as null
    rows = [{k: (math.nan if v is None else v) for k, v in r.items()} for r in doc["rows"]]
    return rows, doc.get("versions", {})


def side_by_side(rows_a, rows_b, keys, controller=None) -> str:
    """A Markdown table: per run, each key before → after, the lift-off share of the wheel
    most in the air, and the doubt (none / minor / major) before → after."""
    b = {tuple(r[k] for k in IDENTITY): r for r in rows_b}
    head = ["run", *keys, "lift-off (max wheel)", "doubt"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows_a:
        if controller and r["controller"] != controller:
            continue
        s = b.get(tuple(r[k] for k in IDENTITY))
        if s is None:
            continue

        def lift(row):
            return max(row.get(f"liftoff_{c}", 0.0) for c in CORNERS)

        cells = [f"{r['road'].removeprefix('gerotek_')} {r['speed_kmh']:g} {r['controller']}"]
        cells += [f"{r[k]:.4g} → {s[k]:.4g}" for k in keys]
        cells.append(f"{100 * lift(r):.1f} → {100 * lift(s):.1f} %")
        cells.append(f"{doubt_of(r).level} → {doubt_of(s).level}")
        lines.append("| " + " | ".join(cells) + " |")
    flagged = [sum(doubt_of(r).major for r in rows) for rows in (rows_a, rows_b)]
    lines.append(
        f"\nMajor doubt: {flagged[0]} of {len(rows_a)} runs → {flagged[1]} of {len(rows_b)}"
    )
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path, help="results.json of the reference")
    ap.add_argument("b", type=Path, help="results.json to compare with it")
    ap.add_argument("--tolerance", type=float, default=1e-3)
    ap.add_argument("--side-by-side", nargs="+", metavar="KEY", help="KPIs to tabulate")
    ap.add_argument("--controller", help="with --side-by-side: only this law's runs")
    args = ap.parse_args(argv)
    (rows_a, ver_a), (rows_b, ver_b) = _rows(args.a), _rows(args.b)
    for name in sorted(ver_a.keys() | ver_b.keys()):
        if ver_a.get(name) != ver_b.get(name):
            print(f"{name}: {ver_a.get(name)} → {ver_b.get(name)}")
    if args.side_by_side:
        print(side_by_side(rows_a, rows_b, args.side_by_side, args.controller))
        return 0
    try:
        worst = largest_differences(rows_a, rows_b)
    except ValueError as exc:
        raise SystemExit(f"kpi_diff: error: {exc}") from None
    print(difference_table(worst))
    largest = max(v[0] for v in worst.values())
    over = largest > args.tolerance
    print(f"\n{'FAIL' if over else 'ok'}: largest {largest:.2e}, tolerance {args.tolerance:g}")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
