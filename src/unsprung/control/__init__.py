"""Suspension control: every law of the thesis in one vectorised form.

- :mod:`~unsprung.control.laws`: the laws as functions of corner-state arrays;
- :mod:`~unsprung.control.controllers`: the laws as objects with parameters and state;
- :mod:`~unsprung.control.estimators`: the STFT frequency estimator;
- :mod:`~unsprung.control.lqr`: the LQR design;
- :mod:`~unsprung.control.registry`: CLI names, parameters with units, sensed signals.
"""

from unsprung.control.controllers import Controller
from unsprung.control.registry import LAWS, build_controller, get_law, law_names
from unsprung.control.state import CornerState

__all__ = ["LAWS", "Controller", "CornerState", "build_controller", "get_law", "law_names"]
