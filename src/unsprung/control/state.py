"""The corner state every controller reads.

All fields are arrays of shape ``(n_sim, n_corner)`` (a quarter car is one corner; the full
car has four, ordered ``fl, fr, rl, rr``), in SI units, up positive:

- ``zs_dot``, ``zs_ddot``: sprung-mass vertical velocity (m/s) and acceleration (m/s²,
  gravity removed) at the corner;
- ``zu_dot``, ``zu_ddot``: the same for the unsprung mass (hub);
- ``stroke``, ``stroke_dot``: suspension extension ``z_s − z_u`` measured from static
  equilibrium (m) and its rate (m/s);
- ``tyre_defl``: ``z_u − z_r`` measured from static equilibrium (m), only read by LQR.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

SIGNALS = ("zs_dot", "zs_ddot", "zu_dot", "zu_ddot", "stroke", "stroke_dot", "tyre_defl")


@dataclass
class CornerState:
    """Sensed state of every corner of every simulation, arrays ``(n_sim, n_corner)``."""

    zs_dot: np.ndarray
    zs_ddot: np.ndarray
    zu_dot: np.ndarray
    zu_ddot: np.ndarray
    stroke: np.ndarray
    stroke_dot: np.ndarray
    tyre_defl: np.ndarray

    @classmethod
    def zeros(cls, n_sim: int, n_corner: int) -> CornerState:
        return cls(*(np.zeros((n_sim, n_corner)) for _ in SIGNALS))

    def rows(self, sl: slice) -> CornerState:
        """A view of the simulations ``sl`` (no copy)."""
        return CornerState(*(getattr(self, f.name)[sl] for f in fields(self)))
