"""Full-car runs: the car on a road at a speed under a suspension controller, one or many.

``simulate(road, speed_kmh, controller)`` runs one car; ``simulate_batch`` runs one car per
controller on the same road and speed in one ``mujoco.batch.Batch`` (controllers work on
``(n_sim, 4)`` arrays, so the Python cost is per batch step, not per car). Both return
:class:`~unsprung.run.Run` objects with a trace and KPIs.

Defaults (:class:`SimConfig`): physics step 1 ms (implicitfast), suspension control every
physics step (1 kHz, force held over the step), speed and lateral control at 100 Hz,
recording every step. Sensing is ideal — velocities, strokes and tyre deflection of the
current state; accelerations from the last physics step (an accelerometer sample 1 ms old)
— and the STFT controller samples its corner's sprung acceleration at 100 Hz.

The car starts at its static equilibrium on the flat lead-in, at speed (wheels rolling),
2.5 s (or as much as the lead-in allows) before its front axle reaches the scored
section; metrics cover the time from the front axle entering the scored section to the
rear axle leaving it.

Driver: a PI speed controller shares the drive force equally between the four in-wheel
motors, each torque capped at half of what its tyre can carry at rest (0.5·μ·F_z0·R); a
lateral controller steers the front wheels on the centre line (kinematic bicycle model,
gains scheduled with speed for a 0.3 Hz, ζ = 0.9 lateral response).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import mujoco.batch
import numpy as np

from unsprung.contact import SurfaceGrid, write_patches
from unsprung.control.controllers import Controller
from unsprung.control.registry import build_controller
from unsprung.control.state import CornerState
from unsprung.errors import InputError, SimulationError
from unsprung.loop import assign, run_closed_loop
from unsprung.run import Run, build_trace, run_kpis
from unsprung.vehicle import CORNERS, CarInfo, build_car

MAX_SPEED_KMH = 200.0
#: A controller: a registry name, ``(name, parameter overrides)``, or a callable that builds
#: a :class:`~unsprung.control.controllers.Controller` from the corners' quarter cars.
ControllerSpec = str | tuple[str, dict] | Callable


@dataclass(frozen=True)
class SimConfig:
    """Settings of a full-car run (SI units; speeds in km/h only at the CLI)."""

    timestep: float = 1e-3
    control_every: int = 1
    driver_every: int = 10
    record_every: int = 1
    nthread: int | None = None  # None: one per simulation, up to the CPUs
    friction: float = 1.0
    torque_cap_fraction: float = 0.5
    speed_bandwidth_rad_s: float = 8.0
    lateral_freq_hz: float = 0.3
    lateral_damping: float = 0.9
    max_steer_rad: float = 0.1
    lateral_control: bool = True
    patch_lookahead: int = 10
    initial_yaw_rad: float = 0.0
    settle_s: float = 2.5
    max_liftoff_s: float = 1.0
    liftoff_fraction: float = 0.02
    check_every: int = 100

    @property
    def control_dt(self) -> float:
        return self.timestep * self.control_every


def check_speed(speed_kmh: float) -> float:
    """Validate a speed (km/h) and return it in m/s."""
    if not isinstance(speed_kmh, int | float) or not math.isfinite(speed_kmh):
        raise InputError(f"speed must be a number in km/h, got {speed_kmh!r}")
    if not 0 < speed_kmh <= MAX_SPEED_KMH:
        raise InputError(f"speed {speed_kmh:g} km/h is outside (0, {MAX_SPEED_KMH:g}] km/h")
    return speed_kmh / 3.6


def _joint_index(model, kind: str, attr: str) -> np.ndarray:
    return np.array([getattr(model.joint(f"{c}_{kind}"), attr)[0] for c in CORNERS])


class FullCarPlant:
    """Plant of the shared loop: ``n_sim`` cars on one road at one speed."""

    n_corner = 4

    def __init__(
        self,
        model,
        info: CarInfo,
        road,
        speed: float,
        n_sim: int,
        cfg: SimConfig,
        contact: str = "tangent",
    ):
        self.model, self.info, self.road, self.cfg = model, info, road, cfg
        self.contact = contact
        self.n_sim = n_sim
        self.speed = speed
        self.dt_control = cfg.control_dt
        threads = cfg.nthread or min(n_sim, os.cpu_count() or 1)
        self.batch = mujoco.batch.Batch(model, n_sim, nthread=threads, persistent=True)
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self.sensordata = self.batch.bind("sensordata")
        self._index(model)
        # sensed signals live in one buffer; CornerState fields are views of its rows
        self._sense = np.zeros((n_sim, 7, 4))
        self.state = CornerState(*(self._sense[:, j] for j in range(7)))
        self.mode = np.zeros((n_sim, 4), dtype=np.int8)
        self.f_est = np.full((n_sim, 4), np.nan)
        self._integral = np.zeros(n_sim)
        self.errors: list[SimulationError | None] = [None] * n_sim
        self._liftoff_s = np.zeros((n_sim, 4))
        self._warnings = np.zeros(n_sim, dtype=np.int64)
        self._lateral_gains()
        if contact == "tangent":
            self._init_patches()
        self._place_cars()

    def _index(self, model) -> None:
        sensor = [
            model.sensor(f"{c}_{q}")
            for q in ("body_vel", "body_acc", "hub_vel", "hub_acc")
            for c in CORNERS
        ]
        self._i_sense = np.array([s.adr[0] + 2 for s in sensor])  # z components, 4 × 4
        self._i_cog_acc = model.sensor("body_acc").adr[0] + 2
        pos = [model.sensor(f"{c}_wheel_pos").adr[0] for c in CORNERS]
        self._i_wheel_xy = np.array([[a, a + 1] for a in pos])
        self._q_susp = _joint_index(model, "susp", "qposadr")
        self._v_susp = _joint_index(model, "susp", "dofadr")
        self._q_tyre = _joint_index(model, "tyre", "qposadr")
        self._v_tyre = _joint_index(model, "tyre", "dofadr")
        self._a_damper = np.array([model.actuator(f"{c}_damper_act").id for c in CORNERS])
        self._a_motor = np.array([model.actuator(f"{c}_motor").id for c in CORNERS])
        self._a_steer = np.array([model.actuator(f"{c}_steer_act").id for c in ("fl", "fr")])
        self._f_lo = model.actuator_ctrlrange[self._a_damper, 0]
        self._f_hi = model.actuator_ctrlrange[self._a_damper, 1]
        info, cfg = self.info, self.cfg
        self.torque_cap = np.minimum(
            cfg.torque_cap_fraction * cfg.friction * info.f_z0 * info.wheel_radius,
            model.actuator_ctrlrange[self._a_motor, 1],
        )

    def _init_patches(self) -> None:
        info, road = self.info, self.road
        centre = road.envelope(info.wheel_radius) + info.wheel_radius
        self._grid = SurfaceGrid(road.x, road.y, centre)
        self.mocap_pos = self.batch.bind("mocap_pos")
        self.mocap_quat = self.batch.bind("mocap_quat")
        k = self.cfg.patch_lookahead
        self._lookahead_t = np.arange(k) * self.cfg.timestep
        self._plan_pos = np.zeros((k, self.n_sim, 4, 3))
        self._plan_quat = np.zeros((k, self.n_sim, 4, 4))
        self._patch_step = 0
        hub_vel = [self.model.sensor(f"{c}_hub_vel").adr[0] for c in CORNERS]
        self._i_hub_vx = np.array(hub_vel)
        patch = [self.model.body(f"{c}_patch").mocapid[0] for c in CORNERS]
        if patch != [0, 1, 2, 3]:
            raise ValueError(f"the ground patches must be the first four mocap bodies, got {patch}")

    def update_patches(self) -> None:
        """Put each ground patch under its probe for the coming step (:mod:`unsprung.contact`).

        Patches are planned ``patch_lookahead`` steps at a time, for probe positions
        extrapolated at their current speed along x, and copied in step by step: one
        vectorised plan every few steps costs less Python than one per step.
        """
        k = self._patch_step % self.cfg.patch_lookahead
        if k == 0:
            self._plan_patches()
        self.mocap_pos[...] = self._plan_pos[k]
        self.mocap_quat[...] = self._plan_quat[k]
        self._patch_step += 1

    def _plan_patches(self) -> None:
        xy = self.sensordata[:, self._i_wheel_xy]  # (n_sim, 4, 2), positions now
        vx = self.sensordata[:, self._i_hub_vx]  # (n_sim, 4), the probes' speed along x
        x = xy[..., 0] + self._lookahead_t[:, None, None] * vx  # (K, n_sim, 4)
        y = np.broadcast_to(xy[..., 1], x.shape)
        travel = self.cfg.timestep * vx
        write_patches(
            self._grid, x, y, travel, self.info.probe_radius, self._plan_pos, self._plan_quat
        )

    def _lateral_gains(self) -> None:
        # kinematic bicycle: ÿ = (v²/L) δ; δ = −k_y y − k_ψ ψ gives ω_n² = k_y v²/L and
        # 2ζω_n = k_ψ v / L
        w = 2 * math.pi * self.cfg.lateral_freq_hz
        wheelbase, v = self.info.wheelbase, self.speed
        self._k_y = w * w * wheelbase / (v * v)
        self._k_psi = 2 * self.cfg.lateral_damping * w * wheelbase / v

    def _place_cars(self) -> None:
        info, road, v = self.info, self.road, self.speed
        lead = max(5.0, self.cfg.settle_s * v)
        x_front = max(road.scored_start_m - lead, 1.0 + info.wheelbase)
        x_cog = x_front - info.front_axle_x
        self.batch.reset()
        self.qpos[:, 0] = x_cog
        self.qpos[:, 2] = info.cog_height + float(road.height(x_cog, 0.0))
        yaw = self.cfg.initial_yaw_rad
        self.qpos[:, 3:7] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        self.qvel[:, 0] = v * np.cos(yaw)
        self.qvel[:, 1] = v * np.sin(yaw)
        spin = _joint_index(self.model, "spin", "dofadr")
        self.qvel[:, spin] = v / info.probe_radius
        self.batch.forward()
        if self.contact == "tangent":
            self.update_patches()
            self.batch.forward()
        self.x_start = x_cog
        self.t_end = (road.scored_end_m + 0.5 - (x_cog + info.rear_axle_x)) / v
        self.n_steps = int(math.ceil(self.t_end / self.cfg.timestep))

    # --- the loop's plant interface ------------------------------------------------------

    def sense(self) -> CornerState:
        buf = self._sense
        buf[:, 0:4] = self.sensordata[:, self._i_sense].reshape(self.n_sim, 4, 4)
        g = self.info.gravity
        buf[:, 1] -= g  # proper acceleration → world vertical acceleration
        buf[:, 3] -= g
        buf[:, 4] = self.qpos[:, self._q_susp]
        buf[:, 4] *= -1.0  # hub travel up is stroke down
        buf[:, 5] = self.qvel[:, self._v_susp]
        buf[:, 5] *= -1.0
        buf[:, 6] = self.qpos[:, self._q_tyre]
        buf[:, 6] *= -1.0  # tread travel up is tyre compression: z_u − z_r falls
        return self.state

    def actuate(self, f_c: np.ndarray) -> None:
        np.clip(f_c, self._f_lo, self._f_hi, out=f_c)  # the actuator saturates; record it so
        self.ctrl[:, self._a_damper] = f_c

    def drive(self) -> None:
        """Speed and lateral control (called every ``driver_every`` control steps)."""
        cfg, info = self.cfg, self.info
        dt = cfg.control_dt * cfg.driver_every
        error = self.speed - self.qvel[:, 0]
        w = cfg.speed_bandwidth_rad_s
        self._integral = np.clip(self._integral + error * dt, -2.0, 2.0)
        force = info.total_mass * (2 * w * error + w * w * self._integral)
        torque = np.clip(force[:, None] * info.wheel_radius / 4, -self.torque_cap, self.torque_cap)
        self.ctrl[:, self._a_motor] = torque
        qw, qx, qy, qz = (self.qpos[:, 3 + i] for i in range(4))
        yaw = np.arctan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        if cfg.lateral_control:
            steer = -self._k_y * self.qpos[:, 1] - self._k_psi * yaw
            self.ctrl[:, self._a_steer] = np.clip(steer, -cfg.max_steer_rad, cfg.max_steer_rad)[
                :, None
            ]

    def advance(self, k: int) -> None:
        cfg = self.cfg
        if k % cfg.driver_every == 0:
            self.drive()
        vel = mujoco.mjtStage.mjSTAGE_VEL
        if self.contact == "tangent":
            for _ in range(cfg.control_every):  # patches follow the wheels every physics step
                self.update_patches()
                self.batch.step(stage=vel)
        else:
            self.batch.step(nstep=cfg.control_every, stage=vel)
        if k % cfg.record_every == 0:
            self.recorder.record(k // cfg.record_every, self)
        if k % cfg.check_every == cfg.check_every - 1:
            self.check((k + 1) * cfg.control_dt)

    # --- health checks -------------------------------------------------------------------

    def check(self, t: float) -> None:
        """Record the first failure of each simulation: NaN, warning, lift-off, off the road."""
        cfg = self.cfg
        finite = np.all(np.isfinite(self.qpos), axis=1)
        warnings = self.batch.warning[:, :, 1].sum(axis=1)
        new_warning = warnings > self._warnings
        self._warnings = warnings
        f_z = self.tyre_load()
        off = f_z < cfg.liftoff_fraction * self.info.f_z0
        span = cfg.check_every * cfg.control_dt
        self._liftoff_s = np.where(off, self._liftoff_s + span, 0.0)
        half_width = 0.5 * (self.road.y[-1] - self.road.y[0]) - np.max(np.abs(self.info.corner_y))
        for i in range(self.n_sim):
            if self.errors[i] is not None:
                continue
            reason = None
            if not finite[i]:
                reason = "state is not finite (NaN or inf)"
            elif new_warning[i]:
                kinds = np.flatnonzero(self.batch.warning[i, :, 1])
                names = ", ".join(mujoco.mjtWarning(int(j)).name for j in kinds)
                reason = f"MuJoCo warning ({names})"
            elif np.any(self._liftoff_s[i] > cfg.max_liftoff_s):
                c = CORNERS[int(np.argmax(self._liftoff_s[i]))]
                reason = f"wheel {c} off the ground for over {cfg.max_liftoff_s:g} s"
            elif abs(self.qpos[i, 1]) > half_width - 0.05:
                reason = f"left the road (lateral offset {self.qpos[i, 1]:+.2f} m)"
            if reason:
                self.errors[i] = SimulationError(reason, t, i)

    def groups_of(self, i: int):
        """The controller group that drives simulation ``i``."""
        return [g for g in self.groups if i in range(*g.rows.indices(self.n_sim))]

    def tyre_load(self) -> np.ndarray:
        """Tyre load F_z per corner (N): spring force plus the mass below the spring."""
        info = self.info
        q = self.qpos[:, self._q_tyre]
        qd = self.qvel[:, self._v_tyre]
        return info.f_z0 + info.k_t * q + info.c_t * qd


class Recorder:
    """Preallocated raw rows of every recorded step; named signals are built afterwards."""

    def __init__(self, plant: FullCarPlant, n_rows: int):
        n, model = plant.n_sim, plant.model
        self.n_rows = n_rows
        self.qpos = np.zeros((n_rows, n, model.nq))
        self.qvel = np.zeros((n_rows, n, model.nv))
        self.sensordata = np.zeros((n_rows, n, model.nsensordata))
        self.ctrl = np.zeros((n_rows, n, model.nu))
        self.mode = np.zeros((n_rows, n, 4), dtype=np.int8)
        self.f_est = np.zeros((n_rows, n, 4), dtype=np.float32)
        self.rows = 0

    def record(self, row: int, plant: FullCarPlant) -> None:
        self.qpos[row] = plant.qpos
        self.qvel[row] = plant.qvel
        self.sensordata[row] = plant.sensordata
        self.ctrl[row] = plant.ctrl
        self.mode[row] = plant.mode
        self.f_est[row] = plant.f_est
        self.rows = row + 1


def _build_controllers(specs: Sequence[ControllerSpec], info: CarInfo) -> list[Controller]:
    corners = info.quarter_cars()
    out = []
    for spec in specs:
        if callable(spec):
            out.append(spec(corners))
            continue
        name, params = (spec, {}) if isinstance(spec, str) else spec
        out.append(build_controller(name, corners, **params))
    return out


def simulate_batch(
    road,
    speed_kmh: float,
    controllers: Sequence[ControllerSpec],
    vehicle: str = "iwm",
    config: SimConfig | None = None,
    progress: Callable[[float], None] | None = None,
    contact: str = "tangent",
) -> list[Run]:
    """Run one car per controller on ``road`` at ``speed_kmh``, in one batch.

    ``road`` is a :class:`~unsprung.road.Road` or anything :func:`unsprung.road.load_road`
    accepts. A run that fails carries its :class:`SimulationError` in ``Run.error`` and
    the others go on. ``progress`` is called with the fraction done.
    """
    from unsprung.road import Road, load_road

    cfg = config or SimConfig()
    speed = check_speed(speed_kmh)
    if not controllers:
        raise InputError("no controllers given")
    road = road if isinstance(road, Road) else load_road(road)
    model, info = build_car(road, vehicle, cfg.timestep, contact)
    ctrls = _build_controllers(controllers, info)
    wall = time.perf_counter()
    plant = FullCarPlant(model, info, road, speed, len(ctrls), cfg, contact)
    n_control = int(math.ceil(plant.n_steps / cfg.control_every))
    plant.recorder = Recorder(plant, int(math.ceil(n_control / cfg.record_every)))
    plant.groups = assign(ctrls)
    run_closed_loop(plant, plant.groups, n_control, progress)
    wall = time.perf_counter() - wall
    runs = []
    for i in range(len(controllers)):
        trace = build_trace(plant, i)
        run = Run(road.name, speed_kmh, ctrls[i].name, vehicle, trace, info, plant.errors[i])
        run.wall_time_s = wall / len(ctrls)
        run.crossovers_hz = getattr(ctrls[i], "crossovers", None)
        run.kpis = run_kpis(run, road)
        runs.append(run)
    return runs


def simulate(
    road,
    speed_kmh: float,
    controller: ControllerSpec = "passive",
    vehicle: str = "iwm",
    config: SimConfig | None = None,
    progress: Callable[[float], None] | None = None,
) -> Run:
    """Run one car; raise :class:`SimulationError` if it fails."""
    (run,) = simulate_batch(road, speed_kmh, [controller], vehicle, config, progress)
    if run.error is not None:
        raise run.error
    return run
