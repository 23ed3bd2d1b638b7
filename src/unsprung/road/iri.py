"""The International Roughness Index of a profile (ASTM E1926) and its ISO 8608 class.

IRI is the average rectified suspension velocity of the "golden car" — a quarter car with
fixed parameters per unit sprung mass — driven at 80 km/h over the profile smoothed by a
0.25 m moving average, divided by the speed: ``IRI = (1/L)∫|ż_s − ż_u| dt`` in m/km.

The golden car (ASTM E1926, per unit sprung mass): tyre k1 = k_t/m_s = 653 s⁻², spring
k2 = k_s/m_s = 63.3 s⁻², damper c = c_s/m_s = 6.0 s⁻¹, mass ratio μ = m_u/m_s = 0.15::

    z̈_s = −k2 (z_s − z_u) − c (ż_s − ż_u)
    μ z̈_u = k2 (z_s − z_u) + c (ż_s − ż_u) − k1 (z_u − y)

It is integrated exactly for a profile that is linear between its samples (the standard's
own formulation, whose input is the slope held over each step), from the state the standard
starts it in: both masses on the line through the first 11 m, moving with its slope.

The ISO 8608 class is the class whose band holds the displacement PSD at φ0 = 0.1
cycles/m, G(φ0) of the fitted power law: class A below 32·10⁻⁶ m³, each class four times
the one before (the bands' geometric means are ISO 8608's class means).
"""

from __future__ import annotations

import functools
import math

import numpy as np

#: The golden car, ASTM E1926: k1 = k_t/m_s (s⁻²), k2 = k_s/m_s (s⁻²), c = c_s/m_s (s⁻¹),
#: mu = m_u/m_s (–).
GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}
#: The standard's speed, m/s (80 km/h), and moving-average base, m.
IRI_SPEED_MPS = 80.0 / 3.6
SMOOTHING_BASE_M = 0.25
#: Length over which the standard takes the car's starting state, m.
START_LENGTH_M = 11.0


def golden_car_matrices(car: dict = GOLDEN_CAR) -> tuple[np.ndarray, np.ndarray]:
    """``A`` (4 × 4) and ``B`` (4,) of ``ẋ = A x + B y``, ``x = (z_s, ż_s, z_u, ż_u)``."""
    k1, k2, c, mu = car["k1"], car["k2"], car["c"], car["mu"]
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k2, -c, k2, c],
            [0.0, 0.0, 0.0, 1.0],
            [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu],
        ]
    )
    return a, np.array([0.0, 0.0, 0.0, k1 / mu])


def smoothed(profile: np.ndarray, dx_m: float, base_m: float = SMOOTHING_BASE_M) -> np.ndarray:
    """The profile's moving average over ``base_m`` (as many samples as fit): the averages
    of whole windows only, so the result is that many samples, less one, shorter. A base
    of one sample leaves the profile as it is."""
    k = max(1, int(round(base_m / dx_m)))
    if k == 1 or k > len(profile):
        return np.asarray(profile, dtype=float)
    return np.convolve(profile, np.ones(k) / k, mode="valid")


def rectified_slope(profile: np.ndarray, dx_m: float, speed_mps: float = IRI_SPEED_MPS):
    """The golden car's ``|ż_s − ż_u| / v`` at every sample of ``profile`` (m/m), the
    profile as it is (unsmoothed), the car started as the standard starts it."""
    from scipy.linalg import expm

    y = np.asarray(profile, dtype=float)
    dt = dx_m / speed_mps
    a, b = golden_car_matrices()
    # the state and the input y with its rate ẏ (constant over a step): one exponential
    m = np.zeros((6, 6))
    m[:4, :4], m[:4, 4], m[4, 5] = a, b, 1.0
    e = expm(m * dt)
    phi, gamma_y, gamma_rate = e[:4, :4], e[:4, 4], e[:4, 5]
    n0 = min(len(y) - 1, max(1, int(round(START_LENGTH_M / dx_m))))
    slope = (y[n0] - y[0]) / (n0 * dx_m)
    x0 = np.array([y[0], slope * speed_mps, y[0], slope * speed_mps])
    return _golden_car_steps(y, dt, x0, phi, gamma_y, gamma_rate) / speed_mps


def _golden_car_steps(y, dt, x, phi, gamma_y, gamma_rate) -> np.ndarray:
    """|ż_s − ż_u| after each step of the exact recursion (compiled: a profile of a few
    kilometres at 10 mm is 10⁵ steps)."""
    return _compiled()(y, dt, x.copy(), phi, gamma_y, gamma_rate)


def _steps(y, dt, x, phi, gamma_y, gamma_rate):
    """``x ← Φ x + Γ_y y_k + Γ_r (y_{k+1} − y_k)/dt`` over the profile: ``|ż_s − ż_u|``
    after each step, m/s. ``x`` (4,) is the start state, overwritten."""
    n = y.shape[0] - 1
    out = np.empty(n)
    new = np.empty(4)
    for k in range(n):
        rate = (y[k + 1] - y[k]) / dt
        for i in range(4):
            acc = gamma_y[i] * y[k] + gamma_rate[i] * rate
            for j in range(4):
                acc += phi[i, j] * x[j]
            new[i] = acc
        x[:] = new
        out[k] = abs(x[1] - x[3])
    return out


@functools.cache
def _compiled():
    """:func:`_steps` compiled by numba (imported here: the command line stays light)."""
    import numba

    return numba.njit(cache=True, nogil=True)(_steps)


def iri(profile: np.ndarray, dx_m: float, smooth: bool = True) -> float:
    """The IRI of a profile sampled every ``dx_m`` metres, m/km (ASTM E1926)."""
    y = np.asarray(profile, dtype=float)
    if y.ndim != 1 or y.size < 2 or not np.all(np.isfinite(y)):
        raise ValueError("a profile needs at least two finite heights")
    if smooth:
        y = smoothed(y, dx_m)
    return float(np.mean(rectified_slope(y, dx_m)) * 1000.0)


def iso8608_class(g0_m3: float) -> str:
    """The ISO 8608 class (A … H) of a road whose PSD at 0.1 cycles/m is ``g0_m3``."""
    if not (math.isfinite(g0_m3) and g0_m3 > 0):
        raise ValueError(f"G(φ0) must be a positive number, got {g0_m3!r}")
    # class A's upper bound 32e-6 m³, then ×4 per class; beyond H stays H
    index = max(0, math.ceil(math.log(g0_m3 / 32e-6, 4)))
    return "ABCDEFGH"[min(index, 7)]
