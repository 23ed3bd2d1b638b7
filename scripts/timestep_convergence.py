"""KPIs converged in the time step: the default step against a Richardson-extrapolated limit.

Runs the default comparison's eight scenarios (four Gerotek roads at 10 and 60 km/h) with
passive and UNS at the default physics step and at two finer ones (default 0.5, 0.25 and
0.125 ms; the driver, checks and the 1 ms control step keep their rates in time), and prints
per run and KPI the value at each step, the observed order of convergence ``p = log2(|f1 −
f2| / |f2 − f3|)`` from the three, the limit extrapolated from the two finest ``f* = f3 +
(f3 − f2) / (2^p − 1)`` and the default step's error ``(f1 − f*) / f*``. Where the three do
not show an order (the two increments differ in sign, or one is zero to the digits a KPI
has) the extrapolation takes p = 1, the most cautious a first-order scheme allows.

Tolerances: VDV_v, VDV_ms and σ_Fz within 0.5 %, a_peak within 1.5 % (a single sample, the
largest of the run, so it moves with where a step falls on the peak). Exits 1 if any run's
error exceeds its tolerance.

    python scripts/timestep_convergence.py [--steps 5e-4 2.5e-4 1.25e-4] [--controllers …]
        [--roads …] [--speeds …] [--jobs N]
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

from unsprung.car.config import SimConfig
from unsprung.study.compare import DEFAULT_ROADS, DEFAULT_SPEEDS, CompareSettings, run_compare

#: KPI → tolerance on the default step's relative error against the extrapolated limit.
TOLERANCES = {"vdv_v": 5e-3, "vdv_ms": 5e-3, "sigma_fz": 5e-3, "a_peak": 1.5e-2}
#: A KPI whose two increments are both below this share of its value shows no order.
FLAT = 1e-7


def richardson(f1: float, f2: float, f3: float, ratio: float = 2.0) -> tuple[float, float]:
    """The extrapolated limit and the observed order of three values at steps h, h/r, h/r².

    Returns ``(limit, order)``; ``order`` is NaN where the values show none, and the limit is
    then the first-order extrapolation of the two finest.
    """
    d1, d2 = f1 - f2, f2 - f3
    scale = max(abs(f1), abs(f2), abs(f3), 1e-300)
    if abs(d1) <= FLAT * scale and abs(d2) <= FLAT * scale:
        return f3, math.inf  # the same to its digits at every step
    if d1 * d2 <= 0.0 or d2 == 0.0:
        return f3 + d2 / (ratio - 1.0), math.nan
    order = math.log(abs(d1 / d2)) / math.log(ratio)
    p = order if order >= 0.5 else 1.0  # below half an order: no convergence seen, be cautious
    return f3 + (f3 - f2) / (ratio**p - 1.0), order


def at_step(timestep: float) -> SimConfig:
    """The default set-up at ``timestep`` (driver, checks and control at their rates)."""
    return SimConfig().at_timestep(timestep)


def kpi_rows(steps, roads, speeds, controllers, jobs, out: Path) -> dict[float, dict]:
    """Each step's runs: ``{step: {(road, speed, controller): row}}``."""
    rows = {}
    for step in steps:
        t = time.perf_counter()
        settings = CompareSettings(
            roads=roads, speeds=speeds, controllers=controllers, out=out / f"{step:g}",
            rrd=False, config=at_step(step), jobs=jobs,
        )  # fmt: skip
        result = run_compare(settings)
        print(f"{step * 1e3:g} ms: {len(result.rows)} runs in {time.perf_counter() - t:.0f} s",
              file=sys.stderr, flush=True)  # fmt: skip
        rows[step] = {(r["road"], r["speed_kmh"], r["controller"]): r for r in result.rows}
    return rows


def table(rows: dict[float, dict], steps) -> tuple[list[str], int]:
    """The printed table and the number of (run, KPI) over their tolerance."""
    h1, h2, h3 = steps
    ratio = h1 / h2
    head = (f"{'run':<34} {'KPI':<9}" + "".join(f"{s * 1e3:>10g} ms" for s in steps)
            + f"{'limit':>12} {'error':>8} {'order':>6}")  # fmt: skip
    lines, over = [head, "-" * len(head)], 0
    for case, row1 in rows[h1].items():
        road, speed, law = case
        name = f"{road.removeprefix('gerotek_')} {speed:g} km/h {law}"
        if any(rows[h][case]["status"] != "ok" for h in steps):
            lines.append(f"{name:<34} failed: {row1['error'] or 'at a finer step'}")
            over += 1
            continue
        for key, tol in TOLERANCES.items():
            f = [rows[h][case][key] for h in steps]
            limit, order = richardson(*f, ratio=ratio)
            error = (f[0] - limit) / limit if limit else 0.0
            flag = " !" if abs(error) > tol else ""
            over += bool(flag)
            lines.append(f"{name:<34} {key:<9}" + "".join(f"{v:13.6g}" for v in f)
                         + f"{limit:12.6g} {100 * error:+7.3f}% {order:6.2f}{flag}")  # fmt: skip
    return lines, over


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--steps", nargs=3, type=float, default=[5e-4, 2.5e-4, 1.25e-4], metavar="S",
        help="the default step and two finer ones, each half the one before",
    )  # fmt: skip
    ap.add_argument("--roads", nargs="+", default=list(DEFAULT_ROADS))
    ap.add_argument("--speeds", nargs="+", type=float, default=list(DEFAULT_SPEEDS))
    ap.add_argument("--controllers", nargs="+", default=["passive", "uns"])
    ap.add_argument("--jobs", type=int, default=None, help="worker processes (default: cores)")
    ap.add_argument("--out", type=Path, default=None, help="where the runs write (default: tmp)")
    args = ap.parse_args(argv)
    steps = sorted(args.steps, reverse=True)
    out = args.out or Path(tempfile.mkdtemp(prefix="timestep_convergence_"))
    rows = kpi_rows(steps, args.roads, args.speeds, args.controllers, args.jobs, out)
    lines, over = table(rows, steps)
    print("\n".join(lines))
    tol = ", ".join(f"{k} {100 * v:g} %" for k, v in TOLERANCES.items())
    print(f"\n{'FAIL' if over else 'ok'}: {over} (run, KPI) over tolerance ({tol})")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
