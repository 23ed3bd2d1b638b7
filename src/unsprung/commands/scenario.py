"""The command line of the scenario scripts ``scripts/<road>_<speed>.py``.

Each script is ``scenario_main(road, speed_kmh)``: ``--out``, ``--controllers``, ``--vehicle``
and ``--no-rrd``, then :func:`unsprung.study.scenario.run_scenario` and its table.
"""

from __future__ import annotations

import argparse
import sys

from unsprung.commands.arguments import add_output_options, add_vehicle_option
from unsprung.errors import InputError


def scenario_main(road: str, speed_kmh: float, argv: list[str] | None = None) -> int:
    """Run one road and speed from the command line ``argv``; returns the exit status."""
    from unsprung.study.scenario import print_table, run_scenario
    from unsprung.study.thesis import DEFAULT_CONTROLLERS

    p = argparse.ArgumentParser(description=f"{road} at {speed_kmh:g} km/h (thesis chapter 6)")
    p.add_argument("--controllers", nargs="+", default=list(DEFAULT_CONTROLLERS), metavar="NAME")
    add_vehicle_option(p)
    add_output_options(p, f"results/{road}_{speed_kmh:g}")
    args = p.parse_args(argv)
    try:
        result = run_scenario(
            road, speed_kmh, args.controllers, args.vehicle, args.out, not args.no_rrd
        )
    except InputError as exc:
        print(f"unsprung: error: {exc}", file=sys.stderr)
        return 2
    print_table(result.rows, road, speed_kmh)
    print(f"wrote {result.out} in {result.wall_time_s:.1f} s")
    return 0
