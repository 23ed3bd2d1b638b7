"""The comparison: roads × speeds × controllers, batched per road and speed, with its outputs.

:func:`run_compare` checks every name first (roads, speeds, controllers, vehicle), then
runs one batch per speed (every road and controller) and after each batch rewrites —
atomically, so an interrupt leaves the completed outputs whole — ``kpis.csv``,
``results.json``, ``summary.md`` and the figures, and writes each run's recording
``runs/<road>_<speed>_<controller>.rrd``. A run that
fails keeps its row with the reason; the others go on.
"""

from __future__ import annotations

import csv
import io
import json
import math
import platform
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

from unsprung import __version__
from unsprung.control.registry import get_law
from unsprung.errors import InputError
from unsprung.fileio import ensure_dir, write_text
from unsprung.simulate import Case, SimConfig, check_speed, simulate_cases
from unsprung.vehicle import CORNERS, VEHICLES

DEFAULT_ROADS = (
    "gerotek_parallel_corrugations",
    "gerotek_angled_corrugations",
    "gerotek_potholes",
    "gerotek_fatigue",
)
DEFAULT_SPEEDS = (10.0, 60.0)
DEFAULT_CONTROLLERS = ("passive", "sh", "uns", "frs", "stft")

KPI_KEYS = ("a_peak", "vdv_v", "vdv_ms", "msdv", "aw_v", "sigma_fz", "e_c")
CORNER_KEYS = tuple(f"{q}_{c}" for q in ("sigma_fz", "e_c", "liftoff") for c in CORNERS)
RUN_KEYS = (
    "speed_mean_kmh",
    "speed_max_error_kmh",
    "speed_max_error_1s_kmh",
    "lateral_max_m",
    "sim_time_s",
    "wall_time_s",
)
CSV_COLUMNS = (
    "road",
    "speed_kmh",
    "controller",
    "vehicle",
    "status",
    "error",
    *KPI_KEYS,
    *CORNER_KEYS,
    *RUN_KEYS,
)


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


@dataclass
class CompareResult:
    rows: list[dict]
    out: Path
    wall_time_s: float
    sim_steps: int
    files: dict[str, int]  # name → bytes


def validate(settings: CompareSettings) -> list:
    """Check every name before the first run; return the loaded roads.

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
    if settings.vehicle not in VEHICLES:
        raise InputError(
            f"unknown vehicle {settings.vehicle!r}; choose one of: {', '.join(VEHICLES)}"
        )
    return [load_road(name) for name in settings.roads]


def run_row(run) -> dict:
    """One ``kpis.csv`` row of a run."""
    row = {
        "road": run.road,
        "speed_kmh": run.speed_kmh,
        "controller": run.controller,
        "vehicle": run.vehicle,
        "status": "ok" if run.ok else "failed",
        "error": "" if run.ok else str(run.error),
    }
    for key in (*KPI_KEYS, *CORNER_KEYS, *RUN_KEYS):
        row[key] = run.kpis.get(key, math.nan)
    if not run.ok:
        row["wall_time_s"] = run.wall_time_s
    return row


def _csv_text(rows: list[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.8g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


def versions() -> dict:
    """Software versions of this run."""
    import mujoco
    import numpy
    import scipy

    out = {
        "unsprung": __version__,
        "python": platform.python_version(),
        "mujoco": mujoco.__version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
    }
    try:
        import rerun

        out["rerun-sdk"] = rerun.__version__
    except ImportError:  # pragma: no cover - a runtime dependency
        pass
    return out


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _write_tables(settings: CompareSettings, rows: list[dict], extra: dict) -> None:
    from unsprung.report import render_summary, write_figures

    out = settings.out
    write_text(out / "kpis.csv", _csv_text(rows))
    doc = {
        "rows": [{k: _json_value(v) for k, v in r.items()} for r in rows],
        "versions": versions(),
        "settings": {
            "roads": list(settings.roads),
            "speeds_kmh": list(settings.speeds),
            "controllers": [r for r in dict.fromkeys(r["controller"] for r in rows)],
            "vehicle": settings.vehicle,
            "recordings": settings.rrd,
            "sim_config": asdict(settings.config),
        },
        **extra,
    }
    write_text(out / "results.json", json.dumps(doc, indent=2, allow_nan=False) + "\n")
    write_text(out / "summary.md", render_summary(rows, settings, extra))
    write_figures(rows, out)


def run_compare(
    settings: CompareSettings, progress: Callable[[str, float], None] | None = None
) -> CompareResult:
    """Run the comparison and write its outputs (see the module docstring).

    ``progress(label, fraction)`` is called during each batch and once at its end.
    """
    roads = validate(settings)
    out = ensure_dir(settings.out)
    runs_dir = ensure_dir(out / "runs") if settings.rrd else None
    rows: list[dict] = []
    t0 = time.perf_counter()
    steps = 0
    extra: dict = {"crossovers_hz": {}}
    # one batch per speed: every road and controller together (the model is the same for
    # every road), so the Python cost of a step is shared by all the cars of that speed
    for b, speed in enumerate(settings.speeds):
        label = f"[{b + 1}/{len(settings.speeds)}] {speed:g} km/h, {len(roads)} roads"

        def report(frac, label=label, b=b):
            if progress:
                progress(label, (b + frac) / len(settings.speeds))

        cases = [Case(road, speed, c) for road in roads for c in settings.controllers]
        runs = simulate_cases(cases, settings.vehicle, settings.config, report)
        for run, case in zip(runs, cases, strict=True):
            steps += run.trace.t.size
            rows.append(run_row(run))
            if run.crossovers_hz is not None:
                extra["crossovers_hz"][run.controller] = _json_crossovers(run.crossovers_hz)
            if runs_dir is not None:
                _record(run, case.road, runs_dir)
        extra["wall_time_s"] = time.perf_counter() - t0
        extra["sim_steps"] = steps
        _write_tables(settings, rows, extra)
        if progress:
            progress(label + " done", (b + 1) / len(settings.speeds))
    files = {p.name: p.stat().st_size for p in sorted(out.glob("*")) if p.is_file()}
    if runs_dir is not None:
        files.update({f"runs/{p.name}": p.stat().st_size for p in sorted(runs_dir.glob("*.rrd"))})
    return CompareResult(rows, out, time.perf_counter() - t0, steps, files)


def _json_crossovers(table) -> list[list[float | None]]:
    return [[float(f) if math.isfinite(f) else None for f in row] for row in table]


def _record(run, road, runs_dir: Path) -> None:
    from unsprung.record import write_recording

    name = f"{run.road}_{run.speed_kmh:g}_{run.controller}.rrd"
    write_recording(run, road, runs_dir / name)


def terminal_progress(stream=sys.stderr) -> Callable[[str, float], None]:
    """A progress bar on a terminal, plain lines otherwise."""
    tty = stream.isatty()
    last = {"label": None}

    def show(label: str, frac: float) -> None:
        if tty:
            bar = "#" * int(30 * frac)
            print(f"\r{label:52s} [{bar:30s}] {frac:6.1%}", end="", file=stream, flush=True)
            if label.endswith("done"):
                print(file=stream, flush=True)
        elif label.endswith("done") and label != last["label"]:
            print(f"{label} ({frac:.0%} of all)", file=stream, flush=True)
            last["label"] = label

    return show
