"""Time-step convergence and one-step tyre-load drops of the full car on rough roads.

For gerotek_potholes and gerotek_fatigue at 60 km/h, passive and UNS, runs the car at a 1 ms
and a 0.25 ms physics step and prints VDV_v, σ_Fz and a_peak of both, their ratio, and the
number of 1 ms steps where a tyre's load falls by more than 20 % of its static load while
the wheel-centre surface under it does not fall, and the fastest fall of a tyre load over
1 ms at both steps: a tread falling freely for a step unloads faster the longer the step,
a load the road and the hub's motion take away falls at the same rate at any step.

    python scripts/tyre_convergence.py [--roads …] [--controllers …] [--speed KMH] [--ladder]

``--ladder`` also runs 0.5 and 0.125 ms and prints, per step, a_peak, when it happens and
the deepest bump-stop overtravel: whether the finer steps agree among themselves, and
which event sets the peak at each.
"""

from __future__ import annotations

import argparse

import numpy as np

from unsprung.car.config import SimConfig
from unsprung.car.plant import surface_grid
from unsprung.car.simulate import simulate_batch
from unsprung.road import load_road

KPIS = ("vdv_v", "sigma_fz", "a_peak")


def unexplained_drops(run, road) -> int:
    """Steps where F_z falls by > 20 % of F_z0 while the surface under the wheel does not."""
    tr, info = run.trace, run.info
    grid = surface_grid(road, info.wheel_radius)
    x_wheel = tr.pos[:, 0:1] + info.corner_x[None, :]  # straight ahead: yaw stays < 0.01 rad
    y_wheel = tr.pos[:, 1:2] + info.corner_y[None, :]
    surface, _, _ = grid.sample(x_wheel, y_wheel)
    load_fall = -np.diff(tr.f_z, axis=0)
    surface_fall = -np.diff(surface, axis=0)
    return int(np.sum((load_fall > 0.2 * info.f_z0) & (surface_fall <= 0.0)))


def fastest_fall_kn_per_ms(run) -> float:
    """The fastest fall of any tyre load over 1 ms, kN/ms (the same at any step if physical)."""
    every = int(round(1e-3 / run.trace.dt))
    f_z = run.trace.f_z[::every]
    return float(np.max(f_z[:-1] - f_z[1:])) / 1e3


def fine_config(timestep: float) -> SimConfig:
    """The default set-up at another physics step (driver and checks at the same rates)."""
    per_ms = int(round(1e-3 / timestep))
    return SimConfig(timestep=timestep, driver_every=20 * per_ms, check_every=100 * per_ms)


def ladder(road, speed: float, controllers) -> None:
    """a_peak, its time and the deepest overtravel at 1, 0.5, 0.25 and 0.125 ms."""
    for timestep in (1e-3, 5e-4, 2.5e-4, 1.25e-4):
        runs = simulate_batch(road, speed, controllers, config=fine_config(timestep))
        for law, run in zip(controllers, runs, strict=True):
            t_peak = int(np.argmax(np.abs(run.trace.a_z))) * run.trace.dt
            print(f"{road.name[8:]:<18} {law:<8} {timestep * 1e3:6.3f} ms"
                  f"  a_peak {run.kpis['a_peak']:8.4f} at {t_peak:7.4f} s"
                  f"  overtravel {run.kpis['overtravel_max_m'] * 1e3:5.1f} mm")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--roads", nargs="+", default=["gerotek_potholes", "gerotek_fatigue"])
    parser.add_argument("--controllers", nargs="+", default=["passive", "uns"])
    parser.add_argument("--speed", type=float, default=60.0)
    parser.add_argument("--ladder", action="store_true", help="also 0.5 and 0.125 ms")
    args = parser.parse_args()
    coarse = SimConfig()
    fine = fine_config(2.5e-4)
    print(
        f"{'road':<18} {'law':<8} {'KPI':<9} {'1 ms':>9} {'0.25 ms':>9} {'ratio':>7}"
        "  drops  fastest fall 1 ms / 0.25 ms (kN/ms)"
    )
    for name in args.roads:
        road = load_road(name)
        runs_1 = simulate_batch(road, args.speed, args.controllers, config=coarse)
        runs_4 = simulate_batch(road, args.speed, args.controllers, config=fine)
        for law, r1, r4 in zip(args.controllers, runs_1, runs_4, strict=True):
            drops = unexplained_drops(r1, road)
            fall = f"{fastest_fall_kn_per_ms(r1):.2f} / {fastest_fall_kn_per_ms(r4):.2f}"
            for i, key in enumerate(KPIS):
                a, b = r1.kpis[key], r4.kpis[key]
                tail = f"  {drops:5d}  {fall}" if i == 0 else ""
                print(f"{name[8:]:<18} {law:<8} {key:<9} {a:9.4f} {b:9.4f} {a / b:7.4f}{tail}")
    if args.ladder:
        for name in args.roads:
            ladder(load_road(name), args.speed, args.controllers)


if __name__ == "__main__":
    main()
