"""Absorbed power at a seat (Lee & Pradko): the rate at which the body dissipates vibration.

Lee and Pradko measured the power a seated person absorbs under vertical sinusoidal
vibration and expressed it as a weighting of the seat's acceleration: the absorbed power is
the mean square of the acceleration in ft/s² filtered by::

    H(s) = 14.5 s (s + 44) / ((s + 63)(s² + 24 s + 750))      (s in rad/s)

which is the transfer function of Project Chrono's vehicle ISO 2631 logger
(``ChAbsorbedPowerVertical``, formerly ``ChAbsorbed_Power_Vertical``; its discrete
coefficients are the bilinear transform of this H, ``tests/test_ride_shocks.py`` checks
that). Its gain peaks near 4.4 Hz, where the body's
vertical resonance sits (ω_n = √750 = 27.4 rad/s, ζ = 0.44). The US Army's NATO Reference
Mobility Model takes 6 W as the limit a driver tolerates for a sustained ride.

Only the vertical axis is here: it is the one whose coefficients a published implementation
gives in full, and the one a road car's seat is shaken in most.

References: R. A. Lee, F. Pradko, "Analytical analysis of human vibration", SAE Technical
Paper 680091 (1968); F. Pradko, R. A. Lee, "Vibration comfort criteria", SAE 660139 (1966).
"""

from __future__ import annotations

import numpy as np

from unsprung.metrics.weighting import Weighting, apply_weighting

#: Metres to feet: the coefficients are for accelerations in ft/s².
FT_PER_M = 1.0 / 0.3048

#: The vertical absorbed-power filter H(s) (acceleration in ft/s² → √W).
ABSORBED_POWER_VERTICAL = Weighting(
    "ap_z",
    "Lee & Pradko vertical absorbed power (acceleration in ft/s²)",
    num=(14.5, 14.5 * 44.0, 0.0),
    den=tuple(float(c) for c in np.polymul([1.0, 63.0], [1.0, 24.0, 750.0])),
)

#: The NATO Reference Mobility Model's limit for a sustained ride, W.
TOLERANCE_W = 6.0


def absorbed_power_vertical(a_z: np.ndarray, fs_hz: float, scored: slice | None = None) -> float:
    """The vertical absorbed power of a seat record, W.

    Parameters
    ----------
    a_z : array_like
        The seat's vertical acceleration, m/s², gravity removed.
    fs_hz : float
        Sample rate, Hz (at least the weighting's minimum).
    scored : slice, optional
        The rows the mean covers (default all); the filter runs over the whole record,
        started at rest at its first sample, as the comfort weightings do
        (:func:`unsprung.metrics.kpi.ride_comfort`).

    Returns
    -------
    float
        ``mean(h * a)²`` with ``a`` in ft/s² and ``h`` the filter :data:`ABSORBED_POWER_VERTICAL`.
    """
    a_ft = np.asarray(a_z, dtype=float) * FT_PER_M
    if a_ft.size == 0:
        return float("nan")
    filtered = apply_weighting(a_ft, fs_hz, ABSORBED_POWER_VERTICAL)[scored or slice(None)]
    if filtered.size == 0:
        return float("nan")
    return float(np.mean(filtered**2))
