"""Measure road generation, tyre envelope and cached-load times (not a test: it prints).

A 200 m × 4 m road at 2 cm × 2 cm (10 001 × 201 = 2.0e6 points): the bundled
``gerotek_potholes`` spec (roughness A 5.3e-5 m³, n 2.2 plus 15 potholes) with its scored
section shortened to 155 m so that lead-in + tapers + scored + run-out = 200 m, and the
envelope of a 0.31 m wheel. The cache goes to a fresh temporary directory, so the first
load really generates. Run: ``python scripts/bench_roads.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time

from unsprung.resources import roads_dir
from unsprung.road import build_road, envelope, read_spec


def _timed(fn, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="best of N (default 3)")
    parser.add_argument("--radius", type=float, default=0.31, help="wheel radius, m")
    args = parser.parse_args()

    spec = read_spec(roads_dir() / "gerotek_potholes.toml")
    spec = dataclasses.replace(
        spec, length_m=155.0, features=tuple(f for f in spec.features if max(f["x_m"]) < 154)
    )
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["UNSPRUNG_CACHE_DIR"] = tmp
        t_gen, road = _timed(lambda: build_road(spec, use_cache=False), args.repeat)
        t_env, _ = _timed(lambda: envelope(road.z, road.dx, road.dy, args.radius), args.repeat)
        t0 = time.perf_counter()
        first = build_road(spec)
        first.envelope(args.radius)
        t_first = time.perf_counter() - t0
        t_load, cached = _timed(lambda: build_road(spec), args.repeat)
        assert cached.from_cache
        t_cached_env, _ = _timed(lambda: build_road(spec).envelope(args.radius), args.repeat)
    ny, nx = road.z.shape
    print(f"road: {road.length_m:g} m × {road.width_m:g} m at {road.dx:g} × {road.dy:g} m,"
          f" {nx} × {ny} = {nx * ny:.3g} points; CPUs: {os.cpu_count()}")  # fmt: skip
    rows = [
        ("generate grid (no cache)", t_gen),
        (f"envelope R = {args.radius:g} m", t_env),
        ("first load + envelope, writing the cache", t_first),
        ("cached load (grid)", t_load),
        ("cached load (grid + envelope)", t_cached_env),
    ]
    for label, t in rows:
        print(f"  {label:<42} {t:7.3f} s")


if __name__ == "__main__":
    main()
