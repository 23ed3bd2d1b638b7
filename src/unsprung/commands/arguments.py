"""Argument types shared by the commands: each rejects a bad value with its own message."""

from __future__ import annotations

import argparse
import math


def speed_kmh(text: str) -> float:
    """A driving speed in km/h, in (0, :data:`unsprung.car.config.MAX_SPEED_KMH`]."""
    from unsprung.car.config import MAX_SPEED_KMH  # here: the parser is built without mujoco

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or not 0 < value <= MAX_SPEED_KMH:
        raise argparse.ArgumentTypeError(f"speed {text} km/h is outside (0, {MAX_SPEED_KMH:g}]")
    return value


#: Physics steps ``unsprung run --timestep`` accepts, s: the default is 0.5 ms; finer steps
#: are the convergence check, coarser ones than 2 ms would no longer resolve the tyre contact.
TIMESTEP_RANGE_S = (1e-5, 2e-3)


def timestep_s(text: str) -> float:
    """A physics time step in seconds, within :data:`TIMESTEP_RANGE_S`."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    lo, hi = TIMESTEP_RANGE_S
    if not math.isfinite(value) or not lo <= value <= hi:
        raise argparse.ArgumentTypeError(f"time step {text} s is outside [{lo:g}, {hi:g}]")
    return value


def worker_count(text: str) -> int:
    """A number of worker processes, at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"--jobs must be at least 1, got {value}")
    return value


def seed_count(text: str) -> int:
    """A number of road seeds, 1 to 100."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if not 1 <= value <= 100:
        raise argparse.ArgumentTypeError(f"--seeds must be in [1, 100], got {value}")
    return value


def add_jobs_option(p: argparse.ArgumentParser) -> None:
    """``--jobs N``: worker processes (default one per CPU; 1 runs in this process)."""
    p.add_argument(
        "--jobs",
        type=worker_count,
        default=None,
        metavar="N",
        help="worker processes (default: one per CPU; 1 runs in this process)",
    )


def add_tyre_option(p: argparse.ArgumentParser) -> None:
    """``--tyre rigid|enveloping``: the surface the wheel centres ride on."""
    from unsprung.car.tyre import TYRES  # numpy only: the parser stays light

    p.add_argument(
        "--tyre",
        choices=TYRES,
        default=TYRES[0],
        help="enveloping (default: a deformable tyre's effective road, MF-Swift's tandem "
        "elliptical cam) or rigid (a rigid 0.2 m wide disc); see docs/physics.md",
    )


def bounded_number(option: str, low: float, high: float, unit: str):
    """An argparse type: a number in [low, high] ``unit``, with the option named in its error."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"{option} must be in [{low:g}, {high:g}] {unit}, got {value:g}"
            )
        return value

    return parse


#: An actuator time constant, s; a control rate, Hz (SimConfig checks it against the step).
lag_s = bounded_number("--actuator-lag", 0.0, 0.5, "s")
rate_hz = bounded_number("--control-rate", 1.0, 1000.0, "Hz")


def add_sensing_options(p: argparse.ArgumentParser) -> None:
    """``--sensing ideal|realistic``, ``--actuator-lag S`` (unsprung.car.sensing) and
    ``--control-rate HZ``."""
    from unsprung.car.sensing import SENSING  # numpy only: the parser stays light

    p.add_argument(
        "--sensing",
        choices=SENSING,
        default=SENSING[0],
        help="what the laws read: ideal (the exact state, default) or realistic "
        "(accelerometers with noise and bias, velocities integrated from them, a noisy "
        "stroke sensor; docs/physics.md)",
    )
    p.add_argument(
        "--actuator-lag",
        type=lag_s,
        default=0.0,
        metavar="S",
        help="first-order lag of the suspension actuator, s (default 0: none)",
    )
    p.add_argument(
        "--control-rate",
        type=rate_hz,
        default=None,
        metavar="HZ",
        help="rate the law updates its force at, held between updates (default: every"
        " control step, 1 kHz); sensors, actuator and recording stay at the control rate",
    )


def add_vehicle_option(p: argparse.ArgumentParser) -> None:
    """``--vehicle VEHICLE``: a named variant of the car or an MJCF file built like it."""
    p.add_argument(
        "--vehicle",
        default="iwm",
        metavar="VEHICLE",
        help="iwm, conventional, or an MJCF file built like models/iwm_car.xml",
    )


def add_output_options(p: argparse.ArgumentParser, default_out: str = "results") -> None:
    """``--out DIR`` and ``--no-rrd``: where a comparison writes, and without recordings."""
    p.add_argument(
        "--out",
        default=default_out,
        metavar="DIR",
        help=f"output directory (default {default_out})",
    )
    p.add_argument("--no-rrd", action="store_true", help="do not write rerun recordings")


def sim_config(args: argparse.Namespace, timestep_s: float | None = None):
    """The :class:`~unsprung.car.config.SimConfig` of ``--tyre`` and the sensing options, at
    the physics step ``timestep_s`` (default :data:`~unsprung.car.config.DEFAULT_TIMESTEP_S`),
    the control step kept at 1 ms where the step divides it.

    The control rate is set last: it is checked against the control step it runs at (a
    rate must divide the control rate).
    """
    from dataclasses import replace

    from unsprung.car.config import SimConfig

    config = SimConfig(tyre=args.tyre, sensing=args.sensing, actuator_lag_s=args.actuator_lag)
    if timestep_s is not None:
        config = config.at_timestep(timestep_s)
    return replace(config, control_rate_hz=args.control_rate)
