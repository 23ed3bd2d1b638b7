"""The closed-loop step loop shared by the quarter-car rig and the full car.

A *plant* owns the MuJoCo batch and knows how to sense its corners and apply forces; the
loop asks it for the corner state at every control step, lets each controller compute the
force for its own block of simulations, hands the forces back, records, and advances the
physics by the number of physics steps per control step::

    for k in range(n_control):
        state = plant.sense()            # CornerState (n_sim, n_corner), filled in place
        compiled.forces(state, f_c)      # every built-in law with a compiled form, one call
        for group in python_groups:      # each other controller owns a contiguous block
            f_c[group.rows] = group.controller(group.state)
        plant.actuate(f_c)
        plant.advance(k)                 # physics steps, inputs, checks, recording

Controllers see views of the plant's state arrays (made once, never copied), so the Python
cost per control step is one call for the compiled laws (:mod:`unsprung.control.law_kernels`)
and one per other controller (a law of one's own, the STFT and H2 laws, the preview laws),
not one per simulation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from unsprung.control.controllers import Controller
from unsprung.control.state import CornerState


class Plant(Protocol):
    """What the loop needs from a simulated vehicle.

    ``mode`` (int8) and ``f_est`` (float) are ``(n_sim, n_corner)`` arrays the controllers
    write their switching mode and estimated frequency into, for the plant to record.
    ``control_hold`` is the number of control steps a law's force is held for (1: a new
    force every control step).
    """

    n_sim: int
    n_corner: int
    dt_control: float
    control_hold: int
    state: CornerState
    mode: np.ndarray
    f_est: np.ndarray

    def sense(self) -> CornerState: ...

    def actuate(self, f_c: np.ndarray) -> None: ...

    def advance(self, k: int) -> None: ...

    def controller_failed(self, rows: slice, t: float, controller, exc: Exception) -> None:
        """A controller raised at time ``t`` (s) for the simulations ``rows``: fail them and
        go on with the others, or re-raise ``exc`` if the plant cannot fail a part of its
        batch."""


@dataclass
class ControllerGroup:
    """A controller and the block of simulations ``rows`` it drives."""

    controller: Controller
    rows: slice
    state: CornerState | None = None


def assign(controllers: Sequence[Controller], sims_each: int = 1) -> list[ControllerGroup]:
    """Give each controller a contiguous block of ``sims_each`` simulations, in order."""
    return [
        ControllerGroup(c, slice(i * sims_each, (i + 1) * sims_each))
        for i, c in enumerate(controllers)
    ]


def run_closed_loop(
    plant: Plant,
    groups: Sequence[ControllerGroup],
    n_control: int,
    progress: Callable[[float], None] | None = None,
    n_reports: int = 50,
) -> None:
    """Run ``n_control`` control steps of ``plant`` under ``groups``.

    Each controller is reset for its block size and its period first: the plant's control
    period times ``plant.control_hold``, the control steps a law's force is held for; a law
    that reads the road ahead (``needs_road``) is then given the plant's
    ``road_view(rows)`` (:class:`unsprung.control.road_ahead.RoadView`); the
    plant is sensed, actuated and advanced every control step. A controller that raises is
    reported to ``plant.controller_failed`` and replaced by no force if the plant goes on.
    ``progress`` is called with the fraction done about ``n_reports`` times.
    """
    hold = plant.control_hold
    covered = np.zeros(plant.n_sim, dtype=int)
    for g in groups:
        covered[g.rows] += 1
        n = len(range(*g.rows.indices(plant.n_sim)))
        g.controller.reset(n, plant.dt_control * hold, plant.mode[g.rows], plant.f_est[g.rows])
        if getattr(g.controller, "needs_road", False):  # a law with road preview
            if not hasattr(plant, "road_view"):
                raise ValueError(
                    f"{g.controller.name}: the law reads the road ahead, which this plant"
                    f" ({type(plant).__name__}) does not give"
                )
            g.controller.attach_road(plant.road_view(g.rows))
        g.state = plant.state.rows(g.rows)
    if np.any(covered != 1):
        raise ValueError("every simulation must be driven by exactly one controller")
    f_c = np.zeros((plant.n_sim, plant.n_corner))
    compiled = compiled_laws(groups, plant.n_sim, plant.n_corner)
    blocks = [[g.controller, g.rows, g.state] for g in groups if not g.controller.runs_compiled]
    report = max(1, n_control // n_reports) if progress else n_control + 1
    sensed = plant.state  # the plant fills it in place
    for k in range(n_control):
        plant.sense()
        if compiled is not None and k % hold == 0:  # every built-in law's force, one call
            compiled.forces(sensed, f_c, plant.mode)
        for block in blocks if k % hold == 0 else ():  # between updates the force is held
            controller, rows, state = block
            try:
                f_c[rows] = controller(state)
            except Exception as exc:  # noqa: BLE001 - any failure of a law is reported
                # a plant that can fail some simulations goes on with the others, their
                # controller replaced by no force; one that cannot re-raises here
                plant.controller_failed(rows, k * plant.dt_control, controller, exc)
                block[0] = _no_force
                f_c[rows] = 0.0
        plant.actuate(f_c)
        plant.advance(k)
        if k % report == report - 1:
            progress((k + 1) / n_control)


def compiled_laws(groups: Sequence[ControllerGroup], n_sim: int, n_corner: int):
    """The :class:`unsprung.control.law_kernels.LawTable` of the groups whose controller
    runs compiled (:attr:`~unsprung.control.controllers.Controller.runs_compiled`), or None
    if none does."""
    blocks = [(g.rows, *g.controller.compiled()) for g in groups if g.controller.runs_compiled]
    if not blocks:
        return None
    from unsprung.control.law_kernels import LawTable  # numba: not at the CLI's start

    return LawTable.of(blocks, n_sim, n_corner)


def _no_force(state: CornerState) -> np.ndarray:
    return np.zeros_like(state.zs_dot)
