"""Ride metrics of the thesis (§2.4, §2.8) on uniformly sampled records.

Doses follow ISO 2631-1 and are *not* time-normalised:

- ``vdv = (∫ a_w⁴ dt)^¼`` in m/s^1.75 (eq. 2.15);
- ``msdv = (∫ a_w² dt)^½`` in m/s^1.5, ISO's motion-sickness dose;
- ``aw`` the weighted RMS in m/s², ``crest_factor = max|a_w| / aw``;
- ``a_peak = max |a|`` of the unweighted signal, m/s²;
- ``sigma_fz`` eq. 2.16, the RMS of the normalised dynamic tyre load (per wheel, averaged);
- ``control_effort`` eq. 2.17, ``max |F_c|`` (per wheel, averaged), N;
- ``performance_index`` eqs. 2.9–2.11, ``J = ∫|H|² df / ∫|H_nom|² df`` over a stated band.

The thesis's "VDV_ms" is the fourth-power dose of the motion-sickness-weighted signal;
ISO's dose of the same signal is MSDV. Both are reported, each under its own name.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from unsprung.errors import InputError
from unsprung.metrics.quantities import unit
from unsprung.metrics.weighting import FAMILIES, apply_weighting

#: Keys of :func:`ride_comfort`, with units (from :mod:`unsprung.metrics.quantities`).
COMFORT_UNITS = {key: unit(key) for key in ("a_peak", "vdv_v", "vdv_ms", "msdv", "aw_v")}


def _as_time_series(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim == 0 or a.shape[0] == 0:
        raise ValueError("a record needs at least one sample")
    return a


def vdv(a_w: np.ndarray, fs_hz: float, axis: int = 0) -> np.ndarray:
    """Vibration dose value ``(∫ a_w⁴ dt)^¼``, m/s^1.75 (rectangle rule, dt = 1/fs)."""
    a_w = _as_time_series(a_w)
    return (np.sum(a_w**4, axis=axis) / fs_hz) ** 0.25


def msdv(a_w: np.ndarray, fs_hz: float, axis: int = 0) -> np.ndarray:
    """Motion sickness dose value ``(∫ a_w² dt)^½``, m/s^1.5."""
    a_w = _as_time_series(a_w)
    return (np.sum(a_w**2, axis=axis) / fs_hz) ** 0.5


def aw(a_w: np.ndarray, axis: int = 0) -> np.ndarray:
    """Weighted RMS acceleration, m/s²."""
    a_w = _as_time_series(a_w)
    return np.sqrt(np.mean(a_w**2, axis=axis))


def crest_factor(a_w: np.ndarray, axis: int = 0) -> np.ndarray:
    """Crest factor ``max|a_w| / rms(a_w)`` (dimensionless); ISO's basic method needs ≤ 9."""
    a_w = _as_time_series(a_w)
    return np.max(np.abs(a_w), axis=axis) / aw(a_w, axis=axis)


def a_peak(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """Peak unweighted acceleration ``max |a|``, m/s²."""
    return np.max(np.abs(_as_time_series(a)), axis=axis)


@dataclass(frozen=True)
class PerWheel:
    """A metric per wheel and its linear average over the wheels (thesis §6.1)."""

    per_wheel: np.ndarray
    mean: float


def sigma_fz(f_z: np.ndarray, f_z0: np.ndarray | float) -> PerWheel:
    """Tyre-load variation, thesis eq. 2.16.

    ``σ_Fz = sqrt( (1/T) ∫ ((F_z − F_z0) / F_z0)² dt )`` per wheel, and the average.

    Parameters
    ----------
    f_z : array_like, shape (n,) or (n, n_wheel)
        Tyre load, N (positive in compression), uniformly sampled.
    f_z0 : float or array_like, shape (n_wheel,)
        Static tyre load per wheel, N; must be positive.

    Returns
    -------
    PerWheel
        Dimensionless σ_Fz per wheel and averaged.
    """
    f_z = _as_time_series(f_z)
    f_z0 = np.asarray(f_z0, dtype=float)
    if np.any(f_z0 <= 0):
        raise ValueError(f"static tyre load f_z0 must be positive, got {f_z0}")
    per = np.atleast_1d(np.sqrt(np.mean(((f_z - f_z0) / f_z0) ** 2, axis=0)))
    return PerWheel(per, float(np.mean(per)))


def control_effort(f_c: np.ndarray) -> PerWheel:
    """Control effort, thesis eq. 2.17: ``e_c = max |F_c|`` per wheel (N), and the average."""
    per = np.atleast_1d(np.max(np.abs(_as_time_series(f_c)), axis=0))
    return PerWheel(per, float(np.mean(per)))


#: The thesis's bands of the frequency-domain indices (eqs. 2.9–2.11), Hz: J_c on the sprung
#: acceleration, J_rh on the tyre deflection.
BAND_COMFORT = (1.0, 20.0)
BAND_ROAD_HOLDING = (1.0, 30.0)


def performance_index(
    f_hz: np.ndarray,
    response: np.ndarray,
    response_nom: np.ndarray,
    band_hz: tuple[float, float],
) -> float:
    """Normalised frequency-domain performance ``J`` (thesis eqs. 2.9–2.11).

    ``J = ∫_band |H(f)|² df / ∫_band |H_nom(f)|² df`` by the trapezoid rule on the grid
    ``f_hz``, with both responses interpolated linearly onto the band edges.

    Parameters
    ----------
    f_hz : array_like
        Increasing frequency grid, Hz; must cover ``band_hz``.
    response, response_nom : array_like
        Magnitudes (or complex values) of the response under test and of the nominal
        (passive IWM) response on that grid. Say which response each J uses: the thesis's
        ``J_c`` is the sprung *acceleration* over 1–20 Hz, ``J_rh`` the tyre deflection
        over 1–30 Hz.
    band_hz : (float, float)
        Integration band, Hz.
    """
    f = np.asarray(f_hz, dtype=float)
    lo, hi = band_hz
    if not lo < hi:
        raise ValueError(f"band_hz must be increasing, got {band_hz}")
    if f.ndim != 1 or np.any(np.diff(f) <= 0):
        raise ValueError("f_hz must be a strictly increasing 1-D grid")
    if f[0] > lo or f[-1] < hi:
        raise ValueError(f"f_hz [{f[0]:g}, {f[-1]:g}] Hz does not cover the band {band_hz}")
    inside = (f > lo) & (f < hi)
    grid = np.concatenate(([lo], f[inside], [hi]))

    def power(h: np.ndarray) -> float:
        mag2 = np.abs(np.asarray(h)) ** 2
        return float(np.trapezoid(np.interp(grid, f, mag2), grid))

    return power(response) / power(response_nom)


def ride_comfort(
    a_z: np.ndarray, fs_hz: float, weighting: str = "zuo-nayfeh", scored: slice | None = None
) -> dict:
    """The comfort metrics of one vertical-acceleration record, or of its scored rows.

    The weighting filters run over the whole record, started at rest at its first sample;
    the doses and the peak are taken over ``scored``. A filter started at rest where the
    scoring starts would read the signal's jump there from zero as an input: on the angled
    corrugations at 60 km/h, UNS, that start-up edge adds 14 % to VDV_ms, and as the recorded
    a_z moves by a step with the step, it adds a first-order time-step error (+1.1 % at a
    1 ms step; docs/physics.md, "Integrator and time step").

    Parameters
    ----------
    a_z : array_like, shape (n,)
        Vertical acceleration with gravity removed, m/s².
    fs_hz : float
        Sample rate, Hz (≥ 100).
    weighting : {"zuo-nayfeh", "iso"}
        ``zuo-nayfeh`` weights comfort by Wv and motion sickness by Wms; ``iso`` by the exact
        Wk and Wf.
    scored : slice, optional
        The rows the metrics cover (default all); the record before them is the filters'
        run-in, and should start at rest.

    Returns
    -------
    dict
        ``a_peak, vdv_v, vdv_ms, msdv, aw_v`` in the units of :data:`COMFORT_UNITS`.
    """
    if weighting not in FAMILIES:
        raise InputError(f"unknown weighting {weighting!r}; choose one of {', '.join(FAMILIES)}")
    w_comfort, w_sick = FAMILIES[weighting]
    a_z = _as_time_series(a_z)
    rows = slice(None) if scored is None else scored
    a_v = apply_weighting(a_z, fs_hz, w_comfort)[rows]
    a_ms = apply_weighting(a_z, fs_hz, w_sick)[rows]
    a_z = _as_time_series(a_z[rows])
    return {
        "a_peak": float(a_peak(a_z)),
        "vdv_v": float(vdv(a_v, fs_hz)),
        "vdv_ms": float(vdv(a_ms, fs_hz)),
        "msdv": float(msdv(a_ms, fs_hz)),
        "aw_v": float(aw(a_v)),
    }
