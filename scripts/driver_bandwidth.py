"""The driver's speed-loop bandwidth against its speed hold and torque peaks (docs/physics.md).

Runs the default comparison's 40 runs (no recordings) for each bandwidth given and prints,
per bandwidth, the worst 1 s average speed error (as a share of the speed), the largest
motor torque per wheel and the largest a_peak change against the first bandwidth::

    python scripts/driver_bandwidth.py 8 5 4
"""

from __future__ import annotations

import sys

import numpy as np

from unsprung.car.config import SimConfig
from unsprung.car.simulate import Case, simulate_cases
from unsprung.road import load_road
from unsprung.study.compare import DEFAULT_CONTROLLERS, DEFAULT_ROADS, DEFAULT_SPEEDS


def runs_at(bandwidth: float, roads) -> dict:
    """(road, speed, controller) → (1 s error share, largest torque N·m, a_peak m/s²)."""
    cfg = SimConfig(speed_bandwidth_rad_s=bandwidth)
    out = {}
    for speed in DEFAULT_SPEEDS:
        cases = [Case(r, speed, c) for r in roads for c in DEFAULT_CONTROLLERS]
        for run in simulate_cases(cases, "iwm", cfg):
            share = run.kpis["speed_max_error_1s_kmh"] / speed
            torque = float(np.abs(run.trace.motor_torque).max())
            out[(run.road, speed, run.controller)] = (share, torque, run.kpis["a_peak"])
    return out


def main(argv: list[str]) -> int:
    bandwidths = [float(a) for a in argv] or [8.0, 5.0, 4.0]
    roads = [load_road(r) for r in DEFAULT_ROADS]
    first = None
    print("w rad/s | worst 1 s error | where | largest torque N·m | where | a_peak change")
    for w in bandwidths:
        res = runs_at(w, roads)
        first = first or res
        worst = max(res, key=lambda k: res[k][0])
        torque = max(res, key=lambda k: res[k][1])
        change = max(abs(res[k][2] / first[k][2] - 1) for k in res)
        print(
            f"{w:g} | {100 * res[worst][0]:.2f} % | {worst[0]} {worst[1]:g} {worst[2]}"
            f" | {res[torque][1]:.0f} | {torque[0]} {torque[1]:g} {torque[2]}"
            f" | {100 * change:.1f} %",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
