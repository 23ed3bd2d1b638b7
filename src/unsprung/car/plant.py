"""The full car as the shared loop's plant: sensing, actuation, driver, ground patches.

:class:`FullCarPlant` holds one ``mujoco.batch.Batch`` of cars — each on its own road at
its own speed — and gives the loop of :mod:`unsprung.control.loop` what it needs: the corner state
(:meth:`FullCarPlant.sense`), the suspension forces (:meth:`~FullCarPlant.actuate`) and one
control period of physics (:meth:`~FullCarPlant.advance`: driver, ground patches, steps,
recording, health checks); its ``recorder`` (:class:`~unsprung.car.recorder.Recorder`) keeps
the raw rows the traces are built from.
See :mod:`unsprung.car.simulate` for the settings and their defaults.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import mujoco
import mujoco.batch
import numpy as np

from unsprung.car import kernels
from unsprung.car.contact import MIN_SECANT_M, MultiSurfaceGrid, SurfaceGrid
from unsprung.car.kinematics import StateSensors
from unsprung.car.sensing import ActuatorLag, RealisticSensing
from unsprung.car.tyre import (
    CAM_HEIGHT,
    CAM_LENGTH,
    CAM_ORDER,
    CAM_SHIFT,
    Q_RA1,
    Q_RA2,
    TYRE_WIDTH_M,
    wheel_centre_surface,
)
from unsprung.car.vehicle import CORNERS, CarInfo, corner_joint_index
from unsprung.control.state import CornerState
from unsprung.errors import InputError, SimulationError, kernel_compile_error
from unsprung.metrics.quantities import SEATS

if TYPE_CHECKING:
    from unsprung.car.config import SimConfig


#: The rear axle starts at least this far onto the road (m), so its ground patches lie on
#: the road grid.
REAR_AXLE_MIN_X_M = 1.0
#: A car is off the road when a wheel track is within this of the road's edge (m).
OFF_ROAD_MARGIN_M = 0.05
#: Road beyond each wheel track a car needs (m): the edge margin plus room for the lateral
#: controller's drift (under 0.07 m measured on every bundled road).
LATERAL_ROOM_M = OFF_ROAD_MARGIN_M + 0.15


_VEL = mujoco.mjtStage.mjSTAGE_VEL

#: Plan-and-seat passes per step for the enveloping tyre at most: each pass shrinks the gap
#: between the tandem base a tread was seated with and the one its new deflection gives
#: (to about 0.4 of the pass before at a pothole's edge at 60 km/h, where a tread is pushed
#: 6 mm in one step; docs/physics.md).
TANDEM_PASSES = 8

#: How far a seated tread starts its step inside its patch, m: a contact at exactly zero
#: distance is not detected, and 1 µm is well below the contact's own penetration under
#: load (about 16 µm at the static load).
SEAT_DEPTH_M = 1e-6


#: A tread seated by less than this (m) has settled on its patch: no more plan-and-seat
#: passes for its car. The passes shrink a tread's move about 0.4 times a pass, and 1 nm
#: of tyre deflection is 0.3 mN of load on the 300 kN/m tyre (1e-7 of the static load);
#: a tread left hanging in the air does not move at all.
SEATED_M = 1e-9


def first_front_axle_x(road, info: CarInfo) -> float:
    """The least x (m) the car's front axle can start at: rear axle on the road's grid."""
    return float(road.x[0]) + REAR_AXLE_MIN_X_M + info.wheelbase


def check_road_fits(road, info: CarInfo) -> None:
    """Refuse a road the car cannot drive as the plant places it.

    Raises
    ------
    InputError
        Naming the road and ``width_m`` if it is narrower than the wheel tracks plus
        :data:`LATERAL_ROOM_M` on each side, or ``lead_in_m`` if the car, rear axle
        :data:`REAR_AXLE_MIN_X_M` onto the road, would start past the scored section.
    """
    where = road.source or road.name
    width = float(road.y[-1] - road.y[0])
    need = 2 * (float(np.max(np.abs(info.corner_y))) + LATERAL_ROOM_M)
    if width < need - 1e-9:
        raise InputError(
            f"road {where}: width_m {width:g} m is too narrow for the car: its wheel tracks"
            f" need {need:g} m ({LATERAL_ROOM_M:g} m beyond each)"
        )
    x_front = first_front_axle_x(road, info)
    if road.scored_start_m < x_front:
        raise InputError(
            f"road {where}: the scored section starts at {road.scored_start_m:g} m, before"
            f" the car's front axle can start ({x_front:g} m); lengthen lead_in_m by at"
            f" least {x_front - road.scored_start_m:.2f} m"
        )


#: Bump when the surface grid's coefficients change (part of their cache key).
GRID_VERSION = "grid-2"


def surface_grid(
    road, wheel_radius: float, tyre: str = "enveloping", envelope_scale: float = 1.0
) -> SurfaceGrid:
    """The wheel-centre surface of ``road`` for ``tyre`` (:mod:`unsprung.car.tyre`, its cam
    ``envelope_scale`` times Schmeitz's length) as a grid.

    Built once per road, tyre and radius, kept on the road; for a road the cache knows
    (``road.key``) its coefficients are stored in the road cache and memory-mapped, so the
    worker processes of a study share one copy and read only the cells the wheels touch.
    """
    from unsprung.road import cache

    kept = road.__dict__.setdefault("_surface_grids", {})
    grid = kept.get((wheel_radius, tyre, envelope_scale))
    if grid is not None:
        return grid
    shape = ((road.x.size - 1) * (road.y.size - 1), 4)
    key = None
    if getattr(road, "key", None):
        key = cache.digest(
            "surface-grid", GRID_VERSION, road.key, f"{wheel_radius:.12g}", tyre,
            f"{TYRE_WIDTH_M:.12g}", *(f"{v:.12g}" for v in (CAM_LENGTH, CAM_HEIGHT, CAM_ORDER)),
            *([f"envelope {envelope_scale:.12g}"] if envelope_scale != 1.0 else []),
        )  # fmt: skip
        coef = cache.load_mapped(key, shape, np.float32)
        if coef is not None:
            grid = SurfaceGrid.from_coef(road.x, road.y, coef, wheel_radius)
    if grid is None:
        h = wheel_centre_surface(road, wheel_radius, tyre, envelope_scale)
        grid = SurfaceGrid(road.x, road.y, h, offset=wheel_radius)
        if key and cache.store_mapped(key, grid.coef):
            mapped = cache.load_mapped(key, shape, np.float32)
            if mapped is not None:  # the mapped copy, so this process shares it too
                grid = SurfaceGrid.from_coef(road.x, road.y, mapped, wheel_radius)
    kept[(wheel_radius, tyre, envelope_scale)] = grid
    return grid


class FullCarPlant:
    """Plant of the shared loop: ``n_sim`` cars, each on its own road at its own speed.

    Parameters
    ----------
    roads : sequence of Road
        Simulation i's road (the model is the same for every road with the default
        ``tangent`` contact, since roads reach the physics only through the ground patches).
    speeds : array_like
        Simulation i's target speed, m/s.
    """

    n_corner = 4

    def __init__(
        self,
        model,
        info: CarInfo,
        roads: Sequence,
        speeds,
        cfg: SimConfig,
        contact: str = "tangent",
    ):
        self.model, self.info, self.cfg = model, info, cfg
        self.roads = list(roads)
        self.contact = contact
        n_sim = len(self.roads)
        self.n_sim = n_sim
        self.speed = np.broadcast_to(np.asarray(speeds, dtype=float), (n_sim,)).copy()
        self.dt_control = cfg.control_dt
        self.control_hold = cfg.control_hold  # the laws update every this many control steps
        threads = cfg.nthread or min(n_sim, os.cpu_count() or 1)
        self.batch = mujoco.batch.Batch(model, n_sim, nthread=threads, persistent=True)
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.ctrl = self.batch.bind("ctrl")
        self._raw_sensors = self.batch.bind("sensordata")
        # with ground patches the state changes between steps, so the steps skip the forward
        # stages at their new state and the position and velocity sensors come from
        # StateSensors (unsprung.car.kinematics); self.sensordata is then a copy, else a view
        self._state_sensors = StateSensors(model) if contact == "tangent" else None
        self._step_stage = mujoco.mjtStage.mjSTAGE_NONE if self._state_sensors else _VEL
        self.sensordata = (
            np.zeros_like(self._raw_sensors) if self._state_sensors else self._raw_sensors
        )
        self._index(model)
        # sensed signals live in one buffer; CornerState fields are views of its rows
        self._sense = np.zeros((n_sim, 7, 4))
        self._measured = (
            RealisticSensing(n_sim, cfg.control_dt, seed=cfg.sensor_seed)
            if cfg.sensing == "realistic"
            else None
        )
        self._lag = (
            ActuatorLag(n_sim, cfg.control_dt, cfg.actuator_lag_s) if cfg.actuator_lag_s else None
        )
        self.state = CornerState(*(self._sense[:, j] for j in range(7)))
        self.mode = np.zeros((n_sim, 4), dtype=np.int8)
        self.f_est = np.full((n_sim, 4), np.nan)
        self._integral = np.zeros(n_sim)
        self.errors: list[SimulationError | None] = [None] * n_sim
        self.groups: list = []
        # how long each wheel has been off the ground (s), clocked every control step, and
        # the longest since the last check: a check that sampled the load once would alias a
        # wheel skipping from crest to crest (20 Hz on 0.83 m corrugations at 60 km/h, twice
        # its 10 Hz) into one in the air
        self._airborne_s = np.zeros((n_sim, 4))
        self._liftoff_s = np.zeros((n_sim, 4))
        self._liftoff_n = cfg.liftoff_fraction * info.f_z0
        self._warnings = np.zeros(n_sim, dtype=np.int64)
        width = np.array([r.y[-1] - r.y[0] for r in self.roads])
        self._half_width = 0.5 * width - np.max(np.abs(info.corner_y))
        self._lateral_gains()
        if contact == "tangent":
            self._init_patches()
        try:  # the first calls of the per-step kernels compile them (or load them cached)
            self._place_cars()
        except kernels.NUMBA_ERRORS as exc:
            raise kernel_compile_error(exc) from exc
        self._all_active_until = int(self.n_control.min())

    def _index(self, model) -> None:
        sensor = [
            model.sensor(f"{c}_{q}")
            for q in ("body_vel", "body_acc", "hub_vel", "hub_acc")
            for c in CORNERS
        ]
        joints = [
            model.sensor(f"{c}_{q}").adr[0]
            for q in ("susp_pos", "susp_vel", "tyre_pos")
            for c in CORNERS
        ]
        # z components (4 × 4), then stroke, stroke rate and tyre travel: the 7 × 4 state
        # (as intp: one numba signature whatever MuJoCo's index types)
        self._i_sense = np.array([s.adr[0] + 2 for s in sensor] + joints, dtype=np.intp)
        self._i_tyre_pos = np.array(joints[8:12])
        self._i_cog_acc = model.sensor("body_acc").adr[0] + 2
        self._i_seat = seat_sensor_columns(model)
        pos = [model.sensor(f"{c}_wheel_pos").adr[0] for c in CORNERS]
        self._i_wheel_xy = np.array([[a, a + 1] for a in pos])
        self._i_wheel_pos = np.array([[a, a + 1, a + 2] for a in pos])
        hub_vel = [model.sensor(f"{c}_hub_vel").adr[0] for c in CORNERS]
        self._i_hub_vx = np.array(hub_vel, dtype=np.intp)  # the hubs' speed along x
        self._i_hub_vel = np.array([[a, a + 1, a + 2] for a in hub_vel])
        self._q_susp = corner_joint_index(model, "susp", "qposadr")
        self._v_susp = corner_joint_index(model, "susp", "dofadr")
        self._q_tyre = corner_joint_index(model, "tyre", "qposadr")
        self._v_tyre = corner_joint_index(model, "tyre", "dofadr")
        self._a_damper = np.array([model.actuator(f"{c}_damper_act").id for c in CORNERS], np.intp)
        self._a_motor = np.array([model.actuator(f"{c}_motor").id for c in CORNERS], np.intp)
        self._a_steer = np.array([model.actuator(f"{c}_steer_act").id for c in ("fl", "fr")])
        self._f_lo = model.actuator_ctrlrange[self._a_damper, 0]
        self._f_hi = model.actuator_ctrlrange[self._a_damper, 1]
        info, cfg = self.info, self.cfg
        self._v_spin = corner_joint_index(model, "spin", "dofadr")
        self._k_spin = 2 * math.pi * cfg.slip_bandwidth_hz * info.wheel_spin_inertia
        self._drive_torque = np.zeros(self.n_sim)
        self.torque_cap = np.minimum(
            cfg.torque_cap_fraction * cfg.friction * info.f_z0 * info.wheel_radius,
            model.actuator_ctrlrange[self._a_motor, 1],
        )
        # what unsprung.car.kernels.share_torque reads, in its order
        self._traction_constants = (
            self._q_tyre, self._v_tyre, self._v_spin, self._i_hub_vx, self._a_motor,
            np.asarray(self._k_spin, dtype=float), np.asarray(self.torque_cap, dtype=float),
            float(info.probe_radius / info.wheel_radius), float(info.wheel_radius),
        )  # fmt: skip

    def _init_patches(self) -> None:
        info = self.info
        distinct = list({id(r): r for r in self.roads}.values())
        index = {id(r): i for i, r in enumerate(distinct)}
        scale = self.cfg.envelope_scale
        grids = [surface_grid(r, info.wheel_radius, self.cfg.tyre, scale) for r in distinct]
        self._grid = MultiSurfaceGrid(grids, [index[id(r)] for r in self.roads])
        self.mocap_pos = self.batch.bind("mocap_pos")
        self.mocap_quat = self.batch.bind("mocap_quat")
        self._tandem = self.cfg.tyre == "enveloping"
        k = self._plan_steps = 1 if self._tandem else self.cfg.patch_lookahead
        self._passes = TANDEM_PASSES if self._tandem else 1
        self._plan_pos = np.zeros((k, self.n_sim, 4, 3))
        self._plan_quat = np.zeros((k, self.n_sim, 4, 4))
        self._plan_normal = np.zeros((k, self.n_sim, 4, 3))
        self._plan_offset = np.zeros((k, self.n_sim, 4))
        self._patch_step = 0
        self._hang_q = self.info.tyre_hang_q
        sensors = self._state_sensors
        # what the kernel reads (unsprung.car.kernels._plan_car and _seat_car, in this order)
        self._patch_constants = (
            sensors.adr["wheel_pos"], sensors.adr["hub_vel"], sensors.q_tyre,
            np.asarray(self._hang_q, dtype=float), float(self.cfg.timestep),
            float(info.probe_radius), MIN_SECANT_M, self._tandem, float(info.wheel_radius),
            CAM_SHIFT * self.cfg.envelope_scale, Q_RA1, Q_RA2, sensors.v_tyre,
            sensors.adr["tyre_pos"],
        )  # fmt: skip
        patch = [self.model.body(f"{c}_patch").mocapid[0] for c in CORNERS]
        if patch != [0, 1, 2, 3]:
            raise ValueError(f"the ground patches must be the first four mocap bodies, got {patch}")

    def update_patches(self) -> None:
        """Put each ground patch under its probe for the coming step and seat the treads on
        them (:mod:`unsprung.car.contact`; compiled: :func:`unsprung.car.kernels.update_patches`).

        Patches are planned ``patch_lookahead`` steps at a time, for probe positions
        extrapolated at their current speed along x, and copied in step by step. The
        enveloping tyre plans every step: its tandem base (half of it
        :func:`unsprung.car.tyre.tandem_half_base`) follows the tyre's deflection, which a
        plan could only extrapolate — through a landing, where the base grows from 0 within
        a millisecond, 10 steps of it put loaded wheels up to 10 mm off the surface their
        deflection gives. And a seated tread has a new deflection, so a new base: a car
        whose treads were seated is planned again from the seated state and seated on
        that, up to :data:`TANDEM_PASSES` times, until none of its treads moves by more
        than :data:`SEATED_M`.

        **Seating** (the massless-tread limit). The tyre is a spring in series with the
        contact, and the 1 kg below the spring is only there to carry the contact. A MuJoCo
        contact pushes only if it already penetrates when the step starts, so a tread a hair
        above its patch would fall freely for one step, pulled down by the spring at up to
        20 000 m/s² (millimetres in 1 ms: the one-step load drops docs/physics.md
        measures). A real tread follows the road at once while the spring is compressed; so
        here a tread above its patch is moved down onto it along the tyre's axis (the
        chassis z axis, :data:`SEAT_DEPTH_M` into the patch, so that the contact is active
        when the step starts), and its velocity along the normal set to the patch's (zero:
        the patch is the secant of the probe's path), no lower than where the tread of a
        wheel in the air hangs. The tyre load is then a continuous function of where the
        hub is against the wheel-centre surface, and zero in the air. A tread that starts
        the step *inside* its patch by more than :data:`SEAT_DEPTH_M` — a wheel landing, or
        a patch rising into a tread — is seated the same way, moved up: else its load would
        lag the landing by a step (the spring still at its hanging length while the
        contact has only begun to push the tread up), an error that scales with the step.
        Treads in contact under load sit within the contact's own penetration of their
        patch and move by micrometres. The sensors that read a tread (its travel, the
        probe's position) are moved with it.
        """
        grid = self._grid
        kernels.update_patches(
            self._patch_step % self._plan_steps, self._passes, self.qpos, self.qvel,
            self.sensordata, self._state_sensors.chassis_z, self.mocap_pos, self.mocap_quat,
            grid.coefs, grid.grid_of, grid.constants, self._plan_pos, self._plan_quat,
            self._plan_normal, self._plan_offset, self._patch_constants, SEAT_DEPTH_M,
            SEATED_M,
        )  # fmt: skip
        self._patch_step += 1

    def _lateral_gains(self) -> None:
        # kinematic bicycle: ÿ = (v²/L) δ; δ = −k_y y − k_ψ ψ gives ω_n² = k_y v²/L and
        # 2ζω_n = k_ψ v / L
        w = 2 * math.pi * self.cfg.lateral_freq_hz
        wheelbase, v = self.info.wheelbase, self.speed
        self._k_y = w * w * wheelbase / (v * v)
        self._k_psi = 2 * self.cfg.lateral_damping * w * wheelbase / v

    def _place_cars(self) -> None:
        info, v = self.info, self.speed
        start = np.array([r.scored_start_m for r in self.roads])
        end = np.array([r.scored_end_m for r in self.roads])
        lead = np.maximum(5.0, self.cfg.settle_s * v)
        earliest = np.array([first_front_axle_x(r, info) for r in self.roads])
        x_front = np.maximum(start - lead, earliest)
        x_cog = x_front - info.front_axle_x
        self.batch.reset()
        self.qpos[:, 0] = x_cog
        ground = np.array([float(r.height(x, 0.0)) for r, x in zip(self.roads, x_cog, strict=True)])
        self.qpos[:, 2] = info.cog_height + ground
        yaw = self.cfg.initial_yaw_rad
        self.qpos[:, 3:7] = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        self.qvel[:, 0] = v * np.cos(yaw)
        self.qvel[:, 1] = v * np.sin(yaw)
        spin = corner_joint_index(self.model, "spin", "dofadr")
        self.qvel[:, spin] = (v / info.probe_radius)[:, None]
        self.batch.forward()
        self._refresh_sensors()
        if self.contact == "tangent":
            self.update_patches()
            self.batch.forward()
            self._refresh_sensors()
        self.t_end = (end + 0.5 - (x_cog + info.rear_axle_x)) / v
        cfg = self.cfg
        self.n_control = np.ceil(self.t_end / cfg.control_dt).astype(int)  # per simulation

    # --- the loop's plant interface ------------------------------------------------------

    def sense(self) -> CornerState:
        # compiled: proper acceleration → world vertical acceleration; hub travel up is
        # stroke down, tread travel up is tyre compression (z_u − z_r falls)
        kernels.sense_corners(self.sensordata, self._i_sense, self.info.gravity, self._sense)
        if self._measured is not None:  # what an ECU's sensors give (car.sensing)
            self._measured.apply(self.state)
        return self.state

    def actuate(self, f_c: np.ndarray) -> None:
        if kernels.any_non_finite(f_c):  # a NaN sensor or a broken law: fail that car only
            self._non_finite_force(f_c)
        if self._lag is not None:  # the actuator follows its command with a lag
            f_c = self._lag(f_c)
        # the actuator saturates: clipped here, so the force recorded is the force applied
        kernels.apply_forces(f_c, self._f_lo, self._f_hi, self.ctrl, self._a_damper)

    def _non_finite_force(self, f_c: np.ndarray) -> None:
        t = float(self.batch.bind("time")[0])
        for i, c in zip(*np.nonzero(~np.isfinite(f_c)), strict=True):
            if self.errors[i] is None:
                controller = self.group_of(i).controller.name if self.groups else "?"
                sensed = (
                    "a sensed signal is not finite"
                    if not np.isfinite(self._sense[i, :, c]).all()
                    else "from finite inputs"
                )
                self.errors[i] = SimulationError(
                    f"controller {controller!r} gave a non-finite force at corner"
                    f" {CORNERS[c]} ({sensed}); force set to 0",
                    t,
                    int(i),
                    self.run_label(int(i)),
                )
        f_c[~np.isfinite(f_c)] = 0.0

    def drive(self) -> None:
        """Speed and lateral control (called every ``driver_every`` control steps).

        The speed loop's demand is the drive torque of the whole car; with traction control
        (:meth:`share_torque`, every control step) it is shared out per wheel, else a
        quarter to each motor.
        """
        cfg, info = self.cfg, self.info
        dt = cfg.control_dt * cfg.driver_every
        error = self.speed - self.qvel[:, 0]
        w = cfg.speed_bandwidth_rad_s
        self._integral = np.clip(self._integral + error * dt, -2.0, 2.0)
        force = info.total_mass * (2 * w * error + w * w * self._integral)
        self._drive_torque = force * info.wheel_radius  # N·m at the wheels, the car's total
        if not cfg.traction_control:
            torque = np.clip(self._drive_torque[:, None] / 4, -self.torque_cap, self.torque_cap)
            self.ctrl[:, self._a_motor] = torque
        qw, qx, qy, qz = (self.qpos[:, 3 + i] for i in range(4))
        yaw = np.arctan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        if cfg.lateral_control:
            steer = -self._k_y * self.qpos[:, 1] - self._k_psi * yaw
            self.ctrl[:, self._a_steer] = np.clip(steer, -cfg.max_steer_rad, cfg.max_steer_rad)[
                :, None
            ]

    def share_torque(self) -> None:
        """Per-wheel traction control of the in-wheel motors (every control step).

        Each wheel gets the car's drive torque in proportion to its tyre load, so every tyre
        uses the same share of its grip and a wheel in the air gets none (the minimum-workload
        split of a longitudinal force; Mokhiamar & Abe, Control Engineering Practice 14,
        2006), less a wheel-speed feedback on its slip, ``k_ω·(ω − v/R)``, that holds a wheel
        at its rolling speed: in the air it brings the wheel back to the hub's speed with the
        bandwidth ``slip_bandwidth_hz`` (``k_ω = 2π f I_wheel``), the slip loop of
        in-wheel-motor traction control (Sakai, Sado & Hori, IEEE/ASME Transactions on
        Mechatronics 4, 1999). Target slip: zero, the free-rolling wheel; the traction a
        drive torque needs on the ground comes from the tyre's grip, not from slip (the
        contact has Coulomb friction, no slip curve).
        """
        kernels.share_torque(
            self.qpos, self.qvel, self.sensordata, self._drive_torque,
            self.info.tyre_constants, self._traction_constants, self.ctrl,
        )  # fmt: skip

    def advance(self, k: int) -> None:
        cfg = self.cfg
        if k % cfg.driver_every == 0:
            self.drive()
        if cfg.traction_control:
            self.share_torque()
        # a car that has driven off its scored section stops; the others go on
        ids = None if k < self._all_active_until else np.flatnonzero(self.n_control > k)
        if self.contact == "tangent":
            for _ in range(cfg.control_every):  # patches follow the wheels every physics step
                self.step_physics(ids)
        else:
            self.batch.step(ids, nstep=cfg.control_every, stage=_VEL)
        kernels.track_liftoff(self.qpos, self.qvel, self._q_tyre, self._v_tyre,
                              self.info.tyre_constants, self._liftoff_n, cfg.control_dt,
                              self._airborne_s, self._liftoff_s)  # fmt: skip
        if k % cfg.record_every == 0:
            self.recorder.record(k // cfg.record_every, self)
        if k % cfg.check_every == cfg.check_every - 1:
            self.check((k + 1) * cfg.control_dt)

    def step_physics(self, ids=None) -> None:
        """One physics step on the road: ``mj_step``, sensors, then the ground patches and
        treads of the next step (the first step's are set where the cars are placed), so the
        state recorded and checked after a step is the one the next step starts from: a
        tread seated on its patch, or hanging in the air with no load."""
        self.batch.step(ids, stage=self._step_stage)
        self._refresh_sensors()
        self.update_patches()

    def _refresh_sensors(self) -> None:
        """``sensordata`` of the state now: MuJoCo's acceleration sensors (of the last
        step), the position and velocity sensors from the state."""
        if self._state_sensors is not None:
            self._state_sensors.fill(self.qpos, self.qvel, self.sensordata, self._raw_sensors)

    # --- health checks -------------------------------------------------------------------

    def check(self, t: float) -> None:
        """Record the first failure of each simulation: NaN, warning, lift-off, off the road."""
        cfg = self.cfg
        finite = np.all(np.isfinite(self.qpos), axis=1)
        warnings = self.batch.warning[:, :, 1].sum(axis=1)
        new_warning = warnings > self._warnings
        self._warnings = warnings
        half_width = self._half_width
        for i in range(self.n_sim):
            if self.errors[i] is not None or t > self.n_control[i] * cfg.control_dt:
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
            elif abs(self.qpos[i, 1]) > half_width[i] - OFF_ROAD_MARGIN_M:
                reason = f"left the road (lateral offset {self.qpos[i, 1]:+.2f} m)"
            if reason:
                self.errors[i] = SimulationError(reason, t, i, self.run_label(i))
        self._liftoff_s[:] = self._airborne_s  # the next check's longest starts from now

    def controller_failed(self, rows: slice, t: float, controller, exc: Exception) -> None:
        """A controller raised: its simulations fail with the reason; the others go on."""
        reason = f"controller {controller.name!r} raised {type(exc).__name__}: {exc}"
        for i in range(*rows.indices(self.n_sim)):
            if self.errors[i] is None:
                self.errors[i] = SimulationError(reason, t, i, self.run_label(i))

    def road_view(self, rows: slice):
        """The road ahead of the cars ``rows``, for a law with road preview
        (:class:`unsprung.car.road_view.PlantRoadView`)."""
        from unsprung.car.road_view import PlantRoadView

        radius, tyre, scale = self.info.wheel_radius, self.cfg.tyre, self.cfg.envelope_scale
        cars = range(*rows.indices(self.n_sim))
        grids = [surface_grid(self.roads[i], radius, tyre, scale) for i in cars]
        return PlantRoadView(self, rows, grids)

    def run_label(self, i: int) -> str:
        """Simulation ``i`` in words: its road, speed and controller."""
        controller = self.group_of(i).controller.name if self.groups else "?"
        return f"{self.roads[i].name} at {3.6 * self.speed[i]:g} km/h, {controller}"

    def group_of(self, i: int):
        """The controller group that drives simulation ``i`` (the loop checks there is one)."""
        return next(g for g in self.groups if i in range(*g.rows.indices(self.n_sim)))


def seat_sensor_columns(model) -> np.ndarray:
    """sensordata columns of the seats' accelerometers (x, y, z of each seat in
    :data:`SEATS` order), or none if the model lacks one of them."""
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"seat_{s}_acc") for s in SEATS]
    if min(ids) < 0:
        return np.zeros(0, dtype=int)
    return np.array([model.sensor_adr[k] + j for k in ids for j in range(3)], dtype=int)
