"""A task of a sweep, as a worker runs it: a batch of runs → one table row per run.

Workers receive runs as plain dicts of field → value (:mod:`unsprung.study.sweepspec`) and
build the roads themselves, from the road files and the road cache (a grid never travels
through the scheduler). A worker keeps its last few roads, so consecutive batches on the
same road do not rebuild it.
"""

from __future__ import annotations

import functools
import math
import time
from pathlib import Path

from unsprung.errors import InputError, SimulationError

#: Roads a worker keeps built (about 20 MB each with their tyre surfaces).
ROAD_CACHE_SIZE = 4


def kpi_columns() -> tuple[str, ...]:
    """The KPI and run columns of a row: every key of ``unsprung run --json`` but the names."""
    from unsprung.study.columns import CORNER_KEYS, KPI_KEYS, RUN_KEYS

    return (*KPI_KEYS, *CORNER_KEYS, *RUN_KEYS)


@functools.lru_cache(maxsize=ROAD_CACHE_SIZE)
def _road(variant):
    return variant.load()


def run_batch(
    runs: list[dict], spec_path: str | None = None, nthread: int | None = 1
) -> list[dict]:
    """Run ``runs`` (sharing vehicle, tyre, time step and speed) in one MuJoCo batch.

    ``spec_path`` is the sweep spec's file: relative road files are found beside it.
    ``nthread`` is MuJoCo's threads for the batch (one per worker process by default).

    Returns one row per run, in order: ``run_id``, the run's fields, ``road_seed`` (the
    seed the random layer was built with), ``status`` (``ok`` / ``failed``), ``error``,
    then every KPI. A batch that cannot start (a road that does not fit the car, say)
    returns every row as failed with the reason; one car's failure fails only its row.
    """
    from unsprung.car.config import SimConfig
    from unsprung.car.simulate import Case, simulate_cases
    from unsprung.study.sweepspec import controller_params, road_variant, run_id, vehicle_params

    first = runs[0]
    wall = time.perf_counter()
    try:
        cfg = SimConfig(tyre=first["tyre"], nthread=nthread).at_timestep(first["timestep"])
        where = Path(spec_path) if spec_path else None
        variants = [road_variant(r, where) for r in runs]
        roads = [_road(v) for v in variants]
        cases = [
            Case(road, r["speed_kmh"], controller_params(r))
            for road, r in zip(roads, runs, strict=True)
        ]
        results = simulate_cases(cases, first["vehicle"], cfg, vehicle_params=vehicle_params(first))
    except (InputError, SimulationError) as exc:
        return [_row(r, run_id(r), None, None, str(exc)) for r in runs]
    wall = time.perf_counter() - wall
    rows = []
    for r, v, road, run in zip(runs, variants, roads, results, strict=True):
        run.kpis["wall_time_s"] = wall / len(runs)
        error = None if run.error is None else str(run.error)
        rows.append(_row(r, run_id(r), v.spec().seed if road.A_spec else None, run.kpis, error))
    return rows


def _row(run: dict, key: str, seed, kpis: dict | None, error: str | None) -> dict:
    row = {"run_id": key}
    row.update({k: (list(v) if isinstance(v, tuple) else v) for k, v in run.items()})
    row["road_seed"] = seed
    row["status"] = "ok" if error is None else "failed"
    row["error"] = error or ""
    for k in kpi_columns():
        row[k] = math.nan if kpis is None else kpis.get(k, math.nan)
    return row
