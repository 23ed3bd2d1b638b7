"""The suspension control laws of the thesis as plain functions on corner-state arrays.

Every function returns the control force ``F_c`` (N), shape ``(n_sim, n_corner)``, in the sign of
docs/conventions.md, "Signs": positive pushes the sprung mass up and the unsprung mass down. The
passive spring ``k_s`` and damper ``c_s`` are part of the plant, so a law returns only the force it
adds.

Semi-active laws choose a total damping ``c ∈ [c_min, c_max] = [c_s, c_s + c_a]`` and return
the controllable part ``F_c = −(c − c_s)·(ż_s − ż_u)``, which always dissipates:
``F_c·(ż_s − ż_u) ≤ 0``. Conditions follow thesis eqs. 3.7–3.9 and 3.13–3.19 with the stroke
velocity ``ż_s − ż_u`` (extension positive); where the thesis's signs drift (eq. 3.14's
groundhook term, eq. 4.7's ``ż_u − ż_s``) the law is written so each branch is the
dissipative realisation of its ideal damper — see each docstring.

The built-in controllers run these laws compiled (:mod:`unsprung.control.law_kernels`),
written operation for operation as the functions here; tests/test_law_kernels.py holds the
two to the same numbers. The functions here are the laws' readable form, the reference the
compiled ones are tested against, and the array code of the FRS and STFT diagnostics.
"""

from __future__ import annotations

import numpy as np

# --- active laws (thesis §3.4; docs/conventions.md, "Signs") --------------------------


def skyhook(zs_dot: np.ndarray, c_a) -> np.ndarray:
    """Active Skyhook: ``F_c = −c_a ż_s``."""
    return -c_a * zs_dot


def groundhook(zu_dot: np.ndarray, c_a) -> np.ndarray:
    """Active Groundhook: ``F_c = +c_a ż_u`` (damps the hub against the ground)."""
    return c_a * zu_dot


def hybrid(zs_dot: np.ndarray, zu_dot: np.ndarray, c_a, alpha) -> np.ndarray:
    """Active hybrid: ``F_c = −c_a (α ż_s − (1 − α) ż_u)`` (eq. 3.28)."""
    return -c_a * (alpha * zs_dot - (1.0 - alpha) * zu_dot)


def uns(zu_dot: np.ndarray, c_a) -> np.ndarray:
    """Unsprung Negative Skyhook: ``F_c = −c_a ż_u`` (eqs. 3.33–3.36)."""
    return -c_a * zu_dot


# --- semi-active laws (thesis §3.3) -------------------------------------------------------


def semi_active_force(c_ctrl: np.ndarray, stroke_dot: np.ndarray) -> np.ndarray:
    """Controllable damper force for a controllable damping ``c_ctrl = c − c_s ≥ 0``."""
    return -c_ctrl * stroke_dot


def two_state(on: np.ndarray, stroke_dot: np.ndarray, c_a) -> np.ndarray:
    """A switching damper: ``c_max`` where ``on``, else ``c_min`` (eqs. 3.7, 3.9, 3.13, 3.15)."""
    return semi_active_force(np.where(on, c_a, 0.0), stroke_dot)


def sa_skyhook_2state(zs_dot, stroke_dot, c_a) -> np.ndarray:
    """Eq. 3.7: ``c_max`` if ``ż_s (ż_s − ż_u) > 0``."""
    return two_state(zs_dot * stroke_dot > 0, stroke_dot, c_a)


def sa_skyhook_add(zs_ddot, stroke_dot, c_a) -> np.ndarray:
    """Eq. 3.9 (Acceleration Driven Damper): ``c_max`` if ``z̈_s (ż_s − ż_u) > 0``."""
    return two_state(zs_ddot * stroke_dot > 0, stroke_dot, c_a)


def sa_groundhook_2state(zu_dot, stroke_dot, c_a) -> np.ndarray:
    """Eq. 3.13: ``c_max`` if ``ż_u (ż_u − ż_s) > 0``."""
    return two_state(-zu_dot * stroke_dot > 0, stroke_dot, c_a)


def sa_groundhook_add(zu_ddot, stroke_dot, c_a) -> np.ndarray:
    """Eq. 3.15: ``c_max`` if ``z̈_u (ż_u − ż_s) > 0``."""
    return two_state(-zu_ddot * stroke_dot > 0, stroke_dot, c_a)


def clipped(f_desired: np.ndarray, stroke_dot: np.ndarray, c_a) -> np.ndarray:
    """The dissipative damper force closest to ``f_desired``, damping clipped to [0, c_a].

    ``c_ctrl = clip(−f_desired / (ż_s − ż_u), 0, c_a)``; at zero stroke velocity no force.
    """
    c_ctrl = _ratio(-f_desired, stroke_dot, stroke_dot != 0.0)
    return semi_active_force(np.minimum(np.maximum(c_ctrl, 0.0), c_a), stroke_dot)


def _ratio(num: np.ndarray, den: np.ndarray, where: np.ndarray) -> np.ndarray:
    """``num / den`` where ``where`` holds (``den`` non-zero there), else 0."""
    return np.divide(num, den, out=np.zeros(np.broadcast(num, den).shape), where=where)


def sa_skyhook_linear(zs_dot, stroke_dot, c_s, c_a, alpha) -> np.ndarray:
    """Eq. 3.8: ``c = sat(α c_max + (1 − α) c_max ż_s / (ż_s − ż_u))`` if ``ż_s(ż_s − ż_u) > 0``.

    ``α_sh = 1`` is the 2-state law; ``α_sh = 0`` the clipped ideal skyhook with
    ``c_sky = c_max``. Outside the condition ``c = c_min``.
    """
    on = zs_dot * stroke_dot > 0
    return _linear_damping(on, _ratio(zs_dot, stroke_dot, on), stroke_dot, c_s, c_a, alpha)


def _linear_damping(on, ratio, stroke_dot, c_s, c_a, alpha) -> np.ndarray:
    """The damper force of ``c = sat(α c_max + (1 − α) c_max·ratio)`` where ``on``, else c_min."""
    c_max = c_s + c_a
    c = np.minimum(np.maximum(alpha * c_max + (1 - alpha) * c_max * ratio, c_s), c_max)
    return semi_active_force(np.where(on, c - c_s, 0.0), stroke_dot)


def sa_groundhook_linear(zu_dot, stroke_dot, c_s, c_a, alpha) -> np.ndarray:
    """Eq. 3.14 with its groundhook term made dissipative under its own condition.

    ``c = sat(α c_max + (1 − α) c_max (−ż_u) / (ż_s − ż_u))`` if ``ż_u (ż_u − ż_s) > 0``,
    else ``c_min``. (The thesis prints ``+ż_u``, which is negative wherever its condition
    holds and would ask for less damping the harder the hub moves; the ideal groundhook
    force on the hub, ``−c_gnd ż_u``, needs ``c = −c_gnd ż_u / (ż_s − ż_u)``.)
    """
    on = -zu_dot * stroke_dot > 0
    return _linear_damping(on, _ratio(-zu_dot, stroke_dot, on), stroke_dot, c_s, c_a, alpha)


def sa_hybrid(zs_dot, zu_dot, stroke_dot, c_a, alpha) -> np.ndarray:
    """Semi-active hybrid, eqs. 3.16–3.19 with ``G = c_a``.

    ``σ_sh = ż_s`` where ``ż_s (ż_s − ż_u) > 0`` (else 0), ``σ_gh = ż_u`` where
    ``−ż_u (ż_s − ż_u) > 0`` (else 0); the desired force ``−c_a (α σ_sh − (1 − α) σ_gh)`` is
    realised by the damper, ``c_hyb`` clipped to [0, c_a].
    """
    sigma_sh = np.where(zs_dot * stroke_dot > 0, zs_dot, 0.0)
    sigma_gh = np.where(-zu_dot * stroke_dot > 0, zu_dot, 0.0)
    return clipped(-c_a * (alpha * sigma_sh - (1 - alpha) * sigma_gh), stroke_dot, c_a)


def faster_than(zs_dot, zs_ddot, omega) -> np.ndarray:
    """Frequency-range selector, eq. 4.8: ``z̈_s² − ω² ż_s² > 0`` ("faster than ω").

    For ``ż_s = A sin(w t)`` it holds for the fraction of a period where
    ``sin²(w t) < w² / (ω² + w²)`` (eq. 4.11). ``omega`` in rad/s.
    """
    return zs_ddot**2 - (omega * zs_dot) ** 2 > 0


def sa_mixed_sh_add(zs_dot, zs_ddot, stroke_dot, c_a, alpha) -> np.ndarray:
    """Mixed Skyhook–ADD (Savaresi & Spelta 2007; thesis eq. 4.7).

    Below the selector frequency (``z̈_s² − α² ż_s² ≤ 0``) the 2-state Skyhook condition
    ``ż_s (ż_s − ż_u) > 0`` switches the damper, above it the ADD condition
    ``z̈_s (ż_s − ż_u) > 0``. (Eq. 4.7 prints ``ż_u − ż_s``; with the stroke sign of eqs. 3.7
    and 3.9 that would make each branch the anti-skyhook, so the conditions of 3.7/3.9 are
    used.) ``alpha`` in rad/s.
    """
    fast = faster_than(zs_dot, zs_ddot, alpha)
    on = np.where(fast, zs_ddot * stroke_dot > 0, zs_dot * stroke_dot > 0)
    return two_state(on, stroke_dot, c_a)


# --- mixed SH/UNS band logic (thesis §4.3, as docs/conventions.md reads it) --------------
#
# SH is the better law below the first crossover and the two alternate at each crossover
# after it, so SH is selected where an even number of crossovers lie below the frequency.
# For three crossovers that is eq. 4.5: SH for f ≤ f1 and f2 ≤ f ≤ f3, UNS for f1 < f < f2
# and f > f3 (odd crossovers are passed strictly, even ones inclusively). ``crossovers``
# has shape (n_corner, k), padded with +inf where a corner has fewer than k.


def band_selects_skyhook(f_hz, crossovers) -> np.ndarray:
    """SH where an even number of crossovers lie below ``f_hz`` (eq. 4.5 for three)."""
    crossovers = np.asarray(crossovers, dtype=float)
    odd = np.zeros(np.shape(f_hz), dtype=bool)
    for i in range(crossovers.shape[-1]):
        fc = crossovers[..., i]
        odd ^= (f_hz >= fc) if i % 2 else (f_hz > fc)
    return ~odd


def frs_selects_skyhook(zs_dot, zs_ddot, crossovers) -> np.ndarray:
    """The FRS form of the band logic (eq. 4.16 corrected: docs/conventions.md, "Errors in the
    thesis text", 2).

    SH where the vibration is "faster than" an even number of crossovers — for three: not
    faster than f1, or faster than f2 and not faster than f3. "Faster than ω" (eq. 4.8,
    :func:`faster_than`) is ``(z̈_s / ż_s)² > ω²``; crossovers in Hz. See
    :func:`frs_selects_skyhook_omega2`.
    """
    omega2 = (2 * np.pi * np.asarray(crossovers, dtype=float)) ** 2
    return frs_selects_skyhook_omega2(zs_dot, zs_ddot, omega2)


def frs_selects_skyhook_omega2(zs_dot, zs_ddot, omega2) -> np.ndarray:
    """:func:`frs_selects_skyhook` for the crossovers' squared angular frequencies
    ``omega2`` ((rad/s)², shape (n_corner, k), +inf where a corner has fewer than k).

    ``(z̈_s / ż_s)² > ω²`` is compared as ``z̈_s² > ω² ż_s²``, which needs no division and
    gives the limits of the ratio at ``ż_s = 0``: faster than every crossover while
    ``z̈_s ≠ 0``, than none when ``z̈_s = 0`` too, and never faster than a padded +inf
    (``inf · 0`` is NaN, and a comparison with NaN is false).
    """
    acc2 = zs_ddot * zs_ddot
    vel2 = zs_dot * zs_dot
    with np.errstate(invalid="ignore"):  # inf · 0 at a padded crossover, by design
        faster = acc2[..., None] > omega2 * vel2[..., None]  # (…, k)
    return ~np.logical_xor.reduce(faster, axis=-1)
