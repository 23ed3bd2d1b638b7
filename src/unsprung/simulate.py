"""Full-car runs: the car on a road at a speed under a suspension controller, one or many.

``simulate(road, speed_kmh, controller)`` runs one car; ``simulate_batch`` runs one car per
controller on the same road and speed, and ``simulate_cases`` any mix of roads, speeds and
controllers, in one ``mujoco.batch.Batch`` (controllers work on ``(n_sim, 4)`` arrays, so
the Python cost is per batch step, not per car). They return
:class:`~unsprung.run.Run` objects with a trace and KPIs.

Defaults (:class:`SimConfig`): physics step 1 ms (implicitfast), suspension control every
physics step (1 kHz, force held over the step), speed and lateral control at 50 Hz,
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
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from unsprung.control.controllers import Controller
from unsprung.control.registry import build_controller
from unsprung.errors import InputError
from unsprung.loop import ControllerGroup, run_closed_loop
from unsprung.plant import FullCarPlant, Recorder, check_road_fits
from unsprung.run import Run, build_trace, run_kpis
from unsprung.vehicle import CarInfo, build_car, vehicle_label

MAX_SPEED_KMH = 200.0
#: A controller: a registry name, ``(name, parameter overrides)``, or a callable that builds
#: a :class:`~unsprung.control.controllers.Controller` from the corners' quarter cars.
ControllerSpec = str | tuple[str, dict] | Callable


@dataclass(frozen=True)
class SimConfig:
    """Settings of a full-car run (SI units; speeds in km/h only at the CLI)."""

    timestep: float = 1e-3
    control_every: int = 1
    driver_every: int = 20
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

    def __post_init__(self):
        for name, low, high in _CONFIG_BOUNDS:
            value = getattr(self, name)
            integer = isinstance(low, int)
            ok_type = isinstance(value, int) if integer else isinstance(value, int | float)
            if isinstance(value, bool) or not ok_type or not (low <= value <= high):
                kind = "an integer" if integer else "a number"
                raise InputError(
                    f"SimConfig: {name} must be {kind} in [{low:g}, {high:g}], got {value!r}"
                )
        if self.nthread is not None and (not isinstance(self.nthread, int) or self.nthread < 1):
            raise InputError(
                f"SimConfig: nthread must be None or a positive integer, got {self.nthread!r}"
            )

    @property
    def control_dt(self) -> float:
        return self.timestep * self.control_every


#: (field, lowest, highest) of the numeric SimConfig settings; an int bound means an int field.
_CONFIG_BOUNDS = (
    ("timestep", 1e-5, 0.01),
    ("control_every", 1, 1000),
    ("driver_every", 1, 100_000),
    ("record_every", 1, 1000),
    ("friction", 0.05, 5.0),
    ("torque_cap_fraction", 0.0, 1.0),
    ("speed_bandwidth_rad_s", 0.0, 100.0),
    ("lateral_freq_hz", 0.01, 5.0),
    ("lateral_damping", 0.0, 10.0),
    ("max_steer_rad", 0.0, 0.35),
    ("patch_lookahead", 1, 1000),
    ("initial_yaw_rad", -0.5, 0.5),
    ("settle_s", 0.0, 60.0),
    ("max_liftoff_s", 0.0, 3600.0),
    ("liftoff_fraction", 0.0, 1.0),
    ("check_every", 1, 100_000),
)


def check_speed(speed_kmh: float) -> float:
    """Validate a speed (km/h) and return it in m/s."""
    if not isinstance(speed_kmh, int | float) or not math.isfinite(speed_kmh):
        raise InputError(f"speed must be a number in km/h, got {speed_kmh!r}")
    if not 0 < speed_kmh <= MAX_SPEED_KMH:
        raise InputError(f"speed {speed_kmh:g} km/h is outside (0, {MAX_SPEED_KMH:g}] km/h")
    return speed_kmh / 3.6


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


@dataclass(frozen=True)
class Case:
    """One run of a batch: a road, a speed (km/h) and a controller."""

    road: object  # Road, or anything load_road accepts
    speed_kmh: float
    controller: ControllerSpec


def simulate_cases(
    cases: Sequence[Case],
    vehicle: str = "iwm",
    config: SimConfig | None = None,
    progress: Callable[[float], None] | None = None,
    contact: str = "tangent",
) -> list[Run]:
    """Run every case in one batch (cars on different roads at different speeds).

    Cars are grouped by controller so each controller drives one contiguous block; the
    runs come back in the order of ``cases``. A car stops when its rear axle leaves its
    scored section. With ``contact`` other than ``tangent`` every case must be on the same
    road (the road is then part of the model). A run that fails carries its
    :class:`SimulationError` in ``Run.error`` and the others go on.
    """
    from unsprung.road import Road, load_road

    cfg = config or SimConfig()
    if not cases:
        raise InputError("no runs given")
    roads = {}
    for case in cases:
        check_speed(case.speed_kmh)
        key = case.road if isinstance(case.road, str) else id(case.road)
        if key not in roads:
            roads[key] = case.road if isinstance(case.road, Road) else load_road(case.road)
    road_of = [roads[c.road if isinstance(c.road, str) else id(c.road)] for c in cases]
    if contact != "tangent" and len(roads) > 1:
        raise InputError(f"contact {contact!r} puts the road in the model: one road per batch")
    model, info = build_car(
        road_of[0] if contact != "tangent" else None, vehicle, cfg.timestep, contact
    )
    for road in roads.values():
        check_road_fits(road, info)
    # sims ordered by controller, so that each controller object drives one block of cars
    keys = [_controller_key(c.controller) for c in cases]
    kinds = list(dict.fromkeys(keys))
    order = sorted(range(len(cases)), key=lambda i: (kinds.index(keys[i]), i))
    wall = time.perf_counter()
    plant = FullCarPlant(
        model,
        info,
        [road_of[i] for i in order],
        [cases[i].speed_kmh / 3.6 for i in order],
        cfg,
        contact,
    )
    groups, start = [], 0
    for kind in kinds:
        members = [i for i in order if keys[i] == kind]
        spec = cases[members[0]].controller
        (ctrl,) = _build_controllers([spec], info)
        groups.append(ControllerGroup(ctrl, slice(start, start + len(members))))
        start += len(members)
    n_control = int(plant.n_control.max())
    plant.recorder = Recorder(plant, int(math.ceil(n_control / cfg.record_every)))
    plant.groups = groups
    loop_start = time.perf_counter()
    run_closed_loop(plant, groups, n_control, progress)
    loop_wall = time.perf_counter() - loop_start
    wall = time.perf_counter() - wall
    runs: list[Run | None] = [None] * len(cases)
    for sim, i in enumerate(order):
        case = cases[i]
        ctrl = plant.group_of(sim).controller
        trace = build_trace(plant, sim)
        run = Run(
            road_of[i].name,
            case.speed_kmh,
            ctrl.name,
            vehicle_label(vehicle),
            trace,
            info,
            plant.errors[sim],
        )
        run.wall_time_s = wall / len(cases)
        run.loop_wall_s = loop_wall
        run.crossovers_hz = getattr(ctrl, "crossovers", None)
        run.kpis = run_kpis(run, road_of[i])
        runs[i] = run
    return runs


def _controller_key(spec: ControllerSpec):
    if isinstance(spec, str):
        return spec
    if callable(spec):
        return id(spec)
    return (spec[0], tuple(sorted(spec[1].items())))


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
    accepts. See :func:`simulate_cases`.
    """
    if not controllers:
        raise InputError("no controllers given")
    cases = [Case(road, speed_kmh, c) for c in controllers]
    return simulate_cases(cases, vehicle, config, progress, contact)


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
