"""``unsprung compare``: every road × speed × controller, with tables, figures and recordings."""

from __future__ import annotations

import argparse
from pathlib import Path

from unsprung.commands.arguments import (
    add_jobs_option,
    add_output_options,
    add_sensing_options,
    add_tyre_option,
    add_vehicle_option,
    seed_count,
    sim_config,
    speed_kmh,
)


def register(sub: argparse._SubParsersAction) -> None:
    from unsprung.study.thesis import DEFAULT_CONTROLLERS, DEFAULT_ROADS, DEFAULT_SPEEDS

    p = sub.add_parser(
        "compare",
        help="the full comparison: roads × speeds × controllers (the thesis's chapter 6)",
        description="Run every road at every speed with every controller, batched per road and "
        "speed, and write kpis.csv, results.json, summary.md (beside thesis Tables 6.1-6.8), "
        "fig_<road>_<speed>.png and runs/<road>_<speed>_<controller>.rrd.",
    )
    p.add_argument("--roads", nargs="+", default=list(DEFAULT_ROADS), metavar="ROAD")
    p.add_argument(
        "--speeds", nargs="+", type=speed_kmh, default=list(DEFAULT_SPEEDS), metavar="KMH"
    )
    p.add_argument("--controllers", nargs="+", default=list(DEFAULT_CONTROLLERS), metavar="NAME")
    add_vehicle_option(p)
    add_tyre_option(p)
    add_sensing_options(p)
    p.add_argument(
        "--seeds",
        type=seed_count,
        metavar="N",
        help="run each road with N random-layer seeds (its file's seed, +1, …), every controller"
        " on the same ones; ratios to passive as mean and 95 %% interval (default: the file's"
        " seed only; recordings of the first seed)",
    )
    p.add_argument(
        "--calibration",
        choices=("thesis", "joint"),
        help="the roads' and car's unknowns set to match the thesis's passive rows: thesis,"
        " each unknown's best level one at a time (docs/study-thesis-gap.md, the lower E"
        " when run); joint, the unknowns fitted together (docs/study-calibration.md)",
    )
    add_output_options(p)
    add_jobs_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys

    from unsprung.study.compare import CompareSettings, run_compare

    settings = CompareSettings(
        config=sim_config(args),
        roads=args.roads,
        speeds=args.speeds,
        controllers=args.controllers,
        vehicle=args.vehicle,
        out=Path(args.out),
        rrd=not args.no_rrd,
        jobs=args.jobs,
        seeds=args.seeds,
        calibration=args.calibration,
    )
    result = run_compare(settings, progress=sys.stderr)
    failed = [r for r in result.rows if r["status"] != "ok"]
    print(
        f"{len(result.rows)} runs ({len(failed)} failed) in {result.wall_time_s:.1f} s,"
        f" {result.sim_steps / result.wall_time_s:.0f} sim-steps/s; wrote {result.out}/summary.md"
    )
    for r in failed:
        print(f"  failed: {r['road']} {r['speed_kmh']:g} km/h {r['controller']}: {r['error']}")
    return 1 if failed else 0
