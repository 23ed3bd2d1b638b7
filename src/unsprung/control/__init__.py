"""Suspension control: every law of the thesis in one vectorised form.

- :mod:`~unsprung.control.state`: :class:`CornerState`, the corner signals every law reads;
- :mod:`~unsprung.control.laws`: the laws as functions of corner-state arrays;
- :mod:`~unsprung.control.law_kernels`: the built-in laws compiled (numba), one call per
  control step for every car whose law has a compiled form;
- :mod:`~unsprung.control.controllers`: the laws as objects with parameters and state;
- :mod:`~unsprung.control.estimators`: the STFT frequency estimator;
- :mod:`~unsprung.control.lqr`: the LQR design;
- :mod:`~unsprung.control.h2`: the H2-optimal full-state law on weighted comfort;
- :mod:`~unsprung.control.preview`: optimal road preview for it (feedforward, cost, powers);
- :mod:`~unsprung.control.road_ahead`: where a previewing law's road comes from (wheelbase,
  a look-ahead sensor, the true road) as a delay chain;
- :mod:`~unsprung.control.preview_laws`: the laws with road preview (``h2-preview``,
  ``sh-preview``);
- :mod:`~unsprung.control.loop`: the closed-loop step loop shared by the rig and the car;
- :mod:`~unsprung.control.registry`: CLI names, parameters with units, sensed signals.
"""

from unsprung.control.controllers import Controller
from unsprung.control.registry import LAWS, build_controller, get_law, law_names
from unsprung.control.state import CornerState

__all__ = ["LAWS", "Controller", "CornerState", "build_controller", "get_law", "law_names"]
