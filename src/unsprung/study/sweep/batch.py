"""A task of a sweep, as a worker runs it: a batch of runs → one table row per run.

Workers receive runs as plain dicts of field → value (:mod:`unsprung.study.sweep.spec`) and
build the roads themselves, from the road files and the road cache (a grid never travels
through the scheduler). A worker keeps its last few roads (:func:`unsprung.road.variant.built`),
so consecutive batches on the same road do not rebuild it.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

from unsprung.errors import InputError, SimulationError
from unsprung.metrics.doubt import assess
from unsprung.road.variant import built
from unsprung.study.sweep.engine import worker_reporter, worker_sampler


def kpi_columns() -> tuple[str, ...]:
    """The KPI and run columns of a row: every key of ``unsprung run --json`` but the names."""
    from unsprung.study.columns import ROW_KEYS

    return ROW_KEYS


def run_batch(
    runs: list[dict],
    spec_path: str | None = None,
    nthread: int | None = 1,
    progress: tuple[str, int] | None = None,
) -> list[dict]:
    """Run ``runs`` (sharing vehicle, tyre, time step and speed) in one MuJoCo batch.

    ``spec_path`` is the sweep spec's file: relative road files are found beside it.
    ``nthread`` is MuJoCo's threads for the batch (one per worker process by default).
    ``progress`` is ``(topic, key)``: in a Dask worker, the batch's progress is sent on
    ``topic`` as it runs (:func:`unsprung.study.sweep.engine.worker_reporter`).

    Returns one row per run, in order: ``run_id``, the run's fields, ``road_seed`` (the
    seed the random layer was built with), ``status`` (``ok`` / ``failed``), ``error``,
    then every KPI. A run that cannot start — its road cannot be built as asked, its law
    is unstable at its gain — fails alone with the reason, before the others run; a car
    that fails while running fails only its row; a batch that cannot start at all (the car
    does not fit a road) fails every row with the reason.
    """
    from unsprung.car.config import SimConfig
    from unsprung.car.simulate import Case, simulate_cases
    from unsprung.study.sweep.spec import controller_params, run_id, vehicle_params

    first = runs[0]
    wall = time.perf_counter()
    errors: dict[int, str] = {}
    try:
        cfg = SimConfig(
            tyre=first["tyre"], nthread=nthread, sensing=first.get("sensing", "ideal"),
            actuator_lag_s=first.get("actuator_lag_s", 0.0),
            envelope_scale=first.get("envelope_scale", 1.0),
        ).at_timestep(first["timestep"])  # fmt: skip
        cfg = replace(cfg, control_rate_hz=first.get("control_rate_hz"))
        roads = _roads(runs, spec_path, errors)
        _check_laws(runs, first, errors)
        live = [i for i in range(len(runs)) if i not in errors]
        cases = [Case(roads[i][1], runs[i]["speed_kmh"], controller_params(runs[i])) for i in live]
        params = vehicle_params(first)
        report = _sampled(worker_reporter(*progress) if progress else None, worker_sampler())
        results = (
            simulate_cases(cases, first["vehicle"], cfg, report, vehicle_params=params)
            if cases
            else []
        )
    except (InputError, SimulationError) as exc:
        return [_row(r, run_id(r), None, None, str(exc)) for r in runs]
    wall = time.perf_counter() - wall
    done = dict(zip(live, results, strict=True))
    rows = []
    for i, r in enumerate(runs):
        if i in errors:
            rows.append(_row(r, run_id(r), None, None, errors[i]))
            continue
        run, (variant, road) = done[i], roads[i]
        run.kpis["wall_time_s"] = wall / len(live)
        error = None if run.error is None else str(run.error)
        seed = variant.spec().seed if road.A_spec else None
        rows.append(_row(r, run_id(r), seed, run.kpis, error))
    return rows


def _sampled(report, sample):
    """``report`` (or nothing) followed by ``sample()`` at each progress report, or
    ``report`` itself with no ``sample``."""
    if sample is None:
        return report

    def sampled(share: float, car_steps: int) -> None:
        if report is not None:
            report(share, car_steps)
        sample()

    return sampled


def _roads(runs: list[dict], spec_path: str | None, errors: dict) -> list:
    """``(variant, Road)`` per run (``None`` where it cannot be built: reason in ``errors``)."""
    from unsprung.study.sweep.spec import road_variant

    where = Path(spec_path) if spec_path else None
    out = []
    for i, r in enumerate(runs):
        try:
            variant = road_variant(r, where)
            out.append((variant, built(variant)))
        except InputError as exc:
            errors[i] = str(exc)
            out.append((None, None))
    return out


def _check_laws(runs: list[dict], first: dict, errors: dict) -> None:
    """Build each distinct law once on the batch's car; a law that cannot be built at its
    parameters (unstable at its gain, say) fails its runs with the reason."""
    from unsprung.car.simulate import build_controllers
    from unsprung.car.vehicle import build_car
    from unsprung.study.sweep.spec import controller_params, vehicle_params

    _, info = build_car(None, first["vehicle"], params=vehicle_params(first) or None)
    verdicts: dict[str, str | None] = {}
    for i, r in enumerate(runs):
        if i in errors:
            continue
        spec = controller_params(r)
        key = repr(spec)
        if key not in verdicts:
            try:
                build_controllers([spec], info)
                verdicts[key] = None
            except (ValueError, InputError) as exc:
                verdicts[key] = f"controller {r['controller']!r}: {exc}"
        if verdicts[key]:
            errors[i] = verdicts[key]


def _row(run: dict, key: str, seed, kpis: dict | None, error: str | None) -> dict:
    row = {"run_id": key}
    row.update({k: (list(v) if isinstance(v, tuple) else v) for k, v in run.items()})
    row["road_seed"] = seed
    row["status"] = "ok" if error is None else "failed"
    row["error"] = error or ""
    doubt = assess(kpis or {})
    row["doubt"], row["doubt_reasons"] = doubt.level, doubt.reasons_text
    for k in kpi_columns():
        row[k] = math.nan if kpis is None else kpis.get(k, math.nan)
    return row
