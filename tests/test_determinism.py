"""The same inputs give bit-identical KPIs across processes, batch compositions and threads."""

import json
import subprocess
import sys

from unsprung.car.simulate import Case, SimConfig, simulate, simulate_batch, simulate_cases
from unsprung.road import load_road

ROAD, SPEED = "gerotek_potholes", 60.0
CODE = f"""
import json
from unsprung.car.simulate import simulate
r = simulate({ROAD!r}, {SPEED}, "stft")
print(json.dumps({{k: v for k, v in r.kpis.items() if k != "wall_time_s"}}))
"""


def _kpis(run):
    return {k: v for k, v in run.kpis.items() if k != "wall_time_s"}


def test_identical_across_processes():
    here = _kpis(simulate(ROAD, SPEED, "stft"))
    other = json.loads(
        subprocess.run(
            [sys.executable, "-c", CODE], capture_output=True, text=True, check=True
        ).stdout
    )
    assert other == here  # JSON round-trips floats exactly


def test_identical_across_thread_counts_and_batch_compositions():
    one = simulate_batch(ROAD, SPEED, ["passive", "stft", "frs"], config=SimConfig(nthread=1))
    two = simulate_batch(ROAD, SPEED, ["passive", "stft", "frs"], config=SimConfig(nthread=2))
    # beside them a car on another road at another speed that outlives them (21 s of
    # driving against their 10 s), so the batch goes on stepping a subset after they stop
    other = load_road("gerotek_fatigue").window(20.0, 40.0)
    mixed = simulate_cases(
        [
            Case(other, 10.0, "uns"),
            Case(ROAD, SPEED, "frs"),
            Case(ROAD, SPEED, "stft"),
            Case("flat", 30.0, "stft"),
        ]
    )
    for a, b in zip(one, two, strict=True):
        assert _kpis(a) == _kpis(b)
    assert _kpis(mixed[1]) == _kpis(one[2]) and _kpis(mixed[2]) == _kpis(one[1])
