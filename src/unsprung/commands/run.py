"""``unsprung run``: one full-car run, printing its KPIs."""

from __future__ import annotations

import argparse
import json
import sys

from unsprung.commands.arguments import (
    add_sensing_options,
    add_tyre_option,
    add_vehicle_option,
    sim_config,
    speed_kmh,
    timestep_s,
)


def register(sub: argparse._SubParsersAction) -> None:
    from unsprung.car.config import DEFAULT_TIMESTEP_S
    from unsprung.control.registry import law_names

    p = sub.add_parser("run", help="drive the full car over a road and print its KPIs")
    p.add_argument("--road", required=True, help="bundled road name, road TOML or .crg file")
    p.add_argument("--speed", required=True, type=speed_kmh, metavar="KMH", help="speed, km/h")
    p.add_argument(
        "--controller",
        default="passive",
        metavar="NAME",
        help=f"suspension law, one of: {', '.join(law_names())} (default passive)",
    )
    add_vehicle_option(p)
    add_tyre_option(p)
    add_sensing_options(p)
    p.add_argument(
        "--timestep",
        type=timestep_s,
        default=None,
        metavar="S",
        help=f"physics time step, s (default {DEFAULT_TIMESTEP_S:g}; control, driver, checks"
        " and the record keep their rates where it divides 1 ms)",
    )
    p.add_argument(
        "--trace",
        metavar="FILE.csv",
        help="write the run's time series at the control rate, 1 kHz (t_s, az_cog_mps2, fz_*_n, "
        "stroke_*_m, fc_*_n per wheel fl fr rl rr, …)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from unsprung.control.registry import canonical_law_name
    from unsprung.road.names import resolve_road

    # the names first, with light imports: a typo is answered at once
    args.controller = canonical_law_name(args.controller)
    resolve_road(args.road)

    from unsprung.car.simulate import simulate
    from unsprung.car.trace import write_trace_csv
    from unsprung.car.vehicle import car_spec
    from unsprung.fileio import require_parent_dir
    from unsprung.metrics.doubt import assess
    from unsprung.metrics.quantities import unit
    from unsprung.road import load_road
    from unsprung.study.columns import KPI_KEYS, RUN_KEYS

    car_spec(args.vehicle)  # and the car before any work
    if args.trace:
        require_parent_dir(args.trace)
    config = sim_config(args, args.timestep)
    road = load_road(args.road)
    progress = None
    if sys.stderr.isatty() and not args.json:

        def progress(frac, car_steps):
            print(
                f"\r{args.controller} on {road.name} at {args.speed:g} km/h: {frac:5.1%}",
                end="",
                file=sys.stderr,
                flush=True,
            )

    r = simulate(road, args.speed, args.controller, args.vehicle, config, progress=progress)
    if progress:
        print(file=sys.stderr)
    if args.trace:
        write_trace_csv(r.trace, args.trace)
    doubt = assess(r.kpis)
    out = {
        "road": r.road,
        "speed_kmh": r.speed_kmh,
        "controller": r.controller,
        "vehicle": r.vehicle,
        "doubt": doubt.level,
        "doubt_reasons": doubt.reasons_text,
        **r.kpis,
    }
    if doubt.reasons:  # on stderr, so that --json's stdout stays one object
        print(
            f"unsprung: warning: {doubt.level} doubt: {doubt.reasons_text}"
            " (README: Metrics, Doubt)",
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(out))
        return 0
    # the comparison's KPI and run columns (one list to keep), then each wheel's lift-off
    liftoff = tuple(f"liftoff_{c}" for c in ("fl", "fr", "rl", "rr"))
    seats = ("seat_driver_total_aw", "seat_rear_total_aw", "seat_driver_total_vdv",
             "seat_rear_total_vdv", "seat_driver_absorbed_power", "seat_driver_sed_8h")  # fmt: skip
    keys = ("road", "speed_kmh", "controller", "vehicle", "doubt", *KPI_KEYS, *seats, *RUN_KEYS,
            *liftoff)  # fmt: skip
    for key in keys:
        value = out.get(key)
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        print(f"{key:24s} {text:>12s} {unit(key)}")
    return 0
