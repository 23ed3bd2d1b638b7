"""The bench's limit: MuJoCo's bare step of the car rolling on a flat plane.

Every ratio ``*_to_limit`` of the bench divides a wall time by this step's cost times the
car-steps over the cores, and the host's speed drifts over a bench run, so a study is timed
between two measurements of the step (:func:`bracketed`).
"""

from __future__ import annotations

import statistics
import time

import mujoco

#: The car's speed on the plane (and of the bench's closed-loop runs), km/h.
SPEED_KMH = 60.0


def physics_steps(rows: int) -> int:
    """The physics car-steps of ``rows`` recorded rows of the default set-up: a row is a
    control step, ``SimConfig().control_every`` physics steps (two at the default 0.5 ms
    step). MuJoCo's limit and the bare steps are per physics step, so the closed-loop and
    the comparison's figures are too."""
    from unsprung.car.config import SimConfig

    return rows * SimConfig().control_every


def median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def rolling_data(model, speed: float, x0: float = 5.0):
    data = mujoco.MjData(model)
    data.qpos[0], data.qpos[2], data.qvel[0] = x0, 0.55, speed
    probe = model.geom("fl_probe").size[0]
    for c in ("fl", "fr", "rl", "rr"):
        data.qvel[model.joint(f"{c}_spin").dofadr[0]] = speed / probe
    mujoco.mj_forward(model, data)
    return data


def mj_steps(model, data, n: int) -> None:
    for _ in range(n):
        mujoco.mj_step(model, data)


def plane_step_us(n: int = 2000, repeats: int = 3, plane=None) -> float:
    """The bare plane step (µs, the median of ``repeats`` runs of ``n`` steps) of the car
    ``plane`` (the model file's, built here if not given), rolling from
    :func:`rolling_data`'s start."""
    if plane is None:
        from unsprung.car.vehicle import build_car

        plane, _ = build_car()
    data = rolling_data(plane, SPEED_KMH / 3.6)
    return 1e6 * median_time(lambda: mj_steps(plane, data, n), repeats) / n


def bracketed(measure):
    """``measure()``'s figures and the bare plane step timed just before and after it, as
    ``(figures, mean plane step in µs)``."""
    before = plane_step_us()
    figures = measure()
    return figures, 0.5 * (before + plane_step_us())
