"""A full-car run's record: the trace of named signals and its KPIs (conventions: "Metrics").

Trace arrays have one row per recorded step (``(n,)`` or ``(n, 4)`` with corners
``fl, fr, rl, rr``), SI units, world frame z up:

- ``t`` time (s); ``pos`` (n, 3) and ``quat`` (n, 4, w x y z) of the sprung body at its CoG;
  ``roll``, ``pitch``, ``yaw`` (rad);
- ``a_z`` CoG vertical acceleration with gravity removed (m/s²);
- ``zs_dot``, ``zs_ddot``, ``zu_dot``, ``zu_ddot``: sprung (at the corner) and unsprung
  vertical velocity and acceleration; ``stroke``, ``stroke_dot``: suspension extension from
  static and its rate;
- ``f_c`` applied control force (N, after actuator saturation), ``f_z`` tyre load (N),
  ``liftoff`` (tyre load under 2 % of static), ``mode`` (controller mode index, named by
  ``mode_names``), ``f_est`` (estimated vibration frequency, Hz; NaN where none);
- ``wheel_x``, ``wheel_y``, ``wheel_z`` wheel-centre position (m; x and y in single
  precision, 0.1 mm at a kilometre), ``wheel_angle`` real wheel spin angle (rad),
  ``speed`` forward speed (m/s), ``lateral`` offset from the centre line (m),
  ``motor_torque`` (N·m at the wheel), ``steer`` (rad, front wheels);
- ``slip`` longitudinal slip ``(ω R − v) / v`` of each wheel against its hub's forward speed
  (v no less than 1 m/s), ``f_x`` longitudinal tyre force (N, forward positive) from the
  wheel's torque balance ``(T − I ω̇) / R``, ``deflection`` the tyre's compression from its
  free radius (m; 0 in the air; a tyre springing back faster than its damping lets it
  push is compressed with no load).

Accelerations come from the accelerometer sensors of the step before (1 ms earlier than
the row's time); a pure delay that no metric notices. ``scored`` is the slice of rows from
the front axle entering the scored section to the rear axle leaving it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from unsprung.car.vehicle import CORNERS, CarInfo, corner_joint_index
from unsprung.errors import SimulationError
from unsprung.fileio import atomic_write
from unsprung.metrics import kpi

#: Slip is taken against a hub speed no lower than this, m/s (a car at rest has no slip).
MIN_SLIP_SPEED_MPS = 1.0
#: |slip| beyond which a wheel counts as spinning or locking (``slip_share_max``).
SLIP_LIMIT = 0.05


@dataclass
class Trace:
    t: np.ndarray
    pos: np.ndarray
    quat: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    yaw: np.ndarray
    a_z: np.ndarray
    zs_dot: np.ndarray
    zs_ddot: np.ndarray
    zu_dot: np.ndarray
    zu_ddot: np.ndarray
    stroke: np.ndarray
    stroke_dot: np.ndarray
    f_c: np.ndarray
    f_z: np.ndarray
    liftoff: np.ndarray
    mode: np.ndarray
    f_est: np.ndarray
    wheel_x: np.ndarray
    wheel_y: np.ndarray
    wheel_z: np.ndarray
    wheel_angle: np.ndarray
    speed: np.ndarray
    lateral: np.ndarray
    motor_torque: np.ndarray
    steer: np.ndarray
    slip: np.ndarray
    f_x: np.ndarray
    deflection: np.ndarray
    scored: slice
    dt: float
    mode_names: tuple[str, ...] = ()
    #: the seats' accelerometers (n, seats, 3), chassis frame, m/s², their static reading
    #: (gravity at the design attitude) removed; None for a model without seats
    seat_acc: np.ndarray | None = None
    #: the body's angular velocity in its own frame (n, 3): roll, pitch, yaw rates, rad/s
    body_rate: np.ndarray | None = None
    #: how old a row's accelerations (``a_z``, ``zs_ddot``, ``zu_ddot``, ``seat_acc``) are
    #: against its ``t``, s: MuJoCo computes them at the start of the last physics step, so
    #: one physics step (half the control step at the default step)
    acc_age_s: float = 0.0


@dataclass
class Run:
    """One car's run: what was simulated, its trace, KPIs and (if it failed) the error.

    The trace is built from the batch's record when first asked for (``build_trace``) and
    kept until :meth:`release_trace`: a batch of long runs then holds its record and one
    run's named signals at a time, not every run's twice over.
    """

    road: str
    speed_kmh: float
    controller: str
    vehicle: str
    build_trace: Callable[[], Trace]
    info: CarInfo
    error: SimulationError | None = None
    kpis: dict = field(default_factory=dict)
    wall_time_s: float = float("nan")  # the batch's wall time shared out per run, s
    loop_wall_s: float = float("nan")  # the batch's stepping loop alone, s
    crossovers_hz: np.ndarray | None = None
    steps: int = 0  # recorded steps (rows of the trace)
    _trace: Trace | None = field(default=None, repr=False)

    @property
    def trace(self) -> Trace:
        if self._trace is None:
            self._trace = self.build_trace()
        return self._trace

    def release_trace(self) -> None:
        """Let go of the trace (it is built again from the record if asked for)."""
        self._trace = None

    @property
    def ok(self) -> bool:
        return self.error is None


def _euler(quat: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    w, x, y, z = quat.T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def _scored_rows(x_cog: np.ndarray, info: CarInfo, road) -> slice:
    front = x_cog + info.front_axle_x
    rear = x_cog + info.rear_axle_x
    start = int(np.searchsorted(front, road.scored_start_m))
    end = int(np.searchsorted(rear, road.scored_end_m))
    return slice(start, max(start, end))


def recorded_rows(plant, i: int) -> int:
    """How many recorded rows simulation ``i`` of a finished plant has."""
    rows = int(math.ceil(plant.n_control[i] / plant.cfg.record_every))
    return min(plant.recorder.rows, rows)


def build_trace(plant, i: int) -> Trace:
    """The named signals of simulation ``i`` of a finished :class:`FullCarPlant`.

    Each signal is converted to double precision from its own columns of the record (no
    double-precision copy of the whole record of the car: 28 MB for a 61 s run).
    """
    rec, info, cfg = plant.recorder, plant.info, plant.cfg
    n = recorded_rows(plant, i)
    qpos, x = rec.qpos[i, :n], rec.x[i, :n]  # single-precision views, and x in double
    vel = rec.qvel[i, :n]  # columns: vx, suspension rates (4), tyre rates (4)
    sd = rec.sensors[i, :n]  # 16 corner signals (4 kinds × 4 corners), CoG acceleration, wheel z

    def double(block, columns):
        return block[:, columns].astype(float)

    g = info.gravity
    tyre_q = double(qpos, plant._q_tyre)
    f_z = info.tyre_load(tyre_q, double(vel, slice(5, 9)))
    omega = double(vel, slice(9, 13)) * (info.probe_radius / info.wheel_radius)
    hub_vx = double(sd, slice(21, 25))
    slip = (omega * info.wheel_radius - hub_vx) / np.maximum(np.abs(hub_vx), MIN_SLIP_SPEED_MPS)
    torque = double(rec.ctrl[i, :n], slice(4, 8))
    dt = cfg.control_dt * cfg.record_every
    spin_acc = np.gradient(omega, dt, axis=0) if n > 1 else np.zeros_like(omega)
    f_x = (torque - info.wheel_spin_inertia * spin_acc) / info.wheel_radius
    spin = corner_joint_index(plant.model, "spin", "qposadr")
    steer = np.array([plant.model.joint(f"{c}_steer").qposadr[0] for c in ("fl", "fr")])
    quat = double(qpos, slice(3, 7))
    roll, pitch, yaw = _euler(quat)
    controller = plant.group_of(i).controller
    trace = Trace(
        t=(np.arange(n) * cfg.record_every + 1) * cfg.control_dt,
        pos=np.column_stack((x, double(qpos, slice(1, 3)))),
        quat=quat,
        roll=roll,
        pitch=pitch,
        yaw=yaw,
        a_z=double(sd, 16) - g,
        zs_dot=double(sd, slice(0, 4)),
        zs_ddot=double(sd, slice(4, 8)) - g,
        zu_dot=double(sd, slice(8, 12)),
        zu_ddot=double(sd, slice(12, 16)) - g,
        stroke=-double(qpos, plant._q_susp),
        stroke_dot=-double(vel, slice(1, 5)),
        f_c=double(rec.ctrl[i, :n], slice(0, 4)),
        f_z=f_z,
        liftoff=f_z < cfg.liftoff_fraction * info.f_z0,
        mode=rec.mode[i, :n].copy(),
        f_est=rec.f_est[i, :n].astype(float),
        wheel_x=double(sd, slice(25, 29)),
        wheel_y=double(sd, slice(29, 33)),
        wheel_z=double(sd, slice(17, 21)),
        wheel_angle=double(qpos, spin) * (info.probe_radius / info.wheel_radius),
        speed=double(vel, 0),
        lateral=double(qpos, 1),
        motor_torque=torque,
        steer=double(qpos, steer),
        slip=slip,
        f_x=f_x,
        deflection=info.tyre_deflection(tyre_q),
        scored=_scored_rows(x, info, plant.roads[i]),
        dt=dt,
        mode_names=controller.mode_names,
        seat_acc=_seat_acc(sd, plant._i_seat.size),
        body_rate=double(vel, slice(13, 16)),
        acc_age_s=cfg.timestep,
    )
    rec.release()  # the pages just read: this car's part of the record, copied above
    return trace


#: The first recorded sensordata column of the seats' accelerometers (after the 33 others).
SEAT_COLUMN = 33


def _seat_acc(sd: np.ndarray, columns: int) -> np.ndarray | None:
    """The seats' accelerometer readings less their first (the car at rest on the flat
    lead-in: gravity in the chassis frame), so a tilt's share of gravity stays in, as a
    seat pad's accelerometer reads it, and the constant does not."""
    if columns == 0 or sd.shape[0] == 0:
        return None
    raw = sd[:, SEAT_COLUMN : SEAT_COLUMN + columns].astype(float).reshape(sd.shape[0], -1, 3)
    return raw - raw[0]


def seat_kpis(trace: Trace, fs: float) -> dict:
    """ISO 2631-1 at each seat over the scored rows (:mod:`unsprung.metrics.iso2631`), the
    vertical absorbed power (:mod:`unsprung.metrics.absorbed_power`) and ISO 2631-5's shock
    dose (:mod:`unsprung.metrics.iso2631_5`, an 8 h day of this road):
    ``seat_<seat>_<value>`` of :data:`unsprung.metrics.quantities.SEAT_QUANTITIES`."""
    from unsprung.metrics.absorbed_power import absorbed_power_vertical
    from unsprung.metrics.iso2631 import seat_vibration
    from unsprung.metrics.iso2631_5 import shock_dose
    from unsprung.metrics.quantities import SEATS

    if trace.seat_acc is None:
        return {}
    sl = trace.scored
    angular = np.gradient(trace.body_rate, trace.dt, axis=0)  # rad/s²
    out = {}
    for k, seat in enumerate(SEATS):
        acc = trace.seat_acc[:, k]
        signals = {"x": acc[:, 0], "y": acc[:, 1], "z": acc[:, 2], "roll": angular[:, 0],
                   "pitch": angular[:, 1]}  # fmt: skip
        v = seat_vibration(signals, fs, scored=sl)  # the weightings run in from the start
        # ISO 2631-5 takes the scored rows alone: its day is this record repeated
        signals = {a: s[sl] for a, s in signals.items()}
        # about rest by construction (the reading at rest is taken off): a large mean is the
        # ride's own (a car pushed down by saturated actuators), not gravity left in
        shocks = shock_dose({a: signals[a] for a in ("x", "y", "z")}, fs, about_rest=True)
        values = {
            "total_aw": v.total_aw,
            "total_vdv": v.total_vdv,
            **{f"{a}_aw": v.axes[a].aw for a in signals},
            "z_vdv": v.axes["z"].vdv,
            "z_mtvv": v.axes["z"].mtvv,
            "crest_max": max(a.crest_factor for a in v.axes.values()),
            "basic_method": float(v.basic_method_enough),
            "absorbed_power": absorbed_power_vertical(acc[:, 2], fs, scored=sl),
            "shock_dz": shocks.dose["z"],
            "sed_8h": shocks.s_ed,
        }
        out.update({f"seat_{seat}_{key}": float(x) for key, x in values.items()})
    return out


def write_trace_csv(trace: Trace, path) -> None:
    """Write a run's time series as CSV, atomically: one row per recorded step.

    Columns ``t_s``, ``az_cog_mps2`` (CoG vertical acceleration, gravity removed), then per
    wheel (fl, fr, rl, rr) ``fz_*_n`` tyre load, ``stroke_*_m`` suspension extension from
    static, ``fc_*_n`` control force, ``zs_dot_*_mps`` / ``zu_dot_*_mps`` body-corner and hub
    vertical velocity, ``wheel_z_*_m`` wheel-centre height, ``fx_*_n`` longitudinal tyre
    force, ``slip_*`` longitudinal slip, ``deflection_*_m`` tyre deflection; ``x_m``,
    ``speed_mps`` and ``scored`` (1 inside the scored section, else 0).
    """
    columns = {"t_s": trace.t, "az_cog_mps2": trace.a_z}
    for name, values in (
        ("fz_{}_n", trace.f_z),
        ("stroke_{}_m", trace.stroke),
        ("fc_{}_n", trace.f_c),
        ("zs_dot_{}_mps", trace.zs_dot),
        ("zu_dot_{}_mps", trace.zu_dot),
        ("wheel_z_{}_m", trace.wheel_z),
        ("fx_{}_n", trace.f_x),
        ("slip_{}", trace.slip),
        ("deflection_{}_m", trace.deflection),
    ):
        columns.update({name.format(c): values[:, i] for i, c in enumerate(CORNERS)})
    scored = np.zeros(trace.t.size)
    scored[trace.scored] = 1.0
    columns.update(x_m=trace.pos[:, 0], speed_mps=trace.speed, scored=scored)
    with atomic_write(path, "w") as fh:
        fh.write(",".join(columns) + "\n")
        np.savetxt(fh, np.column_stack(list(columns.values())), delimiter=",", fmt="%.9g")


def stop_contacts(travel: np.ndarray, info: CarInfo) -> tuple[int, float]:
    """Bump- and rebound-stop engagements over the four corners, and the largest overtravel.

    ``travel`` is the hubs' travel up from static (n, 4), m. A hit is a sample where a stop
    engages that was free the sample before; the overtravel (m) is the furthest any hub
    went past its stop, 0 if none engaged.
    """
    return engagements(np.maximum(travel - info.bump_stop_m, info.rebound_stop_m - travel))


def engagements(past: np.ndarray) -> tuple[int, float]:
    """How often a limit engages, and how far past it anything went (m, 0 if never).

    ``past`` (n, 4) is how far each corner is past its limit (positive when engaged); an
    engagement is a sample where a corner is past that was not the sample before.
    """
    if past.size == 0:
        return 0, 0.0
    engaged = past > 0.0
    hits = int(np.count_nonzero(engaged[1:] & ~engaged[:-1]) + np.count_nonzero(engaged[0]))
    return hits, float(max(past.max(), 0.0))


def run_kpis(run: Run, road, weighting: str = "zuo-nayfeh") -> dict:
    """KPIs over the scored rows: comfort at the CoG, σ_Fz and e_c per wheel and averaged."""
    tr = run.trace
    sl = tr.scored
    n = len(range(*sl.indices(tr.t.size)))
    if run.error is not None or n < 2:
        return {}
    fs = 1.0 / tr.dt
    out = kpi.ride_comfort(tr.a_z, fs, weighting, scored=sl)  # filters run in from the start
    sig = kpi.sigma_fz(tr.f_z[sl], run.info.f_z0)
    # share of the time at the actuator's limit (a saturated law is not the law asked for)
    saturated = np.abs(tr.f_c[sl]) >= 0.999 * run.info.f_c_max
    eff = kpi.control_effort(tr.f_c[sl])
    target = run.speed_kmh / 3.6
    speed = tr.speed[sl]
    # the driver's speed: 1 s moving average (an impact dips the speed for a few ms)
    window = max(1, min(speed.size, int(round(1.0 / tr.dt))))
    held = np.convolve(speed, np.ones(window) / window, mode="valid")
    hits, overtravel = stop_contacts(-tr.stroke[sl], run.info)
    info = run.info
    bottoming, _ = engagements(tr.deflection[sl] - (info.rim_q - info.tyre_hang_q))
    out.update(
        sigma_fz=sig.mean,
        e_c=eff.mean,
        sim_time_s=round(n * tr.dt, 9),  # whole steps: no float noise (58.608, not …0004)
        speed_mean_kmh=float(np.mean(speed) * 3.6),
        speed_max_error_kmh=float(np.max(np.abs(speed - target)) * 3.6),
        speed_max_error_1s_kmh=float(np.max(np.abs(held - target)) * 3.6),
        lateral_max_m=float(np.max(np.abs(tr.lateral[sl]))),
        # the wheel that slips most: its share of the scored time beyond the slip limit
        slip_share_max=float(np.max(np.mean(np.abs(tr.slip[sl]) > SLIP_LIMIT, axis=0))),
        saturation=float(saturated.mean()),
        stop_hits=hits,
        overtravel_max_m=overtravel,
        bottoming_hits=bottoming,
        tyre_deflection_max_m=float(tr.deflection[sl].max()),
        wall_time_s=run.wall_time_s,
    )
    # how long a mixed law spends in each governing model (share of corner-time)
    for mode in ("SH", "UNS"):
        index = tr.mode_names.index(mode) if mode in tr.mode_names else -1
        out[f"{mode.lower()}_share"] = float(np.mean(tr.mode[sl] == index)) if index >= 0 else 0.0
    f_rms = np.sqrt(np.mean(tr.f_c[sl] ** 2, axis=0))
    out["f_c_rms"] = float(f_rms.mean())
    for c, s, e, lo, f in zip(
        CORNERS, sig.per_wheel, eff.per_wheel, tr.liftoff[sl].mean(axis=0), f_rms, strict=True
    ):
        out[f"sigma_fz_{c}"] = float(s)
        out[f"e_c_{c}"] = float(e)
        out[f"liftoff_{c}"] = float(lo)
        out[f"f_c_rms_{c}"] = float(f)
    out.update(seat_kpis(tr, fs))
    return out
