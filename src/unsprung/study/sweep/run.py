"""``unsprung sweep``: run a sweep spec on the distributed engine and write its table.

:func:`run_sweep` plans the runs not yet in ``OUT/runs.parquet`` (all of them unless
resuming) into batches (:func:`unsprung.study.sweep.spec.plan_batches`), runs them on a
Dask cluster (:mod:`unsprung.study.sweep.engine`) and rewrites the table whole after each batch,
so an interrupt leaves every finished row and ``--resume`` runs only the missing ones. Rows
are kept in the spec's order whatever order the batches finish in, so a resumed sweep
writes the same table as an uninterrupted one.
"""

from __future__ import annotations

import platform
from dataclasses import dataclass, field
from pathlib import Path

from unsprung.errors import InputError
from unsprung.fileio import ensure_dir, write_json
from unsprung.study.columns import DOUBT_COLUMNS
from unsprung.study.progress import StudyProgress
from unsprung.study.sweep.batch import kpi_columns, run_batch
from unsprung.study.sweep.engine import (
    SWEEP_WORKER_ENV,
    Task,
    cluster,
    progress_events,
    progress_topic,
    run_tasks,
)
from unsprung.study.sweep.spec import Sweep, plan_batches, road_variant, run_id
from unsprung.study.sweep.table import PARQUET, RunTable


@dataclass
class SweepResult:
    """What a sweep did: rows in the table, rows run now, tasks lost, where it wrote."""

    table: RunTable
    ran: int
    skipped: int
    lost: list = field(default_factory=list)  # (label, error text) of tasks that failed

    @property
    def failed_rows(self) -> list[dict]:
        return [r for r in self.table.rows.values() if r["status"] != "ok"]


def columns(sweep: Sweep) -> list[str]:
    """The table's columns: run id, every field of a run, then status and KPIs."""
    fields = list(sweep.runs[0])
    return ["run_id", *fields, "road_seed", "status", "error", *DOUBT_COLUMNS, *kpi_columns()]


def _road_length(sweep: Sweep):
    memo = {}

    def length(run: dict) -> float:
        v = road_variant(run, sweep.path)
        if v not in memo:
            spec = v.spec()
            memo[v] = (spec.length_m or 200.0) + spec.lead_in_m + spec.run_out_m
        return memo[v]

    return length


def run_sweep(
    sweep: Sweep,
    out: Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    retry_failed: bool = False,
    progress: bool = True,
) -> SweepResult:
    """Run ``sweep`` into ``out`` (see the module docstring).

    Raises
    ------
    InputError
        ``out`` holds a table and ``resume`` is not set, or the table is not a sweep's.
    """
    out = Path(out)
    if (out / PARQUET).exists() and not resume:
        raise InputError(
            f"{out / PARQUET} exists: --resume to run the missing rows, or another --out"
        )
    table = RunTable(out, columns(sweep))
    if resume:
        table.load()
        if retry_failed:  # a failed row is run again (after a fix, say)
            table.rows = {k: r for k, r in table.rows.items() if r["status"] == "ok"}
    order = [run_id(r) for r in sweep.runs]
    table.keep(order)
    todo = [r for r, key in zip(sweep.runs, order, strict=True) if key not in table.rows]
    result = SweepResult(table, ran=0, skipped=len(sweep.runs) - len(todo))
    if not todo:
        ensure_dir(out)
        _write_meta(sweep, out)
        table.write()
        return result
    length = _road_length(sweep)
    batches = plan_batches(todo, sweep.batch_size, length)
    # relative road files are found beside the spec: the workers get its absolute path
    where = str(sweep.path.resolve())
    topic = progress_topic()
    tasks = [
        Task(run_batch, (list(b.runs), where, 1, (topic, i)), _label(b.runs), b.cost)
        for i, b in enumerate(batches)
    ]
    index = {id(t): i for i, t in enumerate(tasks)}
    bar = None
    if progress:
        # (the command has announced the sweep: no first line here)
        bar = StudyProgress(len(todo), {i: t.cost for i, t in enumerate(tasks)})

    def arrived(task: Task, rows: list[dict]) -> None:
        table.add(rows)
        table.write()
        result.ran += len(rows)
        if bar:
            bar.finished(index[id(task)], task.label, len(rows))

    def running(i, share, car_steps):
        if bar:
            bar.batch(i, tasks[i].label, share, car_steps)

    try:
        # nothing is written before the cluster answers (an unreachable scheduler: one line)
        with (
            cluster(scheduler, workers, SWEEP_WORKER_ENV) as client,
            progress_events(client, topic, running),
        ):
            ensure_dir(out)
            _write_meta(sweep, out)
            lost = run_tasks(client, tasks, arrived)
    finally:
        if bar:
            bar.close()
    result.lost = [(task.label, f"{type(exc).__name__}: {exc}") for task, exc in lost]
    return result


def _label(runs) -> str:
    roads = list(dict.fromkeys(Path(str(r["road"])).stem for r in runs))
    names = ", ".join(roads[:2]) + (f" +{len(roads) - 2}" if len(roads) > 2 else "")
    return f"{names} at {runs[0]['speed_kmh']:g} km/h"


def _write_meta(sweep: Sweep, out: Path) -> None:
    from unsprung.study.provenance import versions

    write_json(
        out / "sweep.json",
        {
            "name": sweep.name,
            "spec": str(sweep.path),
            "digest": sweep.digest,
            "runs": len(sweep.runs),
            "axes": list(sweep.axes),
            "batch_size": sweep.batch_size,
            "host": platform.node(),
            "versions": versions(),
        },
    )
