"""The sweep engine's overhead and scaling, as ratios measured in one run.

A 200-run sweep (gerotek_fatigue at 60 km/h, 5 controllers × 40 road seeds, batches of 20
cars) is run three ways on this machine:

- through the engine (``run_sweep``: a Dask ``LocalCluster``, one worker per core),
- the same batches in a plain ``ProcessPoolExecutor`` of one process per core, with no
  scheduler at all: the baseline,
- through the engine with one worker.

Prints the wall times, ``engine / pool`` (target ≤ 1.10) and ``1 worker / 2 workers``
(target ≥ 1.8); ``--json`` prints them as one object::

    python scripts/bench_sweep.py [--runs 200] [--json]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import multiprocessing
import os
import sys
import tempfile
import time
from pathlib import Path

from unsprung.study.bench.sweep import bench_sweep_spec, warm_roads
from unsprung.study.sweep.batch import run_batch
from unsprung.study.sweep.run import run_sweep
from unsprung.study.sweep.spec import parse_sweep, plan_batches


def pool_wall(sweep, workers: int) -> float:
    batches = plan_batches(list(sweep.runs), sweep.batch_size)
    t0 = time.perf_counter()
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        futures = [pool.submit(run_batch, list(b.runs), None, 1) for b in batches]
        rows = [r for f in concurrent.futures.as_completed(futures) for r in f.result()]
    # every run comes back (a car that fails in its physics is a row too)
    assert len(rows) == len(sweep.runs)
    return time.perf_counter() - t0


def engine_wall(sweep, workers: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        result = run_sweep(sweep, Path(tmp), workers=workers, progress=False)
        wall = time.perf_counter() - t0
    assert result.ran == len(sweep.runs) and not result.lost
    return wall


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description="sweep engine overhead and scaling")
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    sweep = parse_sweep(bench_sweep_spec(args.runs), Path("bench.toml"))
    cores = os.cpu_count() or 1
    warm_roads(sweep)
    out = {"runs": len(sweep.runs), "cores": cores}
    out["pool_wall_s"] = pool_wall(sweep, cores)
    out["engine_wall_s"] = engine_wall(sweep, cores)
    out["engine_1_worker_wall_s"] = engine_wall(sweep, 1)
    out["ratio_engine_to_pool"] = out["engine_wall_s"] / out["pool_wall_s"]
    out["ratio_1_to_n_workers"] = out["engine_1_worker_wall_s"] / out["engine_wall_s"]
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:26s} {v:.3f}" if isinstance(v, float) else f"{k:26s} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
