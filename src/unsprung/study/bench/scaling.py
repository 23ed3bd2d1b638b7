"""Throughput against batch size and worker processes: the figure behind the batching.

``unsprung bench --scaling`` runs, for each number of cars per batch (1 … 40) and each
number of worker processes (1, 2), that many worker processes at once, each stepping one
batch of cars through the closed loop (the default comparison's five laws in turn, on the
fatigue road's first 30 m at 60 km/h, one MuJoCo thread per process) and reports the
throughput in physics car-steps per second of the stepping loops (building the model and the road
grids is left out: it is per batch, not per step). It writes ``scaling.csv`` and
``scaling.png`` and returns the table.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from unsprung.fileio import ensure_dir, write_text
from unsprung.study.bench.limit import physics_steps

#: Cars per batch and worker processes the scaling bench measures.
CARS = (1, 2, 5, 10, 20, 40)
WORKERS = (1, 2)
#: The road piece each batch drives, m (from the scored start), and the speed, km/h.
WINDOW_M, SPEED_KMH = 30.0, 60.0

_CHILD = """
import json, sys
from unsprung.car.simulate import Case, SimConfig, simulate_cases
from unsprung.road import load_road
from unsprung.study.compare import DEFAULT_CONTROLLERS
n = int(sys.argv[1])
road = load_road("gerotek_fatigue").window(0.0, {window})
cases = [Case(road, {speed}, DEFAULT_CONTROLLERS[i % len(DEFAULT_CONTROLLERS)]) for i in range(n)]
sys.stdout.write("ready\\n"); sys.stdout.flush()
sys.stdin.readline()  # every worker starts stepping at once
runs = simulate_cases(cases, config=SimConfig(nthread=1))
print(json.dumps({{"steps": sum(r.steps for r in runs), "loop_s": runs[0].loop_wall_s}}))
"""


def _measure(cars: int, workers: int) -> dict:
    """``workers`` processes of ``cars`` cars each, started together: car-steps per second."""
    code = _CHILD.format(window=WINDOW_M, speed=SPEED_KMH)
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", code, str(cars)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        for _ in range(workers)
    ]
    for p in procs:  # built their models and grids
        if p.stdout.readline().strip() != "ready":
            raise RuntimeError("a scaling worker did not start")
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    results = []
    for p in procs:
        out, _ = p.communicate()
        if p.returncode:
            raise RuntimeError(f"a scaling worker failed (exit {p.returncode})")
        results.append(json.loads(out.strip().splitlines()[-1]))
    # a run's steps are its recorded rows, control steps: MuJoCo's are physics steps
    steps = physics_steps(sum(r["steps"] for r in results))
    wall = max(r["loop_s"] for r in results)  # the loops overlap; the last one ends it
    return {"cars": cars, "workers": workers, "car_steps": steps, "loop_wall_s": wall,
            "car_steps_per_s": steps / wall}  # fmt: skip


def run_scaling(out_dir: str | Path, progress=None) -> list[dict]:
    """Measure every (cars, workers) pair, write ``scaling.csv`` and ``scaling.png``."""
    out = ensure_dir(Path(out_dir))
    rows = []
    pairs = [(c, w) for w in WORKERS for c in CARS]
    for k, (cars, workers) in enumerate(pairs):
        rows.append(_measure(cars, workers))
        if progress:
            progress(f"{cars} cars × {workers} workers", (k + 1) / len(pairs))
    lines = ["cars,workers,car_steps,loop_wall_s,car_steps_per_s"]
    lines += [
        f"{r['cars']},{r['workers']},{r['car_steps']},{r['loop_wall_s']:.4f},"
        f"{r['car_steps_per_s']:.1f}"
        for r in rows
    ]
    write_text(out / "scaling.csv", "\n".join(lines) + "\n")
    _plot(rows, out / "scaling.png")
    return rows


def _plot(rows: list[dict], path: Path) -> None:
    from unsprung.fileio import write_bytes
    from unsprung.study.report.style import png_bytes, pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for workers in WORKERS:
        sel = [r for r in rows if r["workers"] == workers]
        ax.plot([r["cars"] for r in sel], [r["car_steps_per_s"] / 1e3 for r in sel], "o-",
                label=f"{workers} worker process{'es' if workers > 1 else ''}")  # fmt: skip
    ax.set_xscale("log")
    ax.set_xticks(CARS, [str(c) for c in CARS])
    ax.set_xlabel("cars per batch")
    ax.set_ylabel("throughput, thousand physics car-steps/s")
    ax.set_title("Closed-loop throughput (fatigue road, 60 km/h, 5 laws)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    write_bytes(path, png_bytes(fig, 150, tight_layout=True))
