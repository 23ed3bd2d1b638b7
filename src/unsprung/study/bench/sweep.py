"""The bench's sweep and compile-time figures.

- ``ratio_sweep_to_limit``: a 200-run sweep (gerotek_fatigue at 60 km/h, 5 controllers ×
  40 road seeds, batches of 20 cars; no recordings or figures) through the sweep engine
  with one worker per core, its wall time against MuJoCo's own limit for it — its
  car-steps at the bare plane step's cost, shared over the cores. The plane step is timed
  in each worker process all through each batch (:class:`PlaneClock`), so that the limit
  is of the cores and the minutes the batches ran on: on this host one core's plane step
  has read 36 µs while the other's read 45, and one process 30 or 45 µs a minute apart, so
  a step timed at a batch's two ends (``sweep_edge_plane_us``) or in the main process
  before and after the sweep (``sweep_bracket_plane_us``), both kept, samples a core at two
  instants.
- ``compile_s``: what numba's compilation of the plant's per-step kernels adds to the
  first run after an install: a short run (the 10 m bump road at 60 km/h) in a fresh
  interpreter with an empty kernel cache, less the same run in another with the cache it
  left.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from unsprung.study.sweep.engine import SAMPLER_PLUGIN

#: The sweep the bench and ``scripts/bench_sweep.py`` run.
SWEEP_ROAD = "gerotek_fatigue"
SWEEP_SPEED_KMH = 60.0
SWEEP_CONTROLLERS = ("passive", "sh", "uns", "frs", "stft")
#: The road of the compile-time run: short, so the run itself is a small part of the figure.
COMPILE_ROAD = "qc_bump"


def bench_sweep_spec(runs: int = 200) -> dict:
    """The bench's sweep as a sweep file's table: ``runs`` ÷ 5 seeds × the 5 laws."""
    seeds = list(range(1, runs // len(SWEEP_CONTROLLERS) + 1))
    return {
        "sweep": {"name": "bench", "batch_size": 20},
        "base": {"road": SWEEP_ROAD, "speed_kmh": SWEEP_SPEED_KMH},
        "axes": {"controller": list(SWEEP_CONTROLLERS), "seed": seeds},
    }


def warm_roads(sweep) -> None:
    """Build every road of ``sweep`` and its tyre surface into the cache, so that no timed
    run pays for a grid the others read from the cache."""
    from unsprung.car.plant import surface_grid
    from unsprung.car.vehicle import build_car
    from unsprung.road.variant import RoadVariant

    _, info = build_car()
    for seed in sorted({r["seed"] for r in sweep.runs}):
        surface_grid(RoadVariant(SWEEP_ROAD, seed).load(), info.wheel_radius)


def car_steps(sweep) -> int:
    """Physics steps of every car of ``sweep``, as the plant places and stops them."""
    from unsprung.car.config import SimConfig
    from unsprung.car.plant import FullCarPlant
    from unsprung.car.vehicle import build_car
    from unsprung.road.variant import RoadVariant
    from unsprung.study.bench.limit import physics_steps

    cfg = SimConfig()
    model, info = build_car()
    per_seed = {}
    for run in sweep.runs:
        seed = run["seed"]
        if seed not in per_seed:
            road = RoadVariant(SWEEP_ROAD, seed).load()
            plant = FullCarPlant(model, info, [road], [SWEEP_SPEED_KMH / 3.6], cfg)
            per_seed[seed] = physics_steps(int(plant.n_control[0]))
    return sum(per_seed[r["seed"]] for r in sweep.runs)


#: Untimed plane steps before each of :class:`PlaneClock`'s samples through a batch: after
#: a batch's control step, a sample's 100 steps read 1.4 % (median) above 1000 warm steps
#: right after it with 10 steps first, 0.4 % below with 100 (50 samples through one bench
#: batch each; MuJoCo 4.2.0, 2026-12-22).
SAMPLE_WARMUP = 100


class PlaneClock(WorkerPlugin):
    """A Dask worker plugin: the bare plane step (µs), timed in the worker all through each
    batch it runs (``samples``) and as each starts and ends executing (``edges``).

    Through a batch: the batch calls :meth:`sample` at each of its progress reports, about
    50 a batch (:data:`unsprung.study.sweep.engine.SAMPLER_PLUGIN`), in the batch's own
    thread between two control steps, so a timing never overlaps the batch. At its ends: the
    worker calls ``transition`` on its event-loop thread before it hands a task to its
    executor thread and after the task has returned. The host's speed swings within a
    batch (a batch's ends have read 57–60 µs where 56 timings through it averaged 40), so
    the limit takes the timings through the batches. The timings' steps, 50 ×
    (``SAMPLE_WARMUP`` + ``sample_steps``) + 2 × ``edge_steps`` a batch, take about 0.5 s
    (under 2 % of a bench batch), inside the wall time.
    """

    name = SAMPLER_PLUGIN
    idempotent = True

    def __init__(self, sample_steps: int = 100, edge_steps: int = 1000):
        self.sample_steps = sample_steps
        self.edge_steps = edge_steps
        self.samples: list[float] = []
        self.edges: list[float] = []

    def setup(self, worker=None) -> None:
        from unsprung.car.vehicle import build_car
        from unsprung.study.bench.limit import SPEED_KMH, rolling_data

        self.model, _ = build_car()
        self._start = rolling_data(self.model, SPEED_KMH / 3.6)
        self._data = rolling_data(self.model, SPEED_KMH / 3.6)

    def transition(self, key, start, finish, **kwargs) -> None:
        if "executing" in (start, finish):
            self.edges.append(self.plane_us(self.edge_steps))

    def sample(self) -> None:
        """Time ``sample_steps`` plane steps from the rolling start, in the worker's one
        ``MjData`` after ``SAMPLE_WARMUP`` untimed steps: a fresh ``MjData`` a sample would
        add its first touch of the arena, and the batch leaves the caches cold (fresh, 100
        steps read 4 % slower than 1000 after a batch's steps: MuJoCo 4.2.0, 2026-12-22).
        """
        import mujoco

        from unsprung.study.bench.limit import mj_steps

        data, start = self._data, self._start
        data.time = 0.0
        data.qpos[:] = start.qpos
        data.qvel[:] = start.qvel
        mujoco.mj_forward(self.model, data)
        mj_steps(self.model, data, SAMPLE_WARMUP)
        t = time.perf_counter()
        mj_steps(self.model, data, self.sample_steps)
        self.samples.append(1e6 * (time.perf_counter() - t) / self.sample_steps)

    def plane_us(self, steps: int) -> float:
        from unsprung.study.bench.limit import plane_step_us

        return plane_step_us(steps, 1, self.model)


def _clock_samples(dask_worker) -> tuple[list[float], list[float]]:
    clock = dask_worker.plugins[PlaneClock.name]
    return list(clock.samples), list(clock.edges)


def sweep_figures(runs: int = 200) -> dict:
    """The sweep's wall time, car-steps and ratio to MuJoCo's limit: its car-steps at the
    bare plane step over the cores, the step the mean of those the workers timed all through
    their batches (``sweep_plane_us``, :class:`PlaneClock`).

    The sweep runs through the engine (``run_sweep``) on a local cluster started here as
    the engine starts its own (:func:`unsprung.study.sweep.engine.cluster`, with the
    sweep's worker environment), timed from before the cluster starts, so its start-up
    counts; the plugin needs a client of its own to be registered and read. The same with
    the step the workers timed as each batch started and ended (``sweep_edge_plane_us``,
    ``ratio_sweep_to_edge_limit``), and with the step timed in this process just before and
    after (``sweep_bracket_plane_us``, ``ratio_sweep_to_bracket_limit``).
    """
    from unsprung.study.bench.limit import bracketed
    from unsprung.study.sweep.engine import SWEEP_WORKER_ENV, cluster
    from unsprung.study.sweep.run import run_sweep
    from unsprung.study.sweep.spec import parse_sweep

    sweep = parse_sweep(bench_sweep_spec(runs), Path("bench.toml"))
    warm_roads(sweep)
    steps = car_steps(sweep)
    cores = os.cpu_count() or 1

    def timed():
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            with cluster(workers=cores, worker_env=SWEEP_WORKER_ENV) as client:
                client.register_plugin(PlaneClock())
                address = client.scheduler.address
                result = run_sweep(sweep, Path(tmp), scheduler=address, progress=False)
                clocks = list(client.run(_clock_samples).values())
            return result, time.perf_counter() - t0, clocks

    (result, wall, clocks), bracket_us = bracketed(timed)
    if result.ran != len(sweep.runs) or result.lost:
        raise RuntimeError(f"the bench's sweep lost runs: {result.lost}")
    samples = [x for inside, _ in clocks for x in inside]
    edges = [x for _, ends in clocks for x in ends]
    if not samples or not edges:
        raise RuntimeError("the bench's sweep workers timed no plane step")
    out = {"sweep_runs": len(sweep.runs), "sweep_car_steps": steps, "sweep_wall_s": wall}
    for label, plane_us, n in (
        ("", sum(samples) / len(samples), len(samples)),
        ("edge_", sum(edges) / len(edges), len(edges)),
        ("bracket_", bracket_us, 2),
    ):
        limit = steps * plane_us * 1e-6 / cores
        out[f"sweep_{label}plane_us"] = plane_us
        out[f"sweep_{label}plane_samples"] = n
        out[f"sweep_{label}limit_s"] = limit
        out[f"ratio_sweep_to_{label}limit"] = wall / limit
    return out


_FIRST_RUN = """
import time
from unsprung.car.simulate import simulate
from unsprung.road import load_road
road = load_road({road!r})
t = time.perf_counter()
simulate(road, {speed!r}, "passive")
print(time.perf_counter() - t)
"""


def compile_seconds() -> dict:
    """``compile_s``: a short run with an empty kernel cache less one with a warm cache.

    Both in fresh interpreters, the cache a temporary ``NUMBA_CACHE_DIR``; the road is
    built into the road cache first so neither pays for it.
    """
    from unsprung.car.plant import surface_grid
    from unsprung.car.vehicle import build_car
    from unsprung.road import load_road

    _, info = build_car()
    surface_grid(load_road(COMPILE_ROAD), info.wheel_radius)
    code = _FIRST_RUN.format(road=COMPILE_ROAD, speed=SWEEP_SPEED_KMH)
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold, warm = (
            float(
                subprocess.run(
                    [sys.executable, "-c", code], env=env, capture_output=True, text=True,
                    check=True,
                ).stdout.split()[-1]
            )
            for _ in range(2)
        )  # fmt: skip
    return {"first_run_cold_s": cold, "first_run_warm_s": warm, "compile_s": cold - warm}
