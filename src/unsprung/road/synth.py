"""Random road surfaces with a prescribed longitudinal PSD (spectral synthesis).

Every longitudinal track ``z(x, y0)`` of the synthesised field has, in expectation, exactly
the one-sided displacement PSD ``G(φ) = A·φ^-n`` (m³, φ in cycles/m) inside the band and
zero outside. The field is a sum of plane waves on a periodic grid (an inverse FFT):

- Along x the wavenumbers are those of the FFT of the synthesis length; each carries the
  power ``G(φ_x)·Δφ_x`` of the target track PSD.
- Across the road that power is shared among lateral wavenumbers ``φ_y`` in proportion to an
  isotropic 2-D spectrum ``S(κ) ∝ κ^-(n+1)``, κ = |(φ_x, φ_y)| — the spectrum whose 1-D
  sections have slope −n (Kamash & Robson; Sayers). The share of each lateral FFT bin is the
  exact integral of S over the bin, normalised per φ_x, so the track PSD stays exact however
  coarse the lateral grid. The lateral synthesis period is :data:`LATERAL_PERIOD_FACTOR`
  times the road width (≥ :data:`MIN_LATERAL_PERIOD_M`) and the field is cut to the road,
  so the left and right tracks are partially coherent as in the isotropic model, not
  artificially periodic.
- Each plane wave has its deterministic amplitude and a uniform random phase (spectral
  representation with random phases): tracks are Gaussian by the central limit theorem and
  their periodograms scatter less than with random amplitudes, which a Welch fit of a
  150 m road needs.

With this sharing the coherence of two tracks ``d`` apart at ``φ_x`` is
``Σ_j w_j cos(2π φ_y,j d)``, see :func:`model_coherence`. For the continuous isotropic model
and n = 2 it is ``u·K₁(u)`` with ``u = 2π φ_x d``.

Normalisation (checked in ``tests/test_road_synth.py``): Welch's one-sided PSD of a
synthesised track returns A — neither the class upper bound that a public ISO 8608 generator
uses nor the √π-low amplitude of Chrono's recipe.
"""

from __future__ import annotations

import numpy as np
import scipy.fft as sfft
from scipy import special

#: Lateral synthesis period as a multiple of the road width.
LATERAL_PERIOD_FACTOR = 4.0
#: Smallest lateral synthesis period, m.
MIN_LATERAL_PERIOD_M = 16.0
#: Points of the lookup table of the bin integral (log-spaced in φ_y/φ_x).
_TABLE_POINTS = 4001
_TABLE_RANGE = (1e-6, 1e6)


def power_law_psd(phi: np.ndarray, A: float, n: float) -> np.ndarray:
    """One-sided displacement PSD ``G(φ) = A·φ^-n``, m³ (φ in cycles/m)."""
    return A * np.asarray(phi, dtype=float) ** (-n)


def _section_cdf(n: float):
    """``F(t) = ∫_0^t (1+s²)^(-(n+1)/2) ds / ∫_0^∞ …`` as a fast odd function of t.

    With s = tan θ the integrand is cos^(n−1) θ dθ, whose integral is a regularised
    incomplete beta function of sin²θ = t²/(1+t²).
    """
    t = np.geomspace(*_TABLE_RANGE, _TABLE_POINTS)
    F = special.betainc(0.5, n / 2.0, t * t / (1.0 + t * t))
    logt = np.log(t)

    def cdf(s: np.ndarray) -> np.ndarray:
        a = np.abs(s)
        out = np.interp(np.log(np.maximum(a, _TABLE_RANGE[0])), logt, F, left=0.0, right=1.0)
        return np.copysign(out, s)

    return cdf


def lateral_weights(phi_x: np.ndarray, phi_y: np.ndarray, dphi_y: float, n: float) -> np.ndarray:
    """Share of the track power at each ``φ_x`` carried by each lateral bin ``φ_y``.

    Parameters
    ----------
    phi_x : ndarray, shape (m,)
        Longitudinal spatial frequencies, cycles/m (> 0).
    phi_y : ndarray, shape (k,)
        Lateral bin centres, cycles/m (FFT order, both signs).
    dphi_y : float
        Lateral bin width, cycles/m.
    n : float
        Road index of the isotropic spectrum ``κ^-(n+1)``.

    Returns
    -------
    ndarray, shape (k, m)
        Weights, each column summing to 1.
    """
    cdf = _section_cdf(n)
    inv = 1.0 / phi_x[None, :]
    lo = (phi_y - dphi_y / 2.0)[:, None] * inv
    hi = (phi_y + dphi_y / 2.0)[:, None] * inv
    w = cdf(hi) - cdf(lo)
    return w / w.sum(axis=0, keepdims=True)


def model_coherence(
    phi_x: np.ndarray, separation_m: float, n: float, width_m: float, dy_m: float
) -> np.ndarray:
    """Coherence (not squared) of two tracks ``separation_m`` apart, as synthesised.

    Parameters
    ----------
    phi_x : ndarray
        Longitudinal spatial frequencies, cycles/m (> 0).
    separation_m : float
        Lateral distance of the tracks, m.
    n : float
        Road index.
    width_m, dy_m : float
        Road width and lateral grid spacing, m (they set the lateral synthesis grid).

    Returns
    -------
    ndarray
        ``γ(φ_x) = Σ_j w_j cos(2π φ_y,j d)``; the magnitude-squared coherence is ``γ²``.
    """
    phi_x = np.atleast_1d(np.asarray(phi_x, dtype=float))
    ny_syn = lateral_points(width_m, dy_m)
    phi_y = sfft.fftfreq(ny_syn, dy_m)
    w = lateral_weights(phi_x, phi_y, 1.0 / (ny_syn * dy_m), n)
    return np.cos(2 * np.pi * phi_y * separation_m) @ w


def lateral_points(width_m: float, dy_m: float) -> int:
    """Number of lateral points of the synthesis grid (a fast FFT length)."""
    period = max(LATERAL_PERIOD_FACTOR * width_m, MIN_LATERAL_PERIOD_M)
    return sfft.next_fast_len(int(np.ceil(period / dy_m)))


def synthesise(
    nx: int,
    ny: int,
    dx_m: float,
    dy_m: float,
    A: float,
    n: float,
    band_cpm: tuple[float, float],
    seed: int | np.random.SeedSequence,
) -> np.ndarray:
    """A random height field whose longitudinal tracks have the PSD ``A·φ^-n`` in the band.

    Parameters
    ----------
    nx, ny : int
        Grid points along x and across (y); the result covers ``(nx − 1)·dx_m`` by
        ``(ny − 1)·dy_m``.
    dx_m, dy_m : float
        Grid spacing, m.
    A : float
        Roughness coefficient, m³ (G at 1 cycle/m).
    n : float
        Road index.
    band_cpm : tuple of float
        (lo, hi) band, cycles/m.
    seed : int or SeedSequence
        Seed of the random phases; the same seed gives the same field.

    Returns
    -------
    ndarray, shape (ny, nx)
        Heights, m, zero mean; row index along y, column index along x.
    """
    nx_syn = sfft.next_fast_len(nx)
    ny_syn = max(lateral_points((ny - 1) * dy_m, dy_m), ny)
    phi_x = sfft.rfftfreq(nx_syn, dx_m)
    dphi_x = 1.0 / (nx_syn * dx_m)
    phi_y = sfft.fftfreq(ny_syn, dy_m)
    lo, hi = band_cpm
    cols = np.flatnonzero((phi_x >= lo) & (phi_x <= hi) & (phi_x > 0) & (phi_x < 0.5 / dx_m))
    if cols.size == 0:
        return np.zeros((ny, nx))
    k = phi_x[cols]
    # a stored half-spectrum coefficient c gives the wave 2|c|·cos(…): |c|² = G·Δφ·w / 2
    amp = np.sqrt(power_law_psd(k, A, n) * dphi_x / 2.0)[None, :]
    amp = amp * np.sqrt(lateral_weights(k, phi_y, 1.0 / (ny_syn * dy_m), n))
    rng = np.random.default_rng(seed)
    angle = rng.random((ny_syn, cols.size), dtype=np.float32)
    angle *= np.float32(2 * np.pi)
    spectrum = np.zeros((ny_syn, phi_x.size), dtype=np.complex64)
    spectrum[:, cols] = amp.astype(np.float32) * (np.cos(angle) + 1j * np.sin(angle))
    rows = sfft.ifft(spectrum, axis=0, norm="forward", workers=-1)[:ny]
    z = sfft.irfft(rows, n=nx_syn, axis=1, norm="forward", workers=-1)[:, :nx]
    return z.astype(np.float64)


def cosine_taper(s: np.ndarray, length_m: float) -> np.ndarray:
    """Raised-cosine ramp: 0 for s ≤ 0, 1 for s ≥ length_m, smooth (C¹) between."""
    u = np.clip(np.asarray(s, dtype=float) / length_m, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * u)
