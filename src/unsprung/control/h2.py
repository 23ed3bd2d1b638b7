"""H2-optimal full-state law on frequency-weighted comfort: the bound other laws are held to.

The plant is the quarter car in LQR coordinates (:func:`~unsprung.control.lqr.lqr_matrices`:
``x = (z_s − z_u, ż_s, z_u − z_r, ż_u)``, input ``F_c``, disturbance the road velocity
``ż_r``), taken as white noise: a road whose displacement PSD falls as n⁻², as the Gerotek
roads' do (Table 2.3, n ≈ 2). Two outputs are weighted by filters that run inside the law:

- comfort ``y_c = W_c(s) z̈_s``;
- road holding ``y_rh = W_rh(s) (z_u − z_r)``, the tyre deflection (σ_Fz = k_t σ_td).

and the law minimises the stationary cost ``E[q_c y_c² + q_rh y_rh² + r_F F_c²]``.

Weightings (``weighting``):

- ``wv`` (default): ``W_c`` the Zuo–Nayfeh fit of ISO 2631-1 Wk, the weighting VDV_v is
  computed with (:data:`unsprung.metrics.weighting.WV`), ``W_rh = 1``;
- ``wk``: the same with the exact ISO 2631-1 Wk;
- ``j-bands``: the thesis's frequency-domain indices J_c and J_rh (eqs. 2.9–2.11), which
  integrate the responses to a road *displacement* flat in frequency over 1–20 Hz (sprung
  acceleration) and 1–30 Hz (tyre deflection). A displacement flat in frequency is a
  velocity rising as ω, so with white road velocity the weights carry a factor s:
  ``W = s · HP₂(1 Hz) · LP₂(f_hi)`` (second-order Butterworth edges, an approximation of the
  bands' sharp edges).

Optimality. With the augmented state ``X = (x, x_c, x_rh)`` (plant and weighting-filter
states) known and a white disturbance, the state feedback ``F_c = −K X`` of the Riccati
equation is the optimum of the cost over *all* causal laws that know X, linear or not
(the full-information H2 problem; for a Gaussian road a nonlinear law gains nothing). So on
a road of white velocity no law does better in this cost; a switching law can do better on
a pure tone or a slow chirp, whose frequency it can estimate and exploit. The cost has a
cross term (``z̈_s = C x + D F_c``) exactly as :mod:`unsprung.control.lqr` handles it.

The indices of a design (:func:`h2_indices`) are its closed-loop H2 norms from the solution
of a Lyapunov equation, relative to the passive car's, and its RMS force relative to UNS's
under the same road.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from unsprung.control import preview
from unsprung.control.lqr import lqr_matrices
from unsprung.linear.quarter_car import QuarterCar, check_stable, state_response
from unsprung.metrics.kpi import BAND_COMFORT, BAND_ROAD_HOLDING
from unsprung.metrics.weighting import WK, WV

WEIGHTINGS = ("wv", "wk", "j-bands")


@dataclass(frozen=True)
class Filter:
    """A SISO filter ``ẋ = A x + B u, y = C x + D u`` (SI units, s in rad/s)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: float

    @property
    def order(self) -> int:
        return self.a.shape[0]

    @classmethod
    def from_tf(cls, num, den) -> Filter:
        import scipy.signal  # here: the law registry imports without scipy

        a, b, c, d = scipy.signal.tf2ss(num, den)
        return cls(a, b[:, 0], c[0], float(d[0, 0]))


def _band_weight(lo_hz: float, hi_hz: float) -> Filter:
    """``s · HP₂(lo) · LP₂(hi)``: a flat-displacement band seen through white velocity."""
    w1, w2 = 2 * math.pi * lo_hz, 2 * math.pi * hi_hz
    num = np.polymul([1.0, 0.0, 0.0, 0.0], [w2**2])
    den = np.polymul([1.0, math.sqrt(2) * w1, w1**2], [1.0, math.sqrt(2) * w2, w2**2])
    return Filter.from_tf(num, den)


def weighting_filters(weighting: str) -> tuple[Filter, Filter | None]:
    """``(W_c, W_rh)`` of a weighting name; ``W_rh`` None means 1 (no filter states)."""
    if weighting == "wv":
        return Filter.from_tf(WV.num, WV.den), None
    if weighting == "wk":
        return Filter.from_tf(WK.num, WK.den), None
    if weighting == "j-bands":
        return _band_weight(*BAND_COMFORT), _band_weight(*BAND_ROAD_HOLDING)
    raise ValueError(f"h2: weighting must be one of {', '.join(WEIGHTINGS)}, got {weighting!r}")


@dataclass(frozen=True)
class Augmented:
    """The quarter car with its weighting filters: ``Ẋ = A X + B F + E ż_r``.

    Rows of the outputs: ``y_c = c_c X + d_c F``, ``y_rh = c_rh X``, ``z̈_s = c_acc X + d_acc F``.
    """

    a: np.ndarray
    b: np.ndarray
    e: np.ndarray
    c_c: np.ndarray
    d_c: float
    c_rh: np.ndarray
    c_acc: np.ndarray
    d_acc: float
    w_c: Filter
    w_rh: Filter | None
    weighting: str


@functools.lru_cache(maxsize=64)
def augment(qc: QuarterCar, weighting: str) -> Augmented:
    """Append the weighting filters' states to the quarter car's (order of the docstring).
    Cached: a constraint search designs on the same plant tens of times."""
    a, b, e, c_acc, d_acc = lqr_matrices(qc)
    w_c, w_rh = weighting_filters(weighting)
    n_c = w_c.order
    n_rh = 0 if w_rh is None else w_rh.order
    n = 4 + n_c + n_rh
    big_a = np.zeros((n, n))
    big_a[:4, :4] = a
    big_a[4 : 4 + n_c, :4] = np.outer(w_c.b, c_acc)  # the comfort filter reads z̈_s
    big_a[4 : 4 + n_c, 4 : 4 + n_c] = w_c.a
    big_b = np.concatenate([b, w_c.b * d_acc, np.zeros(n_rh)])
    big_e = np.concatenate([e, np.zeros(n_c + n_rh)])
    c_c = np.concatenate([w_c.d * c_acc, w_c.c, np.zeros(n_rh)])
    c_rh = np.zeros(n)
    if w_rh is None:
        c_rh[2] = 1.0  # tyre deflection itself
    else:
        big_a[4 + n_c :, 2] = w_rh.b  # the road-holding filter reads the tyre deflection
        big_a[4 + n_c :, 4 + n_c :] = w_rh.a
        c_rh[4 + n_c :] = w_rh.c
        c_rh[2] = w_rh.d
    c_full = np.concatenate([c_acc, np.zeros(n_c + n_rh)])
    return Augmented(
        big_a, big_b, big_e, c_c, w_c.d * d_acc, c_rh, c_full, d_acc, w_c, w_rh, weighting
    )  # fmt: skip


@dataclass(frozen=True)
class H2Design:
    """One H2 design: the augmented plant and the gain ``K`` (``F_c = −K X``).

    ``riccati`` is the Riccati solution ``P`` and ``r_total`` the input weight ``R = r_F +
    q_c d_c²`` of the cost with its cross term (the road preview's feedforward is made of
    them: :mod:`unsprung.control.preview`); ``q_c`` the comfort weight.
    """

    plant: Augmented
    k: np.ndarray
    q_rh: float
    r_f: float
    riccati: np.ndarray
    r_total: float
    q_c: float

    def closed_loop(self) -> np.ndarray:
        return self.plant.a - np.outer(self.plant.b, self.k)

    def frequency_response(self, f_hz: np.ndarray) -> dict[str, np.ndarray]:
        """Complex responses to road displacement (``ż_r = s z_r``) at ``f_hz``:
        ``sprung_acc``, ``unsprung_acc`` (1/s²), ``sprung_disp``, ``tyre_defl``, ``stroke``
        (-) and ``force`` (N/m)."""
        zero = np.zeros_like(self.plant.e)  # the road enters through its velocity alone
        _, s, x = state_response(self.closed_loop(), zero, self.plant.e, f_hz)
        force = -x @ self.k
        return {
            "sprung_acc": x @ self.plant.c_acc + self.plant.d_acc * force,
            "unsprung_acc": s * x[:, 3],
            "sprung_disp": x[:, 0] + x[:, 2] + 1.0,  # z_s = stroke + tyre deflection + z_r
            "tyre_defl": x[:, 2],
            "stroke": x[:, 0],
            "force": force,
        }


def design_h2(qc: QuarterCar, weighting: str, q_c: float, q_rh: float, r_f: float) -> H2Design:
    """Solve the H2 problem of the module docstring on ``qc``.

    Parameters
    ----------
    weighting : {"wv", "wk", "j-bands"}
    q_c : float
        Weight on the weighted comfort output squared (s⁴/m² for ``wv``/``wk``).
    q_rh : float
        Weight on the (weighted) tyre deflection squared (1/m² for ``wv``/``wk``).
    r_f : float
        Weight on the control force squared, 1/N²; positive.
    """
    for name, value in (("q_c", q_c), ("q_rh", q_rh), ("r_F", r_f)):
        if not np.isfinite(value) or value < 0:
            raise ValueError(f"h2: weight {name} must be a non-negative number, got {value!r}")
    p = augment(qc, weighting)
    q = q_c * np.outer(p.c_c, p.c_c) + q_rh * np.outer(p.c_rh, p.c_rh)
    n = q_c * p.c_c * p.d_c
    r = r_f + q_c * p.d_c**2
    if r <= 0:
        raise ValueError(f"h2: the input weight r_F must be positive, got {r_f!r}")
    import scipy.linalg  # here: the law registry imports without scipy

    sol = scipy.linalg.solve_continuous_are(p.a, p.b[:, None], q, np.array([[r]]), s=n[:, None])
    k = (p.b @ sol + n) / r
    design = H2Design(p, k, float(q_rh), float(r_f), sol, float(r), float(q_c))
    check_stable(design.closed_loop(), "h2 closed loop")
    return design


def _output_powers(plant: Augmented, k: np.ndarray) -> dict[str, float]:
    """Stationary output variances under white road velocity of unit PSD, from the
    Lyapunov equation ``A_cl Σ + Σ A_clᵀ + E Eᵀ = 0``."""
    a_cl = plant.a - np.outer(plant.b, k)
    check_stable(a_cl, "h2 closed loop")
    import scipy.linalg  # here: the law registry imports without scipy

    sigma = scipy.linalg.solve_continuous_lyapunov(a_cl, -np.outer(plant.e, plant.e))
    rows = {
        "comfort": plant.c_c - plant.d_c * k,
        "holding": plant.c_rh,
        "force": -k,
    }
    return {name: float(row @ sigma @ row) for name, row in rows.items()}


@functools.lru_cache(maxsize=64)
def _references(qc: QuarterCar, weighting: str) -> tuple[dict, dict]:
    """The output powers of the passive car and of UNS (gain ``qc.c_a``) on ``qc``'s plant:
    the same for every design on it, so computed once."""
    plant = augment(qc, weighting)
    zero = np.zeros(plant.a.shape[0])
    uns_gain = zero.copy()
    uns_gain[3] = qc.c_a  # F = −c_a ż_u
    return _output_powers(plant, zero), _output_powers(plant, uns_gain)


def preview_powers(design: H2Design, preview_s: float) -> dict[str, float]:
    """The design's comfort, road-holding and force powers with the optimal feedforward on
    the road ``preview_s`` seconds ahead (:func:`unsprung.control.preview.output_powers`);
    at 0 s the powers of the design alone."""
    p = design.plant
    rows = {
        "comfort": (p.c_c - p.d_c * design.k, p.d_c),
        "holding": (p.c_rh, 0.0),
        "force": (-design.k, 1.0),
    }
    a_cl = design.closed_loop()
    return preview.output_powers(a_cl, p.b, p.e, design.riccati, design.r_total, rows, preview_s)


def preview_weights(design: H2Design, dt: float, n: int) -> np.ndarray:
    """The design's feedforward weights (N/m) on the road heights ``z_r(t + j dt)``, j = 0 …
    n (:func:`unsprung.control.preview.chain_weights`)."""
    p = design.plant
    a_cl = design.closed_loop()
    return preview.chain_weights(a_cl, p.b, p.e, design.riccati, design.r_total, dt, n)


def h2_indices(qc: QuarterCar, design: H2Design, preview_s: float = 0.0) -> dict[str, float]:
    """The design's comfort and road-holding powers relative to passive's and its RMS force
    relative to UNS's (gain ``qc.c_a``), all under the same white road velocity; with
    ``preview_s`` > 0, of the design with its optimal feedforward on that much road preview
    (the references have none)."""
    passive, uns = _references(qc, design.plant.weighting)
    if preview_s > 0:
        own = preview_powers(design, preview_s)
    else:
        own = _output_powers(design.plant, design.k)
    return {
        "comfort": own["comfort"] / passive["comfort"],
        "holding": own["holding"] / passive["holding"],
        "force_rms": math.sqrt(own["force"] / uns["force"]),
    }


def design_for_holding(
    qc: QuarterCar,
    weighting: str,
    q_c: float,
    r_f: float,
    holding_ratio: float,
    preview_s: float = 0.0,
) -> H2Design:
    """The design whose road-holding power is ``holding_ratio`` × the passive car's on ``qc``
    (the road-holding constraint), found by Brent's method on log₁₀ q_rh in [−2, 9]; with
    ``preview_s`` > 0, the power of the design with its feedforward on that much preview."""
    if not np.isfinite(holding_ratio) or holding_ratio <= 0:
        raise ValueError(f"h2: holding_ratio must be positive, got {holding_ratio!r}")

    def excess(log_q_rh: float) -> float:
        design = design_h2(qc, weighting, q_c, 10.0**log_q_rh, r_f)
        return h2_indices(qc, design, preview_s)["holding"] - holding_ratio

    lo, hi = -2.0, 9.0
    if excess(lo) <= 0:  # met without weighting road holding at all
        return design_h2(qc, weighting, q_c, 10.0**lo, r_f)
    if excess(hi) > 0:
        raise ValueError(
            f"h2: no q_rh up to 1e9 brings road holding to {holding_ratio} × passive's"
        )
    import scipy.optimize  # here: the law registry imports without scipy

    log_q_rh = scipy.optimize.brentq(excess, lo, hi, xtol=1e-6)
    return design_h2(qc, weighting, q_c, 10.0**log_q_rh, r_f)


@functools.lru_cache(maxsize=64)
def design_for_constraints(
    qc: QuarterCar,
    weighting: str,
    q_c: float,
    holding_ratio: float,
    force_ratio: float | None,
    r_f: float,
    preview_s: float = 0.0,
) -> H2Design:
    """The design that meets both constraints on ``qc``: road-holding power ``holding_ratio``
    × passive's (by q_rh) and RMS force ``force_ratio`` × UNS's (by r_F; with None, ``r_f``
    is kept). Alternates the two one-dimensional solves (q_rh for r_F, then r_F for q_rh)
    until r_F moves by less than 0.01 % (a few rounds: the two barely interact). Cached: a
    study builds the same corner's law once per batch. With ``preview_s`` > 0 both
    constraints hold for the design with its optimal feedforward on that much road preview
    (:mod:`unsprung.control.preview`)."""
    if force_ratio is None:
        return design_for_holding(qc, weighting, q_c, r_f, holding_ratio, preview_s)
    if not np.isfinite(force_ratio) or force_ratio <= 0:
        raise ValueError(f"h2: force_ratio must be positive, got {force_ratio!r}")
    log_r_f = math.log10(r_f)
    for _ in range(20):
        q_rh = design_for_holding(qc, weighting, q_c, 10.0**log_r_f, holding_ratio, preview_s).q_rh

        def excess(log_r: float, q_rh=q_rh) -> float:
            design = design_h2(qc, weighting, q_c, q_rh, 10.0**log_r)
            return h2_indices(qc, design, preview_s)["force_rms"] - force_ratio

        # r_F from 1e-12 (the Riccati solution is still well conditioned) to 10 (no force)
        import scipy.optimize  # here: the law registry imports without scipy

        if excess(-12.0) <= 0:
            new = -12.0  # the force stays below the limit however cheap it is
        elif excess(1.0) > 0:
            raise ValueError(f"h2: no r_F up to 10 brings the RMS force to {force_ratio} × UNS's")
        else:
            new = scipy.optimize.brentq(excess, -12.0, 1.0, xtol=1e-6)
        if abs(new - log_r_f) < math.log10(1.0001):
            break
        log_r_f = new
    return design_for_holding(qc, weighting, q_c, 10.0**new, holding_ratio, preview_s)


def _hold(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order hold of ``ẋ = A x + B u`` over ``dt``: ``(A_d, B_d)`` from the
    exponential of the block matrix ``[[A, B], [0, 0]]·dt``."""
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n] = a * dt
    block[:n, n:] = b * dt
    import scipy.linalg  # here: the law registry imports without scipy

    e = scipy.linalg.expm(block)
    return e[:n, :n], e[:n, n:]


def discrete_filters(design: H2Design, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation of the design's weighting filters, read by the
    law from measured ``(z̈_s, z_u − z_r)`` held over a control period ``dt``:
    ``x_w ← Φ x_w + Γ u``. Returns ``(Φ, Γ)`` of shapes ``(n_w, n_w)``, ``(n_w, 2)``."""
    p = design.plant
    n_c = p.w_c.order
    n_w = p.a.shape[0] - 4
    a = p.a[4:, 4:]
    b = np.zeros((n_w, 2))
    b[:n_c, 0] = p.w_c.b
    if p.w_rh is not None:
        b[n_c:, 1] = p.w_rh.b
    return _hold(a, b, dt)


def sampled_radius(design: H2Design, dt: float) -> float:
    """Spectral radius of the design's loop with its force held over periods ``dt``: the
    augmented plant's zero-order hold ``(A_d, B_d)`` and ``A_d − B_d K``; below 1 the
    sampled loop is stable (the continuous design's own check does not see the hold)."""
    a_d, b_d = _hold(design.plant.a, design.plant.b[:, None], dt)
    return float(np.abs(np.linalg.eigvals(a_d - b_d @ design.k[None, :])).max())
