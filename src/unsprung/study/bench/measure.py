"""``unsprung bench``: what a simulated second costs, against MuJoCo's own limit and a scipy peer.

Every figure is the median of repeats in this process (wall clock, ``time.perf_counter``):

- the limit: a bare ``mj_step`` of the car rolling at 60 km/h on a flat plane (the model
  file as it is), and on the road (``gerotek_fatigue``): the ground patches moved every
  step as a simulation moves them — the road's physics — with nothing else; for reference
  also the probe on a MuJoCo heightfield of the envelope and full-radius wheels on the raw
  road heightfield. The road step is the simulator's own (one car in its batch, patches
  then ``mj_step``), so the closed loop is compared with exactly the physics it runs;
- a closed-loop step (one run, passive / UNS / STFT: sensing, control, driver, patches,
  recording, checks; the stepping loop, without building the model) and its real-time
  factor; like the bare steps, per physics step (a control step is two of them at the
  default 0.5 ms step: :func:`unsprung.study.bench.limit.physics_steps`);
- batch throughput of the default comparison's 40 runs (physics car-steps per second, wall
  time);
- the STFT estimator's update cost per corner;
- the scipy peer: the linear 7-DOF full car (:mod:`unsprung.car.linear`) under UNS
  integrated by ``solve_ivp`` on the same corner road inputs, its cost per simulated second
  and its VDV_v beside MuJoCo's on a small-amplitude road (60 m of ISO 8608 class A at
  60 km/h);
- peak resident memory of one run and of the default comparison (child processes; the
  comparison's main process and, separately, its largest worker);
- ``ratio_compare_to_limit``: the default comparison's wall time over MuJoCo's own limit
  for it, its car-steps at the bare plane step's cost shared over the cores — that step
  timed just before and just after the comparison (``compare_plane_us``, their mean), as
  the host's speed drifts over a bench run (the plane step has read 41–61 µs in one
  afternoon) and a limit must be of the same minutes as the wall time it divides;
- ``ratio_sweep_to_limit`` and ``compile_s`` (:mod:`unsprung.study.bench.sweep`): a
  200-run sweep, no recordings or figures, against the same limit with the plane step the
  sweep's workers time all through their batches (``sweep_plane_us``; at the batches' ends
  and bracketed in this process beside it); and what compiling the per-step kernels adds
  to the first run after an install.

``scaling`` (``unsprung bench --scaling``, :mod:`unsprung.study.bench.scaling`) adds the
throughput against cars per batch and worker processes, as a table and a figure.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

import numpy as np

from unsprung.study.bench.limit import (
    SPEED_KMH,
    bracketed,
    median_time,
    mj_steps,
    physics_steps,
    rolling_data,
)
from unsprung.study.progress import Progress

ROAD = "gerotek_fatigue"
#: The scipy peer's stretch of the class A road (start, length, m): 5.6 s at 60 km/h with
#: its flat lead-in and run-out, enough for VDV and the cost per simulated second.
PEER_WINDOW_M = (20.0, 60.0)


def step_costs(rounds: int = 5, n: int = 2000) -> dict:
    """µs per step of the limits and of the closed loop, measured in alternation.

    Each round times a bare plane step, a bare road step and one closed-loop run per
    controller, one after the other, so that a slow spell of the machine hits every figure
    of that round alike; the figures are the medians over the rounds and the ratios the
    medians of each round's own ratios.
    """
    from unsprung.car.plant import FullCarPlant
    from unsprung.car.simulate import SimConfig, simulate
    from unsprung.car.vehicle import build_car
    from unsprung.road import load_road

    speed = SPEED_KMH / 3.6
    road = load_road(ROAD)
    plane, _ = build_car()
    d = rolling_data(plane, speed)
    model, info = build_car(road)
    plant = FullCarPlant(model, info, [road], [speed], SimConfig())

    def road_steps():
        for _ in range(n):
            plant.step_physics()

    samples: dict[str, list[float]] = {}

    def add(key, value):
        samples.setdefault(key, []).append(value)

    names = ("passive", "uns", "stft")
    for r in range(rounds):
        plane_us = 1e6 * median_time(lambda: mj_steps(plane, d, n), 1) / n
        road_us = 1e6 * median_time(road_steps, 1) / n
        add("plane_us", plane_us)
        add("road_us", road_us)
        # rotate the order: the first run after the bare steps was measured slower
        for name in names[r % 3 :] + names[: r % 3]:
            run = simulate(road, SPEED_KMH, name)
            us = 1e6 * run.loop_wall_s / physics_steps(run.trace.t.size)  # a physics step
            add(f"{name}_us", us)
            add(f"ratio_closed_loop_{name}_to_bare_road", us / road_us)
            add(f"ratio_closed_loop_{name}_to_bare_plane", us / plane_us)
    out = {k: statistics.median(v) for k, v in samples.items()}
    for name in names:
        out[f"{name}_real_time_factor"] = SimConfig().timestep / (out[f"{name}_us"] * 1e-6)
    for contact, steps in (("hfield-probe", n), ("full-radius", n // 10)):
        m, _ = build_car(road, contact=contact)
        dd = rolling_data(m, speed)
        key = contact.replace("-", "_") + "_us"
        out[key] = 1e6 * median_time(lambda m=m, dd=dd, k=steps: mj_steps(m, dd, k), 3) / steps
    return out


def stft_update(repeats: int = 5, n: int = 2000) -> dict:
    """µs per STFT update per corner, for one car (4 corners) and a batch of ten."""
    from unsprung.control.estimators import STFTEstimator

    out = {}
    for n_sim in (1, 10):
        est = STFTEstimator()
        est.reset((n_sim, 4))
        samples = np.random.default_rng(0).standard_normal((n + est.n, n_sim, 4))
        for s in samples[: est.n]:
            est.push(s)

        def push(est=est, samples=samples):
            for s in samples[est.n :]:
                est.push(s)

        out[f"stft_per_corner_us_{n_sim}car"] = 1e6 * median_time(push, repeats) / n / (4 * n_sim)
    return out


def scipy_peer() -> dict:
    """The linear 7-DOF car under UNS by solve_ivp, against MuJoCo on ISO 8608 class A."""
    from unsprung.car.config import SimConfig
    from unsprung.car.linear import from_car, simulate_uns
    from unsprung.car.simulate import simulate
    from unsprung.car.tyre import tandem_half_base, wheel_centre_surface
    from unsprung.car.vehicle import C_A, build_car
    from unsprung.metrics import kpi
    from unsprung.road import load_road

    road = load_road("iso8608_a").window(*PEER_WINDOW_M)
    run = simulate(road, SPEED_KMH, "uns")
    tr, info = run.trace, run.info
    model, _ = build_car()
    lin = from_car(model, info)
    speed = SPEED_KMH / 3.6
    # corner road inputs: the wheel-centre surface the car rode (its default tyre) below
    # each corner's track, less R; the enveloping tyre's tandem at its static base
    tyre = SimConfig().tyre
    centre = wheel_centre_surface(road, info.wheel_radius, tyre) - info.wheel_radius
    tracks = np.array([centre[np.argmin(np.abs(road.y - y))] for y in info.corner_y])
    half = tandem_half_base(info.f_z0 / info.k_t, info.wheel_radius)
    half = half if tyre == "enveloping" else np.zeros(4)
    x0 = tr.pos[0, 0]
    t = tr.t - tr.t[0]

    def z_r(time):
        x = [x0 + info.corner_x[i] + speed * time for i in range(4)]
        return np.array(
            [
                0.5 * sum(np.interp(x[i] + side * half[i], road.x, tracks[i]) for side in (-1, 1))
                for i in range(4)
            ]
        )

    def zr_dot(time, h=1e-4):
        return (z_r(time + h) - z_r(time - h)) / (2 * h)

    start = time.perf_counter()
    acc = simulate_uns(lin, t, z_r, zr_dot, C_A)
    wall = time.perf_counter() - start
    sl = tr.scored
    fs = 1.0 / tr.dt
    return {
        "peer_s_per_sim_s": wall / t[-1],
        "mujoco_s_per_sim_s": run.wall_time_s / t[-1],
        "peer_vdv_v": kpi.ride_comfort(acc[sl], fs)["vdv_v"],
        "mujoco_vdv_v": run.kpis["vdv_v"],
    }


# The child's own peak: on Linux the high-water mark of its address space (VmHWM), since
# ru_maxrss of an exec'd child starts from the peak of the process that started it (the
# kernel carries the old address space's mark over exec), which would floor every child's
# figure at the bench's own peak; elsewhere ru_maxrss.
_PEAK_RSS = """
import resource
try:
    with open("/proc/self/status") as fh:
        print(next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:")))
except (OSError, StopIteration):
    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _child(code: str) -> list[str]:
    """Run ``code`` in a fresh interpreter; its output lines, the last its peak RSS (KiB)."""
    proc = subprocess.run(
        [sys.executable, "-c", code + _PEAK_RSS], capture_output=True, text=True, check=True
    )
    return proc.stdout.strip().splitlines()


def batch_and_memory(out_dir: str, full: bool) -> dict:
    """The default comparison's throughput (in a child process) and peak memory."""
    code = f"""
import resource, time
from pathlib import Path
from unsprung.study.compare import CompareSettings, run_compare
t = time.perf_counter()
r = run_compare(CompareSettings(out=Path({out_dir!r}), rrd=True))
print('RESULT', time.perf_counter() - t, r.sim_steps, sum(r.files.values()), max(r.files.values()))
print('WORKERS', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
"""
    one = _child(f"from unsprung.car.simulate import simulate; simulate({ROAD!r}, 10.0, 'stft')")
    out = {"one_run_peak_rss_mb": int(one[-1]) / 1024.0}
    if not full:
        return out
    lines, plane_us = bracketed(lambda: _child(code))
    result = next(line for line in lines if line.startswith("RESULT")).split()
    wall, steps = float(result[1]), physics_steps(int(result[2]))
    out.update(
        compare_wall_s=wall,
        compare_sim_steps=steps,
        compare_steps_per_s=steps / wall,
        compare_bytes=int(result[3]),
        compare_largest_file_bytes=int(result[4]),
        compare_peak_rss_mb=int(lines[-1]) / 1024.0,
        compare_worker_peak_rss_mb=int(next(x for x in lines if x.startswith("WORKERS")).split()[1])
        / 1024.0,
        threads=os.cpu_count(),
        compare_plane_us=plane_us,
    )
    return out


def run_bench(full: bool = True, out_dir: str = "results/bench", rounds: int = 5) -> dict:
    """Every figure and ratio of the module docstring (``full=False``: no comparison)."""
    res: dict = {"cpus": os.cpu_count()}
    from unsprung.study.bench.sweep import compile_seconds, sweep_figures

    stages = [
        ("bare and closed-loop step costs", lambda: step_costs(rounds)),
        ("STFT update", stft_update),
        ("scipy peer", scipy_peer),
        ("kernel compile time", compile_seconds),
        ("batch throughput" + (" and the default comparison" if full else ""),
         lambda: batch_and_memory(out_dir, full)),
    ]  # fmt: skip
    if full:
        stages.append(("200-run sweep", sweep_figures))
    bar = Progress(len(stages), "stages")
    for label, stage in stages:
        res.update(stage())
        bar.update(1, label)
    bar.close()
    res["ratio_peer_to_mujoco_per_sim_s"] = res["peer_s_per_sim_s"] / res["mujoco_s_per_sim_s"]
    if full:
        threads = res["threads"]
        res["ratio_batch_to_threads_road_rate"] = res["compare_steps_per_s"] / (
            threads * 1e6 / res["road_us"]
        )
        # MuJoCo's own limit for the comparison: its car-steps at the bare plane step's
        # cost, shared over the cores
        limit_s = res["compare_sim_steps"] * res["compare_plane_us"] * 1e-6 / res["cpus"]
        res["compare_limit_s"] = limit_s
        res["ratio_compare_to_limit"] = res["compare_wall_s"] / limit_s
    return res


def format_bench(res: dict) -> str:
    """The benchmark as a table."""
    rows = [(k, v) for k, v in res.items()]
    width = max(len(k) for k, _ in rows)
    lines = []
    for k, v in rows:
        text = f"{v:12.4g}" if isinstance(v, float) else f"{v!s:>12s}"
        lines.append(f"{k:{width}s}  {text}")
    return "\n".join(lines)
