"""A step of the default comparison, timed against another revision in alternating rounds.

Extracts ``REV`` from this repository's history (``git archive``) into a temporary
directory and, in rounds, times in a fresh process first that revision and then the
working tree on the same work: the default comparison's 40 runs (four Gerotek roads at 10
and 60 km/h, five laws), one ``simulate_batch`` per scenario as its workers run them, no
recordings or figures. Each process runs one short warm-up batch first (numba's kernels
load from their cache), then times the eight batches; a first round, not counted, builds
the road grids into a cache of each side's own. Both sides simulate the same roads at the
same speeds, so at the same step the ratio of their wall times is the ratio of their costs
per car-step (``--timestep`` runs the working tree at another step: the ratio is then of
the same simulated time). The host's speed drifts over minutes, so the rounds alternate
and the medians are compared.

    python scripts/step_cost.py REV [--rounds 3] [--timestep S]

Prints each round's wall times and the median ratio (working tree ÷ REV).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The timed work, run with the revision's own package first on the path; the scenarios
#: (``ROADS``, ``SPEEDS``, ``LAWS``) are the working tree's default comparison on both sides.
CHILD = """
import json, time
from unsprung.car.config import SimConfig
from unsprung.car.simulate import simulate_batch
from unsprung.road import load_road
config = None if STEP is None else SimConfig().at_timestep(STEP)
simulate_batch(load_road(ROADS[0]).window(0.0, 30.0), SPEEDS[-1], LAWS, config=config)
walls = {}
for name in ROADS:
    road = load_road(name)
    for speed in SPEEDS:
        t = time.perf_counter()
        runs = simulate_batch(road, speed, LAWS, config=config)
        walls[f"{name} {speed:g}"] = time.perf_counter() - t
        assert all(r.error is None for r in runs), [str(r.error) for r in runs]
print(json.dumps(walls))
"""


def extract(rev: str, into: Path) -> Path:
    """``rev``'s tree in ``into``, importable from ``into/src`` with its data packages."""
    into.mkdir(parents=True)
    archive = into / "tree.tar"
    with archive.open("wb") as f:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev], stdout=f, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(into / "tree", filter="data")
    tree = into / "tree"
    for data in ("models", "roads"):  # installed as unsprung.models / unsprung.roads
        link = tree / "src" / "unsprung" / data
        if not link.exists():
            link.symlink_to(tree / data)
    return tree


def scenarios() -> str:
    """The default comparison's roads, speeds and laws as the child's first lines."""
    from unsprung.study.thesis import DEFAULT_CONTROLLERS, DEFAULT_ROADS, DEFAULT_SPEEDS

    roads, speeds, laws = list(DEFAULT_ROADS), list(DEFAULT_SPEEDS), list(DEFAULT_CONTROLLERS)
    return f"ROADS = {roads!r}\nSPEEDS = {speeds!r}\nLAWS = {laws!r}\n"


def timed(tree: Path, cache: Path, step: float | None) -> dict[str, float]:
    env = dict(os.environ, UNSPRUNG_CACHE_DIR=str(cache))
    if tree != ROOT:  # the working tree is the installed package itself
        env["PYTHONPATH"] = str(tree / "src")
    out = subprocess.run(
        [sys.executable, "-c", f"{scenarios()}STEP = {step!r}\n{CHILD}"],
        env=env,
        cwd=tree,
        capture_output=True,
        text=True,
    )
    if out.returncode:
        raise SystemExit(f"{tree}: the timed batches failed:\n{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the revision to time against (e.g. a commit)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument(
        "--timestep", type=float, default=None, metavar="S",
        help="the working tree's physics step, s (default the model's; REV keeps its own)",
    )  # fmt: skip
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="step_cost_") as tmp:
        tmp = Path(tmp)
        sides = {args.rev: extract(args.rev, tmp / "rev"), "working tree": ROOT}
        caches = {name: tmp / f"cache{i}" for i, name in enumerate(sides)}
        totals = {name: [] for name in sides}
        for k in range(-1, args.rounds):  # the first (k = -1) fills the road caches, untimed
            for name, tree in sides.items():
                walls = timed(tree, caches[name], args.timestep if tree == ROOT else None)
                if k < 0:
                    continue
                totals[name].append(sum(walls.values()))
                print(f"round {k + 1} {name}: {totals[name][-1]:.1f} s "
                      + " ".join(f"{v:.1f}" for v in walls.values()), flush=True)  # fmt: skip
    med = {name: statistics.median(v) for name, v in totals.items()}
    print(f"median: {args.rev} {med[args.rev]:.1f} s, working tree {med['working tree']:.1f} s;"
          f" ratio {med['working tree'] / med[args.rev]:.3f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
