"""The comparison: roads × speeds × controllers, batched per speed, with its outputs.

:func:`run_compare` checks every name first (roads, speeds, controllers, vehicle, seeds,
calibration), then runs its batches — road realisations at one speed with every controller
— on the Dask engine (:mod:`unsprung.study.sweep.engine`; ``jobs=1`` in this process). After
each batch it rewrites, atomically (an interrupt leaves the completed outputs whole),
``kpis.csv``, ``results.json``, ``summary.md`` and ``report.html``, draws the figures of
the cases whose runs are all in (the overview after the last batch), and the workers write
each run's recording ``runs/<road>_<speed>_<controller>.rrd`` (first seed only). With
``seeds`` every road runs with that many random-layer seeds, every controller on the same
ones (:mod:`unsprung.study.ensemble`). A run that fails keeps its row with the reason; the
others go on.
"""

from __future__ import annotations

import functools
import math
import os
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TextIO

from unsprung.car.plant import check_road_fits
from unsprung.car.simulate import Case, SimConfig, check_speed, simulate_cases
from unsprung.car.vehicle import build_car
from unsprung.control.registry import canonical_law_name, get_law
from unsprung.errors import InputError
from unsprung.fileio import ensure_dir, write_bytes, write_json, write_text
from unsprung.road.variant import RoadVariant, built
from unsprung.study.calibration import calibration
from unsprung.study.columns import CSV_COLUMNS, ROW_KEYS, RunResult, StudyFacts
from unsprung.study.progress import StudyProgress
from unsprung.study.provenance import versions
from unsprung.study.report.figures import signals_png
from unsprung.study.report.signals import run_signals
from unsprung.study.sweep.engine import Task as EngineTask
from unsprung.study.sweep.engine import (
    cluster,
    progress_events,
    progress_topic,
    run_tasks,
    worker_reporter,
)
from unsprung.study.thesis import DEFAULT_CONTROLLERS, DEFAULT_ROADS, DEFAULT_SPEEDS
from unsprung.tables import csv_text

MAX_SEEDS = 100
#: Road realisations per task when there are more than the workers need (20 cars a task).
ROADS_PER_TASK = 4


@dataclass
class CompareSettings:
    """What to compare and where to write it."""

    roads: Sequence[str] = DEFAULT_ROADS
    speeds: Sequence[float] = DEFAULT_SPEEDS
    controllers: Sequence[str] = DEFAULT_CONTROLLERS
    vehicle: str = "iwm"
    out: Path = Path("results")
    rrd: bool = True
    config: SimConfig = field(default_factory=SimConfig)
    jobs: int | None = None  # worker processes; None: one per CPU
    seeds: int | None = None  # random-layer seeds per road; None: each road file's own
    calibration: str | None = None  # a named set-up of the roads and car (CALIBRATIONS)


@dataclass
class CompareResult:
    rows: list[RunResult]
    out: Path
    wall_time_s: float
    sim_steps: int
    files: dict[str, int]  # name → bytes


def validate(settings: CompareSettings) -> tuple[list, object]:
    """Check every name before the first run; return the loaded roads and the compiled car.

    Raises
    ------
    InputError
        Naming the first bad road, speed, controller or vehicle.
    """
    from unsprung.road import load_road

    if not settings.roads or not settings.speeds or not settings.controllers:
        raise InputError("compare needs at least one road, one speed and one controller")
    for speed in settings.speeds:
        check_speed(speed)
    names = [c if isinstance(c, str) else getattr(c, "name", repr(c)) for c in settings.controllers]
    for c in settings.controllers:
        if isinstance(c, str):  # the API also takes controller factories (see simulate)
            get_law(c)
    if len(set(names)) != len(names):
        raise InputError(f"a controller is listed twice: {', '.join(names)}")
    seeds = settings.seeds
    if seeds is not None and (
        isinstance(seeds, bool) or not isinstance(seeds, int) or not 1 <= seeds <= MAX_SEEDS
    ):
        raise InputError(f"seeds must be a whole number in [1, {MAX_SEEDS}], got {seeds!r}")
    # a named variant, or a model file that has every part (with the calibration's changes)
    cal = calibration(settings.calibration)
    _, info = build_car(None, settings.vehicle, params=cal.get("vehicle") or None)
    roads = [load_road(name) for name in settings.roads]
    for road in roads:
        check_road_fits(road, info)  # wide enough, and a run-up before the scored section
    return roads, info


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _write_tables(
    settings: CompareSettings,
    rows: list[RunResult],
    facts: StudyFacts,
    changed: set | None = None,
    overview: bool = True,
) -> None:
    from unsprung.study.ensemble import seed_means
    from unsprung.study.report.figures import write_figures
    from unsprung.study.report.html import to_html
    from unsprung.study.report.summary import render_summary, study_findings

    out = settings.out
    write_text(out / "kpis.csv", csv_text(CSV_COLUMNS, rows))
    doc = {
        "rows": [{k: _json_value(v) for k, v in r.items()} for r in rows],
        # the thesis's better/worse-than-passive findings, one per law × scenario × KPI
        "findings": [{k: _json_value(v) for k, v in f.items()} for f in study_findings(rows)],
        "versions": facts.versions,
        "settings": {
            "roads": list(settings.roads),
            "speeds_kmh": list(settings.speeds),
            "controllers": [r for r in dict.fromkeys(r["controller"] for r in rows)],
            "vehicle": settings.vehicle,
            "seeds": settings.seeds,
            "calibration": facts.calibration or None,
            "recordings": settings.rrd,
            "sim_config": asdict(settings.config),
        },
        **facts.to_json(),
    }
    write_json(out / "results.json", doc)
    summary = render_summary(rows, settings, facts)
    write_text(out / "summary.md", summary)
    means = seed_means(rows, ROW_KEYS)
    write_figures(means, out, changed, overview)
    if overview:  # the report once, after the last batch's figures, which it embeds
        write_text(out / "report.html", to_html(summary, out, "unsprung: full-car comparison"))


@dataclass(frozen=True)
class RoadRun:
    """A road realisation of the comparison: its variant, seed, and whether to record it."""

    variant: object  # unsprung.road.variant.RoadVariant
    seed: int | None
    record: bool
    index: int = 0  # which of the road's seeds: 0 is the file's own


@dataclass(frozen=True)
class Task:
    """A batch of the comparison: some road realisations at one speed, every controller."""

    speed_kmh: float
    roads: tuple  # RoadRun
    cost: float  # relative cost, for scheduling the longest first


def road_runs(settings: CompareSettings) -> list[RoadRun]:
    """Every road realisation: each road's own seed, or ``settings.seeds`` seeds from it
    (the file's seed, +1, +2 …); a road without a random layer (CRG) runs once. Only the
    first seed of each road is recorded."""
    from unsprung.road.variant import applicable

    cal = calibration(settings.calibration)
    out = []
    for name in settings.roads:
        spec = RoadVariant(str(name)).spec()
        random = spec.roughness is not None
        n = settings.seeds if (settings.seeds and random) else 1
        changes = {}
        if cal:
            changes["overrides"] = applicable(str(name), tuple(cal.get("road", {}).items()))
            if random:
                changes["psd_convention"] = cal.get("psd_convention", "one-sided-cpm")
                changes["a_scale"] = float(cal.get("psd_a_scale", 1.0))
                changes["n_offset"] = float(cal.get("psd_n_offset", 0.0))
        for k in range(n):
            seed = spec.seed + k if random else None
            chosen = seed if settings.seeds and random else None
            out.append(RoadRun(RoadVariant(str(name), chosen, **changes), seed, k == 0, k))
    return out


def plan_tasks(runs: Sequence[RoadRun], lengths: dict, speeds: Sequence[float], jobs: int):
    """Split the comparison into batches: per speed, the road realisations shared out.

    Every car of a batch shares its Python cost per step, so batches are as large as the
    worker processes allow (up to :data:`ROADS_PER_TASK` realisations, so that seed
    ensembles still spread over the workers); slow (low-speed) batches run first.
    """
    tasks = []
    for speed in speeds:
        chunks = min(len(runs), max(jobs, math.ceil(len(runs) / ROADS_PER_TASK)))
        for c in range(chunks):
            members = tuple(runs[i] for i in range(c, len(runs), chunks))
            cost = sum(lengths[m.variant.road] for m in members) / speed
            tasks.append(Task(speed, members, cost))
    return sorted(tasks, key=lambda t: -t.cost)


def run_task(task: Task, controllers, vehicle, config, runs_dir, progress=None, loaded=None):
    """Run one batch (in this process or a worker): its KPI rows, steps and crossovers.

    ``loaded`` maps variants to roads already built (in this process); workers build theirs.
    """
    loaded = loaded or {}
    # one Road object per realisation, shared by its cars and their recordings
    roads = [loaded.get(r.variant) or built(r.variant) for r in task.roads]
    cases = [Case(road, task.speed_kmh, c) for road in roads for c in controllers]
    meta = [r for r in task.roads for _ in controllers]
    vehicle, params = vehicle if isinstance(vehicle, tuple) else (vehicle, None)
    runs = simulate_cases(cases, vehicle, config, progress, vehicle_params=params)
    rows, crossovers, steps, signals = [], {}, 0, {}
    for run, case, rr in zip(runs, cases, meta, strict=True):
        steps += run.steps
        rows.append(RunResult.of_run(run, rr.seed))
        if run.crossovers_hz is not None:
            crossovers[run.controller] = _json_crossovers(run.crossovers_hz)
        if rr.record:  # the first seed of each road: its recording and the report's plots
            signals.setdefault((run.road, run.speed_kmh), {})[run.controller] = run_signals(run)
            if runs_dir is not None:
                _record(run, case.road, runs_dir)
        run.release_trace()
    # each recorded case's time histories and spectra, drawn here (in the worker, while the
    # main process writes the tables of the batches before): every controller of a road
    # realisation runs in one batch
    pngs = {case: signals_png(*case, by_controller) for case, by_controller in signals.items()}
    return rows, steps, crossovers, {case: png for case, png in pngs.items() if png}


def _ordered(rows: list[RunResult], roads: list, settings: CompareSettings) -> list[RunResult]:
    """Rows in the order road, speed, controller of the settings (whatever ran first)."""
    road_rank = {r.name: i for i, r in enumerate(roads)}
    speed_rank = {float(s): i for i, s in enumerate(settings.speeds)}
    names = [c if isinstance(c, str) else getattr(c, "name", "") for c in settings.controllers]
    ctrl_rank = {n: i for i, n in enumerate(names)}

    def key(r):
        return (
            road_rank.get(r["road"], 0),
            speed_rank.get(float(r["speed_kmh"]), 0),
            ctrl_rank.get(r["controller"], len(names)),
            r["seed"] if r["seed"] is not None else -1,
        )

    return sorted(rows, key=key)


def run_compare(settings: CompareSettings, progress: TextIO | None = None) -> CompareResult:
    """Run the comparison and write its outputs (see the module docstring).

    Batches run on ``settings.jobs`` single-threaded Dask workers (each writes its runs'
    recordings); the tables are rewritten whenever a batch completes. With ``progress`` (a
    stream, e.g. ``sys.stderr``) a first line says what runs, then the runs done, car-steps
    per second and an ETA follow the batches as they run (:class:`StudyProgress`).
    """
    # laws by their registered names (UNS is uns), so every table keys on one spelling
    names = [canonical_law_name(c) if isinstance(c, str) else c for c in settings.controllers]
    settings = replace(settings, controllers=names)
    roads, car = validate(settings)
    out = ensure_dir(settings.out)
    runs_dir = ensure_dir(out / "runs") if settings.rrd else None
    jobs = max(1, settings.jobs or os.cpu_count() or 1)
    realisations = road_runs(settings)
    lengths = {str(name): road.length_m for name, road in zip(settings.roads, roads, strict=True)}
    tasks = plan_tasks(realisations, lengths, settings.speeds, jobs)
    n_runs = len(realisations) * len(settings.controllers) * len(settings.speeds)
    bar = None
    if progress is not None:
        bar = StudyProgress(n_runs, {i: t.cost for i, t in enumerate(tasks)}, progress)
        bar.start(
            f"compare: {_count(n_runs, 'run')} in {_count(len(tasks), 'batch')} on"
            f" {_count(jobs, 'worker')}; the first progress arrives as the batches start"
        )
    # in this process the roads validated above serve the files' own seeds
    loaded = {RoadVariant(str(n)): r for n, r in zip(settings.roads, roads, strict=True)}
    rows: list[RunResult] = []
    facts = StudyFacts(
        jobs=jobs, seeds=settings.seeds, calibration=calibration(settings.calibration), car=car,
        versions=versions(),
    )  # fmt: skip
    t0 = time.perf_counter()

    # rows a case (road, speed) has when all its seeds and controllers are in
    expected: dict = {}
    for task in tasks:
        for r in task.roads:
            key = (r.variant.spec().name, task.speed_kmh)
            expected[key] = expected.get(key, 0) + len(settings.controllers)
    merged = {"tasks": 0}

    def merge(i, result):
        task = tasks[i]
        task_rows, steps, crossovers, signal_pngs = result
        for (road, speed), png in signal_pngs.items():
            write_bytes(out / f"fig_{road}_{speed:g}_signals.png", png)
        rows[:] = _ordered(rows + task_rows, roads, settings)
        facts.crossovers_hz.update(crossovers)
        facts.sim_steps += steps
        facts.wall_time_s = time.perf_counter() - t0
        merged["tasks"] += 1
        # the tables after every batch; a case's figures once all its runs are in (while the
        # workers go on with the rest), the overview after the last batch
        touched = {(r["road"], r["speed_kmh"]) for r in task_rows}
        count = {c: sum((r["road"], r["speed_kmh"]) == c for r in rows) for c in touched}
        complete = {c for c in touched if count[c] >= expected.get(c, 0)}
        last = merged["tasks"] == len(tasks)
        _write_tables(settings, rows, facts, complete, overview=last)
        if bar:
            bar.finished(i, _task_label(task), len(task_rows), steps)

    def running(i, share, car_steps):
        if bar:
            bar.batch(i, _task_label(tasks[i]), share, car_steps)

    cal = facts.calibration
    vehicle = (settings.vehicle, cal.get("vehicle") or None)
    tyre = {k: cal[k] for k in ("tyre", "envelope_scale") if k in cal}
    config = replace(settings.config, **tyre) if tyre else settings.config
    args = (settings.controllers, vehicle, config, runs_dir)
    try:
        if jobs == 1:
            for i, task in enumerate(tasks):
                report = functools.partial(running, i)
                merge(i, run_task(task, *args, progress=report, loaded=loaded))
        else:
            _run_on_workers(tasks, args, jobs, merge, running)
    finally:
        if bar:
            bar.close()
    files = {p.name: p.stat().st_size for p in sorted(out.glob("*")) if p.is_file()}
    if runs_dir is not None:
        files.update({f"runs/{p.name}": p.stat().st_size for p in sorted(runs_dir.glob("*.rrd"))})
    return CompareResult(rows, out, time.perf_counter() - t0, facts.sim_steps, files)


def _run_on_workers(tasks, args, jobs, merge, running) -> None:
    """The batches on ``jobs`` worker processes, each reporting its progress as it runs;
    ``merge(i, result)`` as batch i's result arrives."""
    # one MuJoCo thread per worker process: the workers are the parallelism
    controllers, vehicle, config, runs_dir = args
    config = replace(config, nthread=1)
    topic = progress_topic()
    engine_tasks = [
        EngineTask(run_reported_task, (topic, i, task, controllers, vehicle, config, runs_dir),
                   _task_label(task), task.cost)
        for i, task in enumerate(tasks)
    ]  # fmt: skip
    index = {id(t): i for i, t in enumerate(engine_tasks)}
    with cluster(workers=jobs) as client, progress_events(client, topic, running):
        lost = run_tasks(client, engine_tasks, lambda t, result: merge(index[id(t)], result))
    if lost:
        task, exc = lost[0]
        raise RuntimeError(f"{task.label}: {type(exc).__name__}: {exc}")


def run_reported_task(topic: str, key: int, task: Task, *args):
    """:func:`run_task` in a Dask worker, its progress sent on ``topic`` as ``key``."""
    return run_task(task, *args, progress=worker_reporter(topic, key))


def _count(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural but for one (``1 batch``, ``2 batches``)."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}{'es' if noun.endswith('ch') else 's'}"


def _task_label(task: Task) -> str:
    names = list(dict.fromkeys(Path(r.variant.road).stem for r in task.roads))
    index = sorted({r.index for r in task.roads})
    seeds = f" (seed +{', +'.join(map(str, index))})" if index != [0] else ""
    return f"{task.speed_kmh:g} km/h on {', '.join(names)}{seeds}"


def _json_crossovers(table) -> list[list[float | None]]:
    return [[float(f) if math.isfinite(f) else None for f in row] for row in table]


def _record(run, road, runs_dir: Path) -> None:
    from unsprung.record import write_recording

    name = f"{run.road}_{run.speed_kmh:g}_{run.controller}.rrd"
    write_recording(run, road, runs_dir / name)
