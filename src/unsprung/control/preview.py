"""Optimal road preview for a linear-quadratic law under a white disturbance.

The plant ``ẋ = A x + B u + E w`` with ``w`` white of unit intensity (the road velocity
``ż_r`` for :mod:`unsprung.control.h2`) and the stationary cost
``E[xᵀQx + 2xᵀN u + R u²]`` has, without preview, the optimum ``u = −K x`` of the Riccati
solution ``P`` (``K = R⁻¹(BᵀP + Nᵀ)``, ``A_c = A − B K``) at the cost ``J₀ = EᵀPE``. When
``w`` is known ``τ`` seconds ahead (Tomizuka 1975; for car suspensions Hać 1992) the optimum
adds a feedforward on the previewed disturbance and keeps the same ``K``::

    u(t) = −K x(t) − R⁻¹ ∫₀^τ h(σ) w(t + σ) dσ,      h(σ) = Bᵀ e^(A_cᵀσ) P E

(the costate of the known part of the disturbance; what lies beyond ``τ`` has zero mean),
and the cost falls by what the feedforward removes::

    J(τ) = EᵀPE − EᵀP W(τ) P E / R,     W(τ) = ∫₀^τ e^(A_c σ) B Bᵀ e^(A_cᵀσ) dσ

``W(τ) = W∞ − e^(A_c τ) W∞ e^(A_cᵀτ)`` with ``A_c W∞ + W∞ A_cᵀ + BBᵀ = 0``: the cost falls
monotonically with ``τ`` to ``J(∞) = EᵀPE − EᵀP W∞ P E / R`` (the non-causal optimum, which
knows the whole disturbance).

The law reads the road as heights ``z_j = z_r(t + jΔ)``, j = 0 … n, on a delay chain at the
control period ``Δ = τ / n``, not as a velocity: with the velocity taken constant over each
period (``(z_(j+1) − z_j)/Δ``) the feedforward is exactly ``Σ_j w_j z_j``
(:func:`chain_weights`), whose weights sum to zero (a constant height offset, which no
height sensor knows, changes nothing).

Output powers with preview (:func:`output_powers`) come from the impulse response of the
whole loop: a unit impulse of ``w`` at ``t = 0`` is previewed from ``t = −τ`` and the
feedforward moves the car before it arrives. On ``[−τ, 0)`` the state and the costate
``ξ(t) = e^(−A_cᵀ t) P E`` run together, ``d(x, ξ)/dt = [[A_c, −B Bᵀ/R], [0, −A_cᵀ]] (x, ξ)``
from ``(0, e^(A_cᵀτ) P E)``, the feedforward ``−Bᵀξ/R``; each output's square is integrated
over steps of at most 1 ms and 3 of the loop's fastest time constants, exactly (Van
Loan's block exponential), the costate taken from ``t = 0`` backwards, where it decays;
from ``t = 0`` on, the impulse adds ``E`` to the state and the loop decays freely (an
observability Gramian).
"""

from __future__ import annotations

import math

import numpy as np

#: The longest step of the exact integration over the preview window, s.
MAX_STEP_S = 1e-3


def _lyap(a: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``X`` with ``A X + X Aᵀ + Q = 0``."""
    import scipy.linalg  # here: the law registry imports without scipy

    return scipy.linalg.solve_continuous_lyapunov(a, -q)


def _expm(m: np.ndarray) -> np.ndarray:
    import scipy.linalg

    return scipy.linalg.expm(m)


def cost_without_preview(p: np.ndarray, e: np.ndarray) -> float:
    """``J₀ = EᵀPE``: the stationary cost of ``u = −Kx`` under unit white ``w``."""
    return float(e @ p @ e)


def cost_reduction(
    a_cl: np.ndarray, b: np.ndarray, e: np.ndarray, p: np.ndarray, r: float, tau_s: float
) -> float:
    """``EᵀP W(τ) P E / R``, what a preview of ``tau_s`` seconds (``math.inf``: the whole
    future) takes off the cost (module docstring); 0 at ``τ = 0``."""
    if not tau_s >= 0:
        raise ValueError(f"preview: the preview time must be ≥ 0 s, got {tau_s!r}")
    if tau_s == 0:
        return 0.0
    w_inf = _lyap(a_cl, np.outer(b, b))
    if math.isinf(tau_s):
        w_tau = w_inf
    else:
        decay = _expm(a_cl * tau_s)
        w_tau = w_inf - decay @ w_inf @ decay.T
    pe = p @ e
    return float(pe @ w_tau @ pe / r)


def chain_weights(
    a_cl: np.ndarray, b: np.ndarray, e: np.ndarray, p: np.ndarray, r: float, dt: float, n: int
) -> np.ndarray:
    """Weights ``w_j`` (N/m), j = 0 … n, of the feedforward ``u_ff = Σ_j w_j z_r(t + j dt)``
    on a chain of ``n`` periods of ``dt`` (the module docstring's discretisation):
    ``w_j = (H_j − H_(j−1)) / dt``, ``H_j = R⁻¹ ∫_(j dt)^((j+1) dt) h(σ) dσ`` (``H_(−1) = H_n
    = 0``), each integral exact: ``∫ e^(A_cᵀσ) dσ = A_c⁻ᵀ (e^(A_cᵀ b) − e^(A_cᵀ a))``."""
    if n < 0 or dt <= 0:
        raise ValueError(f"preview: chain of {n} periods of {dt!r} s")
    if n == 0:
        return np.zeros(1)
    pe = p @ e
    step = _expm(a_cl.T * dt)
    g = np.empty(n + 1)  # g_j = R⁻¹ Bᵀ A_c⁻ᵀ e^(A_cᵀ j dt) P E
    lift = np.linalg.solve(a_cl.T, np.eye(a_cl.shape[0]))  # A_c⁻ᵀ
    v = pe.copy()
    for j in range(n + 1):
        g[j] = b @ lift @ v / r
        v = step @ v
    h = np.diff(g)  # H_0 … H_(n−1)
    weights = np.zeros(n + 1)
    weights[:n] += h
    weights[1:] -= h
    return weights / dt


def _integral_step(m: np.ndarray, s: np.ndarray, dt: float) -> np.ndarray:
    """``∫₀^dt e^(Mᵀt) S e^(M t) dt`` by Van Loan's block exponential."""
    k = m.shape[0]
    block = np.zeros((2 * k, 2 * k))
    block[:k, :k] = -m.T * dt
    block[:k, k:] = s * dt
    block[k:, k:] = m * dt
    f = _expm(block)
    return f[k:, k:].T @ f[:k, k:]


def _balanced(a_cl, b, e, p, rows):
    """The same loop in a state ``x = T x̃`` with ``T`` diagonal, ``T⁻¹ A_c T`` balanced
    (:func:`scipy.linalg.matrix_balance`): the powers do not change, the rounding does."""
    import scipy.linalg

    _, t = scipy.linalg.matrix_balance(a_cl, permute=False, separate=True)
    t = t[0]
    scaled = {k: (c * t, d) for k, (c, d) in rows.items()}
    return a_cl * t[None, :] / t[:, None], b / t, e / t, p * np.outer(t, t), scaled


def output_powers(
    a_cl: np.ndarray,
    b: np.ndarray,
    e: np.ndarray,
    p: np.ndarray,
    r: float,
    rows: dict[str, tuple[np.ndarray, float]],
    tau_s: float,
) -> dict[str, float]:
    """Stationary powers of outputs ``y = c x + d u_ff`` of the loop with preview ``tau_s``
    under unit white ``w`` (module docstring).

    Parameters
    ----------
    rows : dict
        Output name → ``(c, d)``: its row on the state of the loop *with* its feedback (for
        ``y = C x + D u``, ``c = C − D K``) and its feedthrough of the feedforward.
    """
    # a balanced state first (the weighting filters' canonical forms hold entries of 1e9)
    a_cl, b, e, p, rows = _balanced(a_cl, b, e, p, rows)
    if not tau_s >= 0:
        raise ValueError(f"preview: the preview time must be ≥ 0 s, got {tau_s!r}")
    n = a_cl.shape[0]
    x0 = e.copy()
    seg = {name: 0.0 for name in rows}
    if tau_s > 0:
        # steps of at most 3 of the loop's fastest time constants: over longer ones the
        # costate's growing modes cost the exponentials their digits (the j-bands weights'
        # 5 300 rad/s pole: 2e-4 of the power at 1 ms steps, 4e-6 at these)
        longest = min(MAX_STEP_S, 3.0 / np.abs(np.linalg.eigvals(a_cl)).max())
        steps = max(1, math.ceil(tau_s / longest - 1e-9))
        dt = tau_s / steps
        m = np.zeros((2 * n, 2 * n))
        m[:n, :n] = a_cl
        m[:n, n:] = -np.outer(b, b) / r
        m[n:, n:] = -a_cl.T
        big_rows = {k: np.concatenate([c, -d * b / r]) for k, (c, d) in rows.items()}
        phis = {k: _integral_step(m, np.outer(row, row), dt) for k, row in big_rows.items()}
        # the costate from t = 0 backwards, where it decays: run forwards, its rounding
        # would grow as the loop's fastest poles decay (e^(1000 rad/s · τ))
        back = _expm(a_cl.T * dt)
        xi = np.empty((steps + 1, n))
        xi[steps] = p @ e
        for k in range(steps - 1, -1, -1):
            xi[k] = back @ xi[k + 1]
        prop = _expm(m * dt)[:n]  # one step of (x, ξ) → x
        prop_x, drive = prop[:, :n], xi[:steps] @ prop[:, n:].T
        z = np.zeros((steps + 1, 2 * n))
        z[:, n:] = xi
        x = np.zeros(n)
        for k in range(steps):
            x = prop_x @ x + drive[k]
            z[k + 1, :n] = x
        for name, phi in phis.items():
            seg[name] = float(((z[:steps] @ phi) * z[:steps]).sum())
        x0 += z[steps, :n]
    out = {}
    for k, (c, _) in rows.items():
        gram = _lyap(a_cl.T, np.outer(c, c))
        out[k] = float(seg[k] + x0 @ gram @ x0)
    return out
