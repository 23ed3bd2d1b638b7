"""Write ``tests/data/full_radius_potholes.npz``: MuJoCo's own wheels over two potholes.

The reference of ``tests/test_vehicle_contact.py``: the passive car at 10 km/h over 16 m of
``gerotek_potholes`` (from 36 m: a pothole across both tracks at 40 m and a right-track one
at 50 m) on spheres of the wheel radius against the raw road heightfield (``contact =
"full-radius"``, MuJoCo's own collision), at a 0.25 ms step — at 1 ms it is not converged:
it differs from itself at 0.25 ms by 1.1–1.8 mm RMS, so it could not referee a 1 mm bound.
It costs about 160 s, which is why the suite reads it from this file. The file holds the
chassis x (m) and the four wheel centres' z (m) every 1 ms (the control step), float32,
the window, speed and settling time the test drives its own car with, and what made it.
Regenerate it when the car, the road or MuJoCo changes::

    python scripts/make_contact_reference.py
"""

from __future__ import annotations

import datetime
import sys
from pathlib import Path

import mujoco
import numpy as np

from unsprung.car.simulate import SimConfig, simulate_batch
from unsprung.road import load_road

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "full_radius_potholes.npz"
#: The window of the road (start, length, m), the speed (km/h) and the reference's step (s).
WINDOW = (36.0, 16.0)
SPEED_KMH = 10.0
STEP_S = 2.5e-4
#: The reference's settings beside its step (as tests/test_vehicle_contact.py runs its car).
SETTLE_S = 1.0


def reference_config() -> SimConfig:
    """The full-radius reference's settings: the 0.25 ms step under the default 1 ms control
    step, the driver and the checks at their default rates in time."""
    return SimConfig(settle_s=SETTLE_S).at_timestep(STEP_S)


def main() -> int:
    road = load_road("gerotek_potholes").window(*WINDOW)
    (full,) = simulate_batch(road, SPEED_KMH, ["passive"], config=reference_config(),
                             contact="full-radius")  # fmt: skip
    if not full.ok:
        raise SystemExit(f"the reference run failed: {full.error}")
    keep = slice(None, None, max(1, round(1e-3 / full.trace.dt)))  # a row every 1 ms
    OUT.parent.mkdir(parents=True, exist_ok=True)
    tmp = OUT.with_suffix(".tmp.npz")
    np.savez_compressed(
        tmp,
        x=full.trace.pos[keep, 0].astype(np.float32),
        wheel_z=full.trace.wheel_z[keep].astype(np.float32),
        window=np.array(WINDOW),
        speed_kmh=np.array(SPEED_KMH),
        settle_s=np.array(SETTLE_S),
        made_by=np.array(
            f"scripts/make_contact_reference.py, MuJoCo {mujoco.__version__},"
            f" {datetime.date.today().isoformat()}"
        ),
    )
    tmp.replace(OUT)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1024:.0f} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
