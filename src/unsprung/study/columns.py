"""A run's result as every study output reads it: its row of KPIs, per-corner values and run
checks (``kpis.csv``, ``results.json``, sweep tables), whether it is physically doubtful, and
the differences between two studies' rows.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from unsprung.car.vehicle import CORNERS
from unsprung.metrics.doubt import Doubt, assess
from unsprung.metrics.quantities import KPIS, RUN_CHECKS, SEAT_KEYS

#: The thesis's ride metrics, per wheel values and run checks: the keys of
#: :mod:`unsprung.metrics.quantities`, in its order.
KPI_KEYS = tuple(q.key for q in KPIS)
CORNER_KEYS = tuple(f"{q.key}_{c}" for q in (*KPIS, *RUN_CHECKS) if q.per_wheel for c in CORNERS)
RUN_KEYS = tuple(q.key for q in RUN_CHECKS if not q.per_wheel)
#: Every value of a run's row beyond its names: KPIs, per-corner values, the seats' ISO
#: 2631-1 values, run checks.
ROW_KEYS = (*KPI_KEYS, *CORNER_KEYS, *SEAT_KEYS, *RUN_KEYS)
CSV_COLUMNS = (
    "road",
    "seed",
    "speed_kmh",
    "controller",
    "vehicle",
    "status",
    "error",
    "doubt",
    "doubt_reasons",
    *KPI_KEYS,
    *CORNER_KEYS,
    *SEAT_KEYS,
    *RUN_KEYS,
)
#: Identity of a run within a study.
IDENTITY = ("road", "seed", "speed_kmh", "controller", "vehicle")
#: The columns of a run's doubt (:mod:`unsprung.metrics.doubt`): its level and reasons.
DOUBT_COLUMNS = ("doubt", "doubt_reasons")


@dataclass(frozen=True, eq=False)
class RunResult(Mapping):
    """One run of a study, built once where the run ends and read by every output.

    A read-only mapping of the ``kpis.csv`` columns (``result["vdv_v"]``, ``result.get``), so
    a table of results and a table of their seed means read alike.

    Attributes
    ----------
    road, seed, speed_kmh, controller, vehicle
        The run's identity (``seed``: its road's random-layer seed, None for a measured road).
    error : str
        Why the run failed; empty when it ran to its end.
    values : Mapping[str, float]
        Every value of :data:`ROW_KEYS` (NaN where the run has none, as a failed run).
    """

    road: str
    seed: int | None
    speed_kmh: float
    controller: str
    vehicle: str
    error: str = ""
    values: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def of_run(cls, run, seed: int | None = None) -> RunResult:
        """The result of a finished :class:`unsprung.car.trace.Run`."""
        values = {key: run.kpis.get(key, math.nan) for key in ROW_KEYS}
        if not run.ok:
            values["wall_time_s"] = run.wall_time_s  # a failed run still took its time
        error = "" if run.ok else str(run.error)
        return cls(run.road, seed, run.speed_kmh, run.controller, run.vehicle, error, values)

    @property
    def ok(self) -> bool:
        return not self.error

    @property
    def status(self) -> str:
        return "ok" if self.ok else "failed"

    @functools.cached_property
    def doubt(self) -> Doubt:
        """How far the run's KPIs can be trusted: :func:`unsprung.metrics.doubt.assess`
        (once: the tables are rewritten after every batch, two columns each time)."""
        return assess(self.values)

    def row(self) -> dict:
        """The plain row: identity, status, error, then every value (``kpis.csv``'s order)."""
        return {key: self[key] for key in CSV_COLUMNS}

    def __getitem__(self, key: str):
        if key in IDENTITY or key in ("status", "error"):
            return getattr(self, key)
        if key == "doubt":
            return self.doubt.level
        if key == "doubt_reasons":
            return self.doubt.reasons_text
        return self.values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(CSV_COLUMNS)

    def __len__(self) -> int:
        return len(CSV_COLUMNS)


@dataclass
class StudyFacts:
    """What a comparison knows besides its rows, kept up to date as its batches come in.

    Attributes
    ----------
    crossovers_hz : dict
        Controller → its corners' SH/UNS crossovers (a list per corner, None where absent).
    sim_steps : int
        Car-steps simulated so far.
    jobs : int
        Worker processes.
    seeds : int or None
        Road realisations per road (None: each road file's own seed).
    calibration : dict
        The named calibration's changes (empty without one).
    wall_time_s : float
        Wall time since the first batch started, s.
    car : CarInfo or None
        The car as compiled once for the comparison (with the calibration's changes): the
        report reads its masses, springs and dampers here instead of compiling it again.
    versions : dict
        The software the results are made with (``results.json`` has them beside the rows;
        the report names them).
    """

    crossovers_hz: dict = field(default_factory=dict)
    sim_steps: int = 0
    jobs: int = 1
    seeds: int | None = None
    calibration: dict = field(default_factory=dict)
    wall_time_s: float = math.nan
    car: object = None  # unsprung.car.vehicle.CarInfo
    versions: dict = field(default_factory=dict)  # unsprung.study.provenance.versions()

    def to_json(self) -> dict:
        """The facts ``results.json`` records after its settings (the versions go before them;
        the compiled car stays out)."""
        return {
            "crossovers_hz": self.crossovers_hz,
            "sim_steps": self.sim_steps,
            "jobs": self.jobs,
            "seeds": self.seeds,
            "calibration": self.calibration,
            "wall_time_s": self.wall_time_s,
        }


def doubt_of(row: Mapping) -> Doubt:
    """The doubt of a row: a :class:`RunResult`'s own, else assessed from the row's values (a
    seed mean, a row read back from ``kpis.csv``)."""
    return row.doubt if isinstance(row, RunResult) else assess(row)


#: Values of a row that are not physics: how long a run took.
TIMING_KEYS = ("sim_time_s", "wall_time_s")


def largest_differences(rows_a: list[dict], rows_b: list[dict]) -> dict[str, tuple[float, tuple]]:
    """The largest relative difference of each value between two sets of rows of one study.

    Rows are matched by (road, seed, speed, controller, vehicle); the difference of two values
    is ``|a − b| / max(|a|, |b|)`` (0 where they are equal, NaN included). Timings are left out.

    Returns
    -------
    dict
        Key → (largest relative difference, the row's identity) over the rows of both.

    Raises
    ------
    ValueError
        If the two sets do not hold the same runs.
    """

    def ident(row):
        return tuple(row.get(k) for k in ("road", "seed", "speed_kmh", "controller", "vehicle"))

    a = {ident(r): r for r in rows_a}
    b = {ident(r): r for r in rows_b}
    if a.keys() != b.keys():
        missing = sorted(map(str, a.keys() ^ b.keys()))
        raise ValueError(f"the two studies differ in their runs, e.g. {missing[0]}")
    worst: dict[str, tuple[float, tuple]] = {}
    for case, row in a.items():
        for key in ROW_KEYS:
            x, y = row.get(key), b[case].get(key)
            if key in TIMING_KEYS or not isinstance(x, int | float) or isinstance(x, bool):
                continue
            if x == y or (x != x and y != y):  # equal, or both NaN
                rel = 0.0
            elif y is None or y != y or x != x:
                rel = float("inf")
            else:
                rel = abs(x - y) / max(abs(x), abs(y))
            if rel >= worst.get(key, (-1.0,))[0]:
                worst[key] = (rel, case)
    return worst


def difference_table(worst: dict[str, tuple[float, tuple]]) -> str:
    """:func:`largest_differences` as a text table, largest first."""
    lines = [f"{'KPI':28s} {'worst relative difference':>26s}  case"]
    for key, (rel, case) in sorted(worst.items(), key=lambda kv: -kv[1][0]):
        road, seed, speed, controller, _ = case
        lines.append(f"{key:28s} {rel:26.2e}  {road} {speed:g} km/h {controller}")
    return "\n".join(lines)
