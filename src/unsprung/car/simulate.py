"""Full-car runs: the car on a road at a speed under a suspension controller, one or many.

``simulate(road, speed_kmh, controller)`` runs one car; ``simulate_batch`` runs one car per
controller on the same road and speed, and ``simulate_cases`` any mix of roads, speeds and
controllers, in one ``mujoco.batch.Batch`` (controllers work on ``(n_sim, 4)`` arrays, so
the Python cost is per batch step, not per car). They return
:class:`~unsprung.car.trace.Run` objects with a trace and KPIs.

Defaults (:class:`SimConfig`): physics step 1 ms (RK4, models/iwm_car.xml), suspension control every
physics step (1 kHz, force held over the step), speed and lateral control at 50 Hz,
recording every step. Sensing is ideal — velocities, strokes and tyre deflection of the
current state; accelerations from the last physics step (an accelerometer sample 1 ms old)
— and the STFT controller samples its corner's sprung acceleration at 100 Hz.

The car starts at its static equilibrium on the flat lead-in, at speed (wheels rolling),
2.5 s (or as much as the lead-in allows) before its front axle reaches the scored
section; metrics cover the time from the front axle entering the scored section to the
rear axle leaving it.

Driver: a PI speed controller (drive force m·(2ω·e + ω²·∫e) on the speed error e, ω = 5
rad/s, updated at 50 Hz) shares the drive force equally between the four in-wheel motors,
each torque capped at half of what its tyre can carry at rest (0.5·μ·F_z0·R); a lateral
controller steers the front wheels on the centre line (kinematic bicycle model,
gains scheduled with speed for a 0.3 Hz, ζ = 0.9 lateral response).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from unsprung.car.config import SOLVERS, SimConfig, check_speed
from unsprung.car.plant import FullCarPlant, check_road_fits
from unsprung.car.recorder import Recorder
from unsprung.car.trace import Run, build_trace, recorded_rows, run_kpis
from unsprung.car.vehicle import CarInfo, build_car, vehicle_label
from unsprung.control.controllers import Controller
from unsprung.control.loop import ControllerGroup, run_closed_loop
from unsprung.control.registry import build_controller
from unsprung.errors import InputError

#: A controller: a registry name, ``(name, parameter overrides)``, or a callable that builds
#: a :class:`~unsprung.control.controllers.Controller` from the corners' quarter cars. Among
#: the overrides, ``c_a`` (N·s/m) is the active damping of the corners' quarter cars (the
#: laws' gain, and what the mixed laws' crossovers are computed with).
ControllerSpec = str | tuple[str, dict] | Callable


def build_controllers(specs: Sequence[ControllerSpec], info: CarInfo) -> list[Controller]:
    """The controllers of ``specs`` for the car ``info`` (raises what the laws raise)."""
    corners = info.quarter_cars()
    out = []
    for spec in specs:
        if callable(spec):
            out.append(spec(corners))
            continue
        name, params = (spec, {}) if isinstance(spec, str) else (spec[0], dict(spec[1]))
        c_a = params.pop("c_a", None)
        quarter = corners if c_a is None else info.quarter_cars(float(c_a))
        out.append(build_controller(name, quarter, **params))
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
    progress: Callable[[float, int], None] | None = None,
    contact: str = "tangent",
    vehicle_params: dict | None = None,
) -> list[Run]:
    """Run every case in one batch (cars on different roads at different speeds).

    Cars are grouped by controller so each controller drives one contiguous block; the
    runs come back in the order of ``cases``. A car stops when its rear axle leaves its
    scored section. With ``contact`` other than ``tangent`` every case must be on the same
    road (the road is then part of the model). A run that fails carries its
    :class:`SimulationError` in ``Run.error`` and the others go on. ``vehicle_params``
    changes the car's parameters (:func:`unsprung.car.vehicle.car_spec`). ``progress(share,
    car_steps)`` is called about 50 times with the batch's share done and its car-steps so
    far (one physics step of one car each).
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
        road_of[0] if contact != "tangent" else None,
        vehicle,
        cfg.timestep,
        contact,
        params=vehicle_params,
    )
    apply_solver(model, cfg.solver)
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
        (ctrl,) = build_controllers([spec], info)
        try:  # a law that cannot run at the control rate (STFT off its sensor's) says so now
            ctrl.reset(1, cfg.control_dt * cfg.control_hold)
        except ValueError as exc:
            raise InputError(f"controller {ctrl.name!r}: {exc}") from None
        groups.append(ControllerGroup(ctrl, slice(start, start + len(members))))
        start += len(members)
    n_control = int(plant.n_control.max())
    plant.recorder = Recorder(plant, int(math.ceil(n_control / cfg.record_every)))
    plant.groups = groups
    loop_start = time.perf_counter()
    run_closed_loop(plant, groups, n_control, _with_car_steps(progress, plant.n_control))
    loop_wall = time.perf_counter() - loop_start
    wall = time.perf_counter() - wall
    runs: list[Run | None] = [None] * len(cases)
    for sim, i in enumerate(order):
        case = cases[i]
        ctrl = plant.group_of(sim).controller
        run = Run(
            road_of[i].name,
            case.speed_kmh,
            ctrl.name,
            vehicle_label(vehicle),
            functools.partial(build_trace, plant, sim),
            info,
            plant.errors[sim],
        )
        run.wall_time_s = wall / len(cases)
        run.loop_wall_s = loop_wall
        run.crossovers_hz = getattr(ctrl, "crossovers", None)
        run.steps = recorded_rows(plant, sim)
        run.kpis = run_kpis(run, road_of[i])
        if len(cases) > 1:  # one run at a time holds its signals (Run.trace)
            run.release_trace()
        runs[i] = run
    return runs


def apply_solver(model, name: str) -> None:
    """Set the constraint solver of ``model`` to the settings :data:`SOLVERS` names."""
    for field, value in SOLVERS[name].items():
        if field == "warmstart":
            bit = int(mujoco.mjtDisableBit.mjDSBL_WARMSTART)
            model.opt.disableflags = (
                model.opt.disableflags & ~bit if value else model.opt.disableflags | bit
            )
        else:
            setattr(model.opt, field, value)


def _controller_key(spec: ControllerSpec):
    if isinstance(spec, str):
        return spec
    if callable(spec):
        return id(spec)
    return (spec[0], tuple(sorted((k, repr(v)) for k, v in spec[1].items())))


def simulate_batch(
    road,
    speed_kmh: float,
    controllers: Sequence[ControllerSpec],
    vehicle: str = "iwm",
    config: SimConfig | None = None,
    progress: Callable[[float, int], None] | None = None,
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
    progress: Callable[[float, int], None] | None = None,
) -> Run:
    """Run one car; raise :class:`SimulationError` if it fails."""
    (run,) = simulate_batch(road, speed_kmh, [controller], vehicle, config, progress)
    if run.error is not None:
        raise run.error
    return run


def _with_car_steps(progress, n_control: np.ndarray):
    """The loop's ``progress(share)`` as ``progress(share, car_steps)``: each car counts its
    steps until its own end (``n_control`` per car)."""
    if progress is None:
        return None
    n_max = int(n_control.max())

    def report(share: float) -> None:
        progress(share, int(np.minimum(round(share * n_max), n_control).sum()))

    return report
