"""Settings of a full-car run, shared by the simulation and the plant it steps.

:class:`SimConfig` holds the physics step, the control, driver and recording rates, the
driver's gains and the failure checks; :func:`check_speed` validates a driving speed. No
mujoco import here, so the CLI's argument parser can use :data:`MAX_SPEED_KMH` cheaply.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from unsprung.car.sensing import SENSING
from unsprung.car.tyre import SHAPES
from unsprung.errors import InputError

#: The highest driving speed a run accepts, km/h.
MAX_SPEED_KMH = 200.0
#: The default physics step, s (:class:`SimConfig`).
DEFAULT_TIMESTEP_S = 5e-4


@dataclass(frozen=True)
class SimConfig:
    """Settings of a full-car run (SI units; speeds in km/h only at the CLI).

    The control step is ``timestep × control_every`` (1 ms by default); to change the
    physics step under the same control step, use :meth:`at_timestep`.
    """

    # physics step 0.5 ms under a 1 ms control step: the largest step that divides the
    # control step with every KPI of the 16 convergence runs within its tolerance of the
    # limit (1 ms: 60 of 64; docs/physics.md, "Integrator and time step")
    timestep: float = DEFAULT_TIMESTEP_S
    control_every: int = 2  # physics steps a control step
    # the driver and the checks count control steps: 50 Hz and 10 Hz
    driver_every: int = 20
    record_every: int = 1
    nthread: int | None = None  # None: one per simulation, up to the CPUs
    friction: float = 1.0
    torque_cap_fraction: float = 0.5
    # PI speed loop ω (rad/s): the lowest that holds every default run's 1 s average speed
    # within 1 % (docs/physics.md, "The driver")
    speed_bandwidth_rad_s: float = 5.0
    # per-wheel traction control of the in-wheel motors (FullCarPlant.share_torque): the
    # demand shared by tyre load, and a slip loop of this bandwidth holding each wheel at its
    # rolling speed; False: a quarter of the demand to each motor, whatever its load
    traction_control: bool = True
    slip_bandwidth_hz: float = 20.0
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
    tyre: str = "enveloping"  # the wheel-centre surface: unsprung.car.tyre.SHAPES
    # factor on the enveloping tyre's length: its cam's semi-axis along the road and its
    # tandem base (unsprung.car.tyre); 1 is Schmeitz's fit for the documented tyre
    envelope_scale: float = 1.0
    # the constraint solver: "model" as models/iwm_car.xml sets it, or "strict", a reference
    # converged far tighter (SOLVERS; scripts/solver_check.py compares the two)
    solver: str = "model"
    # what the laws read: "ideal" (the exact state) or "realistic" (accelerometers with noise
    # and bias, velocities integrated from them, a noisy stroke sensor: unsprung.car.sensing)
    sensing: str = "ideal"
    actuator_lag_s: float = 0.0  # first-order lag of the suspension actuator, s (0: none)
    sensor_seed: int = 0  # seed of the realistic sensors' bias and noise
    # the rate the laws update their force at, Hz (zero-order hold between); None: every
    # control step. Sensors, actuator and recording stay at the control rate.
    control_rate_hz: float | None = None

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
        if self.tyre not in SHAPES:
            raise InputError(
                f"SimConfig: tyre must be one of {', '.join(SHAPES)}, got {self.tyre!r}"
            )
        if self.sensing not in SENSING:
            raise InputError(
                f"SimConfig: sensing must be one of {', '.join(SENSING)}, got {self.sensing!r}"
            )
        if self.solver not in SOLVERS:
            raise InputError(
                f"SimConfig: solver must be one of {', '.join(SOLVERS)}, got {self.solver!r}"
            )
        if self.control_rate_hz is not None:
            self._check_control_rate()
        if self.nthread is not None and (not isinstance(self.nthread, int) or self.nthread < 1):
            raise InputError(
                f"SimConfig: nthread must be None or a positive integer, got {self.nthread!r}"
            )

    def at_timestep(self, timestep: float) -> SimConfig:
        """The same settings at another physics step: the control step (sensing, the laws,
        actuation, traction control, the record) keeps its period in time where the new step
        divides it, so a finer step refines the physics under the same 1 kHz controller; the
        driver and checks keep theirs (50 Hz and 10 Hz by default) in either case.

        At a coarser step the control runs every physics step. Why the control step keeps
        its rate: a law sampled at the physics rate holds its force for one step, a delay of
        half a step that halves with the step, so a time-step study would count the
        controller's faster sampling as integration error (docs/physics.md).
        """
        period = self.timestep * self.control_every
        control_every = max(1, round(period / timestep))
        scale = period / (timestep * control_every)  # old control steps per new one
        return replace(
            self,
            timestep=timestep,
            control_every=control_every,
            driver_every=max(1, round(self.driver_every * scale)),
            check_every=max(1, round(self.check_every * scale)),
        )

    @property
    def control_dt(self) -> float:
        return self.timestep * self.control_every

    @property
    def control_hold(self) -> int:
        """Control steps a law's force is held for (1 unless ``control_rate_hz`` is set)."""
        if self.control_rate_hz is None:
            return 1
        return round(1.0 / (self.control_rate_hz * self.control_dt))

    def _check_control_rate(self) -> None:
        rate, top = self.control_rate_hz, 1.0 / self.control_dt
        if isinstance(rate, bool) or not isinstance(rate, int | float) or not 1.0 <= rate <= top:
            raise InputError(
                f"SimConfig: control_rate_hz must be a number in [1, {top:g}] Hz, got {rate!r}"
            )
        hold = top / rate
        if abs(hold - round(hold)) > 1e-9 * hold:
            raise InputError(
                f"SimConfig: control_rate_hz {rate:g} Hz is not a whole fraction of the"
                f" {top:g} Hz control step"
            )


#: Constraint-solver settings by name (fields of MjOption; ``warmstart`` the flag): "model"
#: changes nothing; "strict" warm-starts and converges to 1e-12 with room for 1000
#: iterations, a reference the default's KPIs are checked against.
SOLVERS = {
    "model": {},
    "strict": {"warmstart": True, "tolerance": 1e-12, "iterations": 1000, "ls_tolerance": 1e-4},
}


#: (field, lowest, highest) of the numeric SimConfig settings; an int bound means an int field.
_CONFIG_BOUNDS = (
    ("timestep", 1e-5, 0.01),
    ("control_every", 1, 1000),
    ("driver_every", 1, 100_000),
    ("record_every", 1, 1000),
    ("friction", 0.05, 5.0),
    ("torque_cap_fraction", 0.0, 1.0),
    ("speed_bandwidth_rad_s", 0.0, 100.0),
    ("slip_bandwidth_hz", 0.1, 200.0),
    ("lateral_freq_hz", 0.01, 5.0),
    ("lateral_damping", 0.0, 10.0),
    ("max_steer_rad", 0.0, 0.35),
    ("patch_lookahead", 1, 1000),
    ("initial_yaw_rad", -0.5, 0.5),
    ("settle_s", 0.0, 60.0),
    ("max_liftoff_s", 0.0, 3600.0),
    ("liftoff_fraction", 0.0, 1.0),
    ("check_every", 1, 100_000),
    ("actuator_lag_s", 0.0, 0.5),
    ("envelope_scale", 0.25, 4.0),
    ("sensor_seed", 0, 2**31 - 1),
)


def check_speed(speed_kmh: float) -> float:
    """Validate a speed (km/h) and return it in m/s."""
    if not isinstance(speed_kmh, int | float) or not math.isfinite(speed_kmh):
        raise InputError(f"speed must be a number in km/h, got {speed_kmh!r}")
    if not 0 < speed_kmh <= MAX_SPEED_KMH:
        raise InputError(f"speed {speed_kmh:g} km/h is outside (0, {MAX_SPEED_KMH:g}] km/h")
    return speed_kmh / 3.6
