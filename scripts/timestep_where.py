"""Where in a run the time step moves its KPIs: one scenario at halving steps, side by side.

``scripts/timestep_convergence.py`` says which KPIs of which runs do not converge; this says
where in the run and in which state. One scenario runs at each step (default 1, 0.5, 0.25
and 0.125 ms; the control step stays 1 ms, so the records share one time grid), then it
prints:

- each step's KPIs (VDV_v, VDV_ms, σ_Fz, a_peak);
- the windows of the scored section (0.25 s; 2 s with ``--dose vdv_ms``) whose share of
  VDV_v⁴ (the Wv-weighted CoG acceleration to the fourth, integrated; Wms for VDV_ms)
  changes most from step to step, with the wheels' least tyre load and largest compression
  in each, which tells a landing or a stop hit;
- every 0.5 s, how far apart the runs of successive steps are in the car's forward
  position, its height and the largest stroke of the four corners: differences that halve
  with the step are a first-order error, ones that do not shrink show the runs leaving
  each other.

    python scripts/timestep_where.py [--road gerotek_fatigue] [--speed 60]
        [--controller passive] [--tyre enveloping] [--steps 1e-3 5e-4 2.5e-4 1.25e-4]
        [--equal-torque] [--initial-yaw RAD] [--dose vdv_v|vdv_ms]

``--equal-torque`` shares the drive torque equally over the motors (no traction control);
``--initial-yaw`` turns the car at its start, a perturbation that tells chaos (the KPIs
move with it) from a step's error (they do not).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np

from unsprung.car.config import SimConfig
from unsprung.car.simulate import simulate
from unsprung.car.tyre import SHAPES
from unsprung.metrics.weighting import apply_weighting

#: Per dose: the weighting of the CoG acceleration and the width of the windows its VDV⁴
#: changes are summed over, s (motion sickness is a dose of 0.1–0.5 Hz: wider windows).
DOSES = {"vdv_v": ("wv", 0.25), "vdv_ms": ("wms", 2.0)}
#: Spacing of the printed state differences, s.
EVERY_S = 0.5


def traces(road: str, speed: float, law: str, steps, **settings) -> dict:
    """Each step's run of the scenario (control step 1 ms at every step); ``settings`` are
    :class:`SimConfig` fields."""
    base = dataclasses.replace(SimConfig(), **settings)
    return {h: simulate(road, speed, law, config=base.at_timestep(h)) for h in steps}


def window_changes(runs: dict, steps, dose_name: str = "vdv_v") -> list[str]:
    """The windows whose VDV⁴ share (of ``dose_name``) moves most between steps, largest
    first."""
    weighting, window = DOSES[dose_name]
    tr = {h: runs[h].trace for h in steps}
    fine = tr[steps[-1]]
    sl = fine.scored
    t = fine.t[sl]
    dt = fine.dt
    dose = {h: apply_weighting(tr[h].a_z[sl], 1.0 / dt, weighting) ** 4 * dt for h in steps}
    n = min(d.size for d in dose.values())
    edges = np.arange(t[0], t[n - 1], window)
    rows = []
    for w0 in edges:
        m = (t[:n] >= w0) & (t[:n] < w0 + window)
        share = [float(dose[h][:n][m].sum()) for h in steps]
        moves = np.diff(share)
        fz = fine.f_z[sl][:n][m]
        compression = -fine.stroke[sl][:n][m]
        rows.append((float(np.abs(moves).sum()), w0, share, moves, fz.min(0), compression.max(0)))
    rows.sort(key=lambda r: -r[0])
    head = f"{dose_name}^4 per window (m^4/s^7) at " + ", ".join(f"{h * 1e3:g} ms" for h in steps)
    lines = [head]
    for _, w0, share, moves, fz_min, comp in rows[:8]:
        lines.append(
            f"  t {w0:6.2f}-{w0 + window:.2f} s: " + " ".join(f"{v:9.4g}" for v in share)
            + "  moves " + " ".join(f"{v:+9.3g}" for v in moves)
            + "  least F_z (N) " + " ".join(f"{v:6.0f}" for v in fz_min)
            + "  most compression (mm) " + " ".join(f"{1e3 * v:6.1f}" for v in comp)
        )  # fmt: skip
    total = [float(dose[h][:n].sum()) for h in steps]
    lines.append("  whole scored section: " + " ".join(f"{v:9.5g}" for v in total))
    return lines


def state_gaps(runs: dict, steps) -> list[str]:
    """Successive steps' runs apart in x, z and stroke every :data:`EVERY_S`."""
    tr = {h: runs[h].trace for h in steps}
    n = min(t.t.size for t in tr.values())
    t = tr[steps[0]].t[:n]
    pairs = list(zip(steps[:-1], steps[1:], strict=True))
    names = ", ".join(f"{a * 1e3:g}-{b * 1e3:g} ms" for a, b in pairs)
    lines = [f"runs apart (um) in forward position x | height z | largest stroke ({names})"]
    for w in np.arange(EVERY_S, t[-1], EVERY_S):
        i = int(np.searchsorted(t, w))
        dx = [tr[a].pos[i, 0] - tr[b].pos[i, 0] for a, b in pairs]
        dz = [tr[a].pos[i, 2] - tr[b].pos[i, 2] for a, b in pairs]
        ds = [np.max(np.abs(tr[a].stroke[i] - tr[b].stroke[i])) for a, b in pairs]
        lines.append(
            f"  t {w:5.1f} s  x " + " ".join(f"{1e6 * v:+9.1f}" for v in dx)
            + " | z " + " ".join(f"{1e6 * v:+8.1f}" for v in dz)
            + " | stroke " + " ".join(f"{1e6 * v:8.1f}" for v in ds)
        )  # fmt: skip
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--road", default="gerotek_fatigue")
    ap.add_argument("--speed", type=float, default=60.0, help="km/h")
    ap.add_argument("--controller", default="passive")
    ap.add_argument("--tyre", default=SHAPES[0], choices=SHAPES)
    ap.add_argument("--steps", nargs="+", type=float, default=[1e-3, 5e-4, 2.5e-4, 1.25e-4])
    ap.add_argument("--equal-torque", action="store_true", help="no traction control")
    ap.add_argument("--initial-yaw", type=float, default=0.0, metavar="RAD")
    ap.add_argument("--dose", default="vdv_v", choices=list(DOSES), help="which VDV's windows")
    args = ap.parse_args(argv)
    steps = sorted(args.steps, reverse=True)
    if len(steps) < 2:
        ap.error("--steps: give at least two")
    runs = traces(
        args.road, args.speed, args.controller, steps, tyre=args.tyre,
        traction_control=not args.equal_torque, initial_yaw_rad=args.initial_yaw,
    )  # fmt: skip
    torque = "torque split equally" if args.equal_torque else "traction control"
    print(f"{args.road} {args.speed:g} km/h {args.controller}, {args.tyre} tyre, {torque},"
          f" initial yaw {args.initial_yaw:g} rad")  # fmt: skip
    for h in steps:
        k = runs[h].kpis
        print(f"  {h * 1e3:6.3f} ms: VDV_v {k['vdv_v']:.5f}  VDV_ms {k['vdv_ms']:.6f}"
              f"  sigma_Fz {k['sigma_fz']:.5f}  a_peak {k['a_peak']:.4f}")  # fmt: skip
    print("\n".join(window_changes(runs, steps, args.dose)))
    print("\n".join(state_gaps(runs, steps)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
