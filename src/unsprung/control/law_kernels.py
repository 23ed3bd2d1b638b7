"""The built-in laws' forces, compiled with numba: one call per control step for every car.

The control loop (:func:`unsprung.control.loop.run_closed_loop`) calls :func:`law_forces`
once per control step for all the simulations whose controller is a built-in law with a
compiled form (:attr:`unsprung.control.controllers.Controller.kernel_law`), and calls the
other controllers (a law of one's own, the STFT, the H2 law, the preview laws) one block
at a time as before; such a controller called on its own runs the same kernel on its block.
A law here is a function of one corner's sensed state and the corner's row of parameters:

====  ==========================  ===========================================================
kind  law                         parameters (after ``c_a``, ``c_s``, ``alpha``)
====  ==========================  ===========================================================
0     passive (no force)
1     active Skyhook
2     active Groundhook
3     active hybrid               ``alpha``
4     UNS
5     LQR                         gains on stroke, ż_s, tyre deflection, ż_u
6     FRS (mixed SH/UNS)          each crossover's ω² ((rad/s)², +inf pads)
7     semi-active SH, 2-state
8     semi-active SH, linear      ``alpha``
9     semi-active SH, ADD
10    semi-active GH, 2-state
11    semi-active GH, linear      ``alpha``
12    semi-active GH, ADD
13    semi-active hybrid          ``alpha``
14    mixed SH–ADD                ``alpha`` the selector's ω (rad/s)
====  ==========================  ===========================================================

Each is written operation for operation as its numpy form in :mod:`unsprung.control.laws`
(the equations, the thesis's numbering and its errata are documented there), in the same
order, so the forces are the same numbers (tests/test_law_kernels.py compares them on
random states, on the edge cases — each signal a condition reads at zero — and on NaN and
infinite signals). The ``max``/``min`` of the saturations are numpy's (:func:`_maximum`),
which return a NaN where either side is one, so a non-finite sensed signal gives the force
the numpy form gives: a NaN the plant reports as a failed car, or, where a condition on it
is false, the force of c_min.

The kinds are module constants, which numba freezes into the compiled (and cached) code;
they live in this file, so a change to them changes the file and numba compiles again.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
from numba.core.errors import NumbaError

from unsprung.errors import kernel_compile_error

_jit = numba.njit(cache=True, nogil=True)

PASSIVE, SKYHOOK, GROUNDHOOK, HYBRID, UNS, LQR, FRS = range(7)
SA_SKYHOOK_2STATE, SA_SKYHOOK_LINEAR, SA_SKYHOOK_ADD = 7, 8, 9
SA_GROUNDHOOK_2STATE, SA_GROUNDHOOK_LINEAR, SA_GROUNDHOOK_ADD = 10, 11, 12
SA_HYBRID, SA_MIXED_SH_ADD = 13, 14
#: The columns of a parameter row before the law's own.
C_A, C_S, ALPHA, EXTRA = 0, 1, 2, 3


@_jit
def _maximum(a, b):
    """``np.maximum`` of two floats: a NaN on either side is the result."""
    return a if (a >= b or a != a) else b


@_jit
def _minimum(a, b):
    """``np.minimum`` of two floats: a NaN on either side is the result."""
    return a if (a <= b or a != a) else b


@_jit
def _clipped(f_desired, stroke_dot, c_a):
    """:func:`unsprung.control.laws.clipped`: the dissipative force closest to ``f_desired``.

    (For the semi-active hybrid, its one user, the floor at 0 never acts: each of its
    desired force's terms has the sign of a damper's. It is kept as the numpy form has it.)
    """
    c_ctrl = -f_desired / stroke_dot if stroke_dot != 0.0 else 0.0
    return -_minimum(_maximum(c_ctrl, 0.0), c_a) * stroke_dot


@_jit
def _linear(on, ratio, stroke_dot, c_s, c_a, alpha):
    """:func:`unsprung.control.laws._linear_damping`."""
    c_max = c_s + c_a
    c = _minimum(_maximum(alpha * c_max + (1 - alpha) * c_max * ratio, c_s), c_max)
    return -(c - c_s if on else 0.0) * stroke_dot


@_jit
def _frs_skyhook(p, zs_dot, zs_ddot):
    """:func:`unsprung.control.laws.frs_selects_skyhook_omega2` at one corner: SH where an
    even number of the crossovers' ω² (``p[EXTRA:]``) lie "below" (z̈_s² > ω² ż_s²)."""
    acc2 = zs_ddot * zs_ddot
    vel2 = zs_dot * zs_dot
    odd = False
    for j in range(EXTRA, p.shape[0]):
        if acc2 > p[j] * vel2:  # an inf pad gives inf or NaN: never "faster"
            odd = not odd
    return not odd


@_jit
def corner_force(kind, p, zs_dot, zs_ddot, zu_dot, zu_ddot, stroke, stroke_dot, tyre_defl):
    """One corner's force ``F_c`` (N) under law ``kind`` with parameters ``p`` and its mode
    (-1 where the law leaves its mode as it is)."""
    c_a, c_s, alpha = p[C_A], p[C_S], p[ALPHA]
    if kind == PASSIVE:
        return 0.0, -1
    if kind == SKYHOOK:
        return -c_a * zs_dot, -1
    if kind == GROUNDHOOK:
        return c_a * zu_dot, -1
    if kind == HYBRID:
        return -c_a * (alpha * zs_dot - (1.0 - alpha) * zu_dot), -1
    if kind == UNS:
        return -c_a * zu_dot, -1
    if kind == LQR:
        k0, k1, k2, k3 = p[EXTRA], p[EXTRA + 1], p[EXTRA + 2], p[EXTRA + 3]
        return -(k0 * stroke + k1 * zs_dot + k2 * tyre_defl + k3 * zu_dot), -1
    if kind == FRS:
        sh = _frs_skyhook(p, zs_dot, zs_ddot)
        return -c_a * (zs_dot if sh else zu_dot), 0 if sh else 1
    if kind == SA_SKYHOOK_2STATE:
        f = -(c_a if zs_dot * stroke_dot > 0 else 0.0) * stroke_dot
    elif kind == SA_SKYHOOK_ADD:
        f = -(c_a if zs_ddot * stroke_dot > 0 else 0.0) * stroke_dot
    elif kind == SA_GROUNDHOOK_2STATE:
        f = -(c_a if -zu_dot * stroke_dot > 0 else 0.0) * stroke_dot
    elif kind == SA_GROUNDHOOK_ADD:
        f = -(c_a if -zu_ddot * stroke_dot > 0 else 0.0) * stroke_dot
    elif kind == SA_SKYHOOK_LINEAR:
        on = zs_dot * stroke_dot > 0
        f = _linear(on, zs_dot / stroke_dot if on else 0.0, stroke_dot, c_s, c_a, alpha)
    elif kind == SA_GROUNDHOOK_LINEAR:
        on = -zu_dot * stroke_dot > 0
        f = _linear(on, -zu_dot / stroke_dot if on else 0.0, stroke_dot, c_s, c_a, alpha)
    elif kind == SA_HYBRID:
        sigma_sh = zs_dot if zs_dot * stroke_dot > 0 else 0.0
        sigma_gh = zu_dot if -zu_dot * stroke_dot > 0 else 0.0
        f = _clipped(-c_a * (alpha * sigma_sh - (1 - alpha) * sigma_gh), stroke_dot, c_a)
    elif kind == SA_MIXED_SH_ADD:
        w_v = alpha * zs_dot
        fast = zs_ddot * zs_ddot - w_v * w_v > 0
        on = zs_ddot * stroke_dot > 0 if fast else zs_dot * stroke_dot > 0
        f = -(c_a if on else 0.0) * stroke_dot
    else:
        return np.nan, -1  # no such law: a non-finite force, which the plant reports
    return f, 1 if f != 0.0 else 0


@_jit
def law_forces(kind, params, zs_dot, zs_ddot, zu_dot, zu_ddot, stroke, stroke_dot, tyre_defl,
               f_c, mode):  # fmt: skip
    """Every corner's force into ``f_c`` (n_sim, n_corner) and mode into ``mode``, for the
    simulations with ``kind[i]`` ≥ 0 (the others are left as they are); ``params`` is
    (n_sim, n_corner, n_params) and the state arrays are the
    :class:`~unsprung.control.state.CornerState` fields."""
    for i in range(kind.shape[0]):
        k = kind[i]
        if k < 0:
            continue
        for c in range(f_c.shape[1]):
            f, m = corner_force(
                k, params[i, c], zs_dot[i, c], zs_ddot[i, c], zu_dot[i, c], zu_ddot[i, c],
                stroke[i, c], stroke_dot[i, c], tyre_defl[i, c],
            )  # fmt: skip
            f_c[i, c] = f
            if m >= 0:
                mode[i, c] = m


@dataclass
class LawTable:
    """Compiled laws for a batch: each simulation's law ``kind`` (-1 for one whose
    controller is called instead) and parameter rows ``params`` (n_sim, n_corner, n)."""

    kind: np.ndarray
    params: np.ndarray

    @classmethod
    def of(cls, blocks: Sequence[tuple[slice, int, np.ndarray]], n_sim: int, n_corner: int):
        """The table of ``blocks`` — ``(rows, kind, parameter rows (n_corner, k))`` each —
        for ``n_sim`` simulations, rows of other widths padded with +inf."""
        width = max(p.shape[1] for _, _, p in blocks)
        kind = np.full(n_sim, -1, dtype=np.int64)
        params = np.full((n_sim, n_corner, width), np.inf)  # +inf pads: see _frs_skyhook
        for rows, k, p in blocks:
            kind[rows] = k
            params[rows, :, : p.shape[1]] = p
        return cls(kind, params)

    def forces(self, s, f_c: np.ndarray, mode: np.ndarray) -> None:
        """Each compiled simulation's force into ``f_c`` and mode into ``mode``
        (:func:`law_forces` on the :class:`~unsprung.control.state.CornerState` ``s``); the
        first call compiles the kernel (or loads it from numba's cache): a
        :class:`~unsprung.errors.KernelError` if numba cannot."""
        try:
            law_forces(self.kind, self.params, s.zs_dot, s.zs_ddot, s.zu_dot, s.zu_ddot,
                       s.stroke, s.stroke_dot, s.tyre_defl, f_c, mode)  # fmt: skip
        except NumbaError as exc:
            raise kernel_compile_error(exc) from exc


def parameter_rows(c_a, c_s, alpha=0.0, extra=None, width: int | None = None) -> np.ndarray:
    """A law's parameter rows (n_corner, width): ``c_a``, ``c_s`` and ``alpha`` (per corner
    or one for all), then ``extra`` (n_corner, k) and +inf up to ``width`` (at least
    ``EXTRA + k``)."""
    c_a = np.asarray(c_a, dtype=float)
    extra = np.zeros((c_a.shape[0], 0)) if extra is None else np.asarray(extra, dtype=float)
    width = EXTRA + extra.shape[1] if width is None else width
    rows = np.full((c_a.shape[0], width), np.inf)
    rows[:, C_A] = c_a
    rows[:, C_S] = c_s
    rows[:, ALPHA] = alpha
    rows[:, EXTRA : EXTRA + extra.shape[1]] = extra
    return rows
