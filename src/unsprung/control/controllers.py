"""Controller objects: a law, its parameters per corner, and the state it keeps.

A controller is built for a list of corners (one :class:`~unsprung.linear.quarter_car.QuarterCar`
per corner: the corner's equivalent quarter car gives ``c_s``, ``c_a`` and the SH/UNS
crossovers), reset for ``n_sim`` simulations and a control period, then called once per
control step with a :class:`~unsprung.control.state.CornerState`; it returns ``F_c`` of
shape ``(n_sim, n_corner)`` and leaves ``mode`` (an integer per corner, named by
``mode_names``) and ``f_est`` (estimated vibration frequency, Hz, NaN where it has none).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from unsprung.control import laws
from unsprung.control.estimators import LinearPredictionEstimator, STFTEstimator
from unsprung.control.h2 import (
    design_for_constraints,
    design_h2,
    discrete_filters,
    sampled_radius,
)
from unsprung.control.lqr import design_lqr
from unsprung.control.state import CornerState
from unsprung.linear.quarter_car import QuarterCar, crossovers_hz


class Controller:
    """Base class; subclasses set ``mode_names`` and implement :meth:`force`.

    ``name`` is the law's name in tables, traces and errors: a registered law gets its CLI
    name from :mod:`unsprung.control.registry` when it is built (the one place it is set, so a
    variant such as ``frs-qc`` goes by its own), a law of one's own sets it as a class
    attribute.
    """

    name = ""
    mode_names: tuple[str, ...] = ("on",)
    #: The name of the law's kind in :mod:`unsprung.control.law_kernels` (``"SKYHOOK"``) if
    #: the class runs a compiled law. Read from the class itself, never inherited
    #: (:meth:`compiled`): a subclass, which may change the law, is called through its
    #: ``force``.
    kernel_law: str | None = None

    def __init__(self, corners: Sequence[QuarterCar], **params):
        if not corners:
            raise ValueError("a controller needs at least one corner")
        self.corners = list(corners)
        self.params = params
        self.c_s = np.array([c.c_s for c in corners])
        self.c_a = np.array([c.c_a for c in corners])
        self.n_corner = len(corners)
        self.reset(1, 1e-3)

    def reset(
        self,
        n_sim: int,
        dt_control: float,
        mode: np.ndarray | None = None,
        f_est: np.ndarray | None = None,
    ) -> None:
        """Prepare for ``n_sim`` simulations stepped every ``dt_control`` seconds.

        ``mode`` and ``f_est`` may be views into a plant's arrays (shape
        ``(n_sim, n_corner)``); the controller then writes its outputs there in place, so
        recording them costs nothing per controller.
        """
        self.n_sim = n_sim
        self.dt_control = dt_control
        shape = (n_sim, self.n_corner)
        self.mode = np.zeros(shape, dtype=np.int8) if mode is None else mode
        self.f_est = np.empty(shape) if f_est is None else f_est
        self.mode[...] = 0
        self.f_est[...] = np.nan
        self._kernel_table = None  # built at the first compiled call, for n_sim rows

    def __call__(self, s: CornerState) -> np.ndarray:
        return self.force(s)

    def force(self, s: CornerState) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def law_parameters(self) -> tuple[float, np.ndarray | None]:
        """A compiled law's ``alpha`` and its own parameter columns per corner (n_corner, k),
        after ``c_a`` and ``c_s`` (:func:`unsprung.control.law_kernels.parameter_rows`)."""
        return 0.0, None

    @property
    def runs_compiled(self) -> bool:
        """Whether the control loop may run this controller as
        :func:`unsprung.control.law_kernels.law_forces`: its class declares ``kernel_law``
        itself."""
        return type(self).__dict__.get("kernel_law") is not None

    def compiled(self) -> tuple[int, np.ndarray] | None:
        """``(kind, parameter rows (n_corner, n_params))`` if :attr:`runs_compiled`, else
        None."""
        return self._kernel_row() if self.runs_compiled else None

    def _kernel_row(self) -> tuple[int, np.ndarray]:
        from unsprung.control import law_kernels

        alpha, extra = self.law_parameters()
        rows = law_kernels.parameter_rows(self.c_a, self.c_s, alpha, extra)
        return getattr(law_kernels, self.kernel_law), rows

    def kernel_force(self, s: CornerState) -> np.ndarray:
        """The force of the compiled law ``kernel_law`` on ``s`` (and its mode, into
        ``mode``): what the control loop computes for this controller's block. ``s`` must
        have the shape the controller was reset for (the kernel indexes without checks)."""
        if s.zs_dot.shape != self.mode.shape:
            raise ValueError(
                f"{self.name or type(self).__name__}: a state of shape {s.zs_dot.shape} for a"
                f" controller reset for {self.mode.shape}; call reset(n_sim, dt_control) first"
            )
        if self._kernel_table is None:
            from unsprung.control.law_kernels import LawTable

            block = (slice(0, self.n_sim), *self._kernel_row())
            self._kernel_table = LawTable.of([block], self.n_sim, self.n_corner)
        f = np.empty(s.zs_dot.shape)
        self._kernel_table.forces(s, f, self.mode)
        return f


# The built-in laws below run compiled (unsprung.control.law_kernels; each kind's formula is
# the numpy form in unsprung.control.laws named in its docstring).


class Passive(Controller):
    """No force."""

    mode_names = ("passive",)
    kernel_law = "PASSIVE"

    def force(self, s):
        return self.kernel_force(s)


class ActiveSkyhook(Controller):
    """Active Skyhook, :func:`unsprung.control.laws.skyhook`."""

    mode_names = ("SH",)
    kernel_law = "SKYHOOK"

    def force(self, s):
        return self.kernel_force(s)


class ActiveGroundhook(Controller):
    """Active Groundhook, :func:`unsprung.control.laws.groundhook`."""

    mode_names = ("GH",)
    kernel_law = "GROUNDHOOK"

    def force(self, s):
        return self.kernel_force(s)


class ActiveHybrid(Controller):
    """Active hybrid, :func:`unsprung.control.laws.hybrid`."""

    mode_names = ("hybrid",)
    kernel_law = "HYBRID"

    def force(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return self.params["alpha"], None


class UnsprungNegativeSkyhook(Controller):
    """Unsprung Negative Skyhook, :func:`unsprung.control.laws.uns`."""

    mode_names = ("UNS",)
    kernel_law = "UNS"

    def force(self, s):
        return self.kernel_force(s)


class LQR(Controller):
    """Full-state LQR per corner, each designed on that corner's quarter car."""

    mode_names = ("LQR",)
    kernel_law = "LQR"  # −(k₀·stroke + k₁·ż_s + k₂·tyre deflection + k₃·ż_u)

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        self.designs = [
            design_lqr(c, params["q_c"], params["q_rh"], params["r_F"]) for c in corners
        ]
        self.gains = np.array([d.k for d in self.designs])  # (n_corner, 4)

    def force(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return 0.0, self.gains


class H2(Controller):
    """H2-optimal full-state law on weighted comfort (:mod:`unsprung.control.h2`), per corner.

    Each corner's gain is designed on its own quarter car; the weighting filters run inside
    the law on the sensed sprung acceleration (one physics step old, as sensed) and tyre
    deflection. With ``q_rh`` None, each corner's ``q_rh`` is the one that holds its
    tyre-deflection power at ``holding_ratio`` × its passive value (the road-holding
    constraint) and, unless ``force_ratio`` is None, its ``r_F`` the one that holds its RMS
    force at ``force_ratio`` × UNS's at the corner's ``c_a`` (the effort constraint).
    """

    mode_names = ("H2",)

    def __init__(self, corners, **params):
        # the designs first: the base constructor resets, and resetting discretises them
        weighting, q_c, r_f = params["weighting"], float(params["q_c"]), float(params["r_F"])
        if params["q_rh"] is None:
            holding, force = float(params["holding_ratio"]), params["force_ratio"]
            force = None if force is None else float(force)
            self.designs = [
                design_for_constraints(c, weighting, q_c, holding, force, r_f) for c in corners
            ]
        else:
            self.designs = [design_h2(c, weighting, q_c, params["q_rh"], r_f) for c in corners]
        gains = np.array([d.k for d in self.designs])  # (n_corner, 4 + n_w)
        self._k_plant, self._k_filter = gains[:, :4], gains[:, 4:]
        super().__init__(corners, **params)

    def reset(self, n_sim, dt_control, mode=None, f_est=None):
        super().reset(n_sim, dt_control, mode, f_est)
        self._sampling_checked = False  # at the first step: the base constructor resets too
        # the filters are the same on every corner (only the gains differ)
        self._phi, self._gamma = discrete_filters(self.designs[0], dt_control)
        self._x_w = np.zeros((n_sim, self.n_corner, self._phi.shape[0]))

    def _sampled_designs(self):
        """The designs whose gains the law applies (checked at the first step)."""
        return self.designs

    def _check_sampling(self):
        radius = max(sampled_radius(d, self.dt_control) for d in self._sampled_designs())
        if radius >= 1.0:
            # a continuous design held over too long a period is unstable (the J-band
            # weights at 1 ms: radius 2.0)
            raise ValueError(
                f"h2: the design is unstable with its force held over a"
                f" {self.dt_control * 1e3:g} ms control period (spectral radius {radius:.3f});"
                " raise r_F or shorten the control period"
            )
        self._sampling_checked = True

    def force(self, s):
        return self._feedback(s, self._k_plant, self._k_filter, "scw,cw->sc")

    def _feedback(self, s, k, k_filter, subscripts: str):
        """``−K X``: the plant gains ``k`` (…, 4) on the sensed state and ``k_filter`` on the
        weighting filters' states, updated here (``subscripts``: the einsum of the latter,
        per corner or per car and corner)."""
        if not self._sampling_checked:
            self._check_sampling()
        # the filters first: the sensed acceleration is the mean over the last step
        u = np.stack((s.zs_ddot, s.tyre_defl), axis=-1)
        self._x_w = self._x_w @ self._phi.T + u @ self._gamma.T
        f = -(
            k[..., 0] * s.stroke
            + k[..., 1] * s.zs_dot
            + k[..., 2] * s.tyre_defl
            + k[..., 3] * s.zu_dot
        )
        return f - np.einsum(subscripts, self._x_w, k_filter)


class SemiActive(Controller):
    """A semi-active law; ``mode`` is 1 where the damper is above c_min."""

    mode_names = ("c_min", "c_max")

    def force(self, s):
        f = self.compute(s)
        self.mode[...] = f != 0.0
        return f

    def compute(self, s):  # pragma: no cover - abstract
        raise NotImplementedError


class SASkyhook2State(SemiActive):
    """Eq. 3.7, :func:`unsprung.control.laws.sa_skyhook_2state`."""

    kernel_law = "SA_SKYHOOK_2STATE"

    def compute(self, s):
        return self.kernel_force(s)


class SASkyhookLinear(SemiActive):
    """Eq. 3.8, :func:`unsprung.control.laws.sa_skyhook_linear`."""

    kernel_law = "SA_SKYHOOK_LINEAR"

    def compute(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return self.params["alpha"], None


class SASkyhookADD(SemiActive):
    """Eq. 3.9, :func:`unsprung.control.laws.sa_skyhook_add`."""

    kernel_law = "SA_SKYHOOK_ADD"

    def compute(self, s):
        return self.kernel_force(s)


class SAGroundhook2State(SemiActive):
    """Eq. 3.13, :func:`unsprung.control.laws.sa_groundhook_2state`."""

    kernel_law = "SA_GROUNDHOOK_2STATE"

    def compute(self, s):
        return self.kernel_force(s)


class SAGroundhookLinear(SemiActive):
    """Eq. 3.14 made dissipative, :func:`unsprung.control.laws.sa_groundhook_linear`."""

    kernel_law = "SA_GROUNDHOOK_LINEAR"

    def compute(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return self.params["alpha"], None


class SAGroundhookADD(SemiActive):
    """Eq. 3.15, :func:`unsprung.control.laws.sa_groundhook_add`."""

    kernel_law = "SA_GROUNDHOOK_ADD"

    def compute(self, s):
        return self.kernel_force(s)


class SAHybrid(SemiActive):
    """Eqs. 3.16–3.19, :func:`unsprung.control.laws.sa_hybrid`."""

    kernel_law = "SA_HYBRID"

    def compute(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return self.params["alpha"], None


class SAMixedSkyhookADD(SemiActive):
    """Eq. 4.7, :func:`unsprung.control.laws.sa_mixed_sh_add` (the selector at
    ``f_alpha_hz``)."""

    kernel_law = "SA_MIXED_SH_ADD"

    def compute(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return 2 * np.pi * self.params["f_alpha_hz"], None


def corner_crossovers(corners: Sequence[QuarterCar], given: Sequence[float] | None) -> np.ndarray:
    """SH/UNS crossovers per corner, Hz, shape (n_corner, k) padded with +inf.

    ``given`` (increasing positive values) applies to every corner; otherwise each corner's
    own are computed from its quarter car.
    """
    if given is not None:
        f = np.asarray(given, dtype=float)
        if f.ndim != 1 or f.size == 0 or np.any(f <= 0) or np.any(np.diff(f) <= 0):
            raise ValueError(f"crossovers must be increasing positive Hz values, got {given}")
        return np.tile(f, (len(corners), 1))
    per_corner = [crossovers_hz(c) for c in corners]
    k = max(len(f) for f in per_corner)
    table = np.full((len(corners), k), np.inf)
    for i, f in enumerate(per_corner):
        table[i, : len(f)] = f
    return table


class MixedSkyhookUNS(Controller):
    """Base of the FRS and STFT controllers: SH or UNS per corner by frequency band."""

    mode_names = ("SH", "UNS")

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        self.crossovers = corner_crossovers(corners, params.get("crossovers_hz"))
        self._neg_c_a = -self.c_a

    def force(self, s):
        use_sh = self.select_skyhook(s)
        self.mode[...] = ~use_sh
        # laws.skyhook (−c_a ż_s) where SH, laws.uns (−c_a ż_u) where UNS, as one product
        # on the selected velocity: the same bits, two array operations instead of five
        return self._neg_c_a * np.where(use_sh, s.zs_dot, s.zu_dot)

    def select_skyhook(self, s):  # pragma: no cover - abstract
        raise NotImplementedError


class FRSMixed(MixedSkyhookUNS):
    """Mixed SH/UNS with three frequency-range selectors (eq. 4.16 as docs/conventions.md reads)."""

    kernel_law = "FRS"  # laws.frs_selects_skyhook_omega2, then SH or UNS as force() below

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        self._omega2 = (2 * np.pi * self.crossovers) ** 2  # (rad/s)², once

    def force(self, s):
        return self.kernel_force(s)

    def law_parameters(self):
        return 0.0, self._omega2

    def select_skyhook(self, s):
        return laws.frs_selects_skyhook_omega2(s.zs_dot, s.zs_ddot, self._omega2)


class FRSPrinted(MixedSkyhookUNS):
    """FRS with eq. 4.16's condition exactly as printed — a diagnostic, not the thesis's intent.

    As printed, SH when ``faster(f1) or (not faster(f2) and faster(f3))``; with f2 < f3 the second
    clause can never hold, so the law is SH above f1 and UNS below it — UNS at the body resonance,
    the opposite of the text (docs/conventions.md, "Errors in the thesis text", 2). It exists to
    test whether the thesis's FRS results came from this reading.
    """

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        if self.crossovers.shape[-1] != 3:
            raise ValueError(
                f"frs-printed: eq. 4.16 needs three crossovers, got {self.crossovers[0].tolist()}"
            )
        self._omega = 2 * np.pi * self.crossovers  # Hz → rad/s, (n_corner, 3)

    def select_skyhook(self, s):
        faster = [laws.faster_than(s.zs_dot, s.zs_ddot, self._omega[:, i]) for i in range(3)]
        return faster[0] | (~faster[1] & faster[2])


class FRSVariant(FRSMixed):
    """FRS built in one of the ways a Simulink/CarMaker model could differ from the text — a
    diagnostic for the question why the thesis's FRS was worse than passive.

    Each parameter at its default gives :class:`FRSMixed` exactly: ``selector`` ``"cog"``
    feeds every corner's selector the body's heave (the mean of the four corners) instead
    of its own signals; ``swap_modes`` applies UNS where the band logic says SH and back;
    ``hz_as_rad`` takes the crossovers in Hz as rad/s (2π lower); ``lowpass_hz`` filters the
    selector's inputs with a first-order low-pass; ``hold_hz`` samples and holds them at
    that rate; ``rate_limit_n_per_s`` limits how fast the force may change (a switch no
    longer jumps); ``uns_sign`` −1 is a sign error in the UNS branch (``+c_a ż_u``).
    """

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        if params.get("selector", "corner") not in ("corner", "cog"):
            raise ValueError(f"selector must be 'corner' or 'cog', got {params['selector']!r}")
        if params.get("hz_as_rad"):
            self._omega2 = self.crossovers**2  # the Hz figures read as rad/s

    def reset(self, n_sim, dt_control, mode=None, f_est=None):
        super().reset(n_sim, dt_control, mode, f_est)
        shape = (n_sim, self.n_corner)
        self._filtered = None  # the selector's (ż_s, z̈_s) after the low-pass, from the first step
        self._held = (np.zeros(shape), np.zeros(shape))
        self._since_hold = math.inf
        self._last_force = np.zeros(shape)

    def _selector_inputs(self, s):
        zs_dot, zs_ddot = s.zs_dot, s.zs_ddot
        if self.params.get("selector") == "cog":
            zs_dot = np.repeat(zs_dot.mean(axis=-1, keepdims=True), self.n_corner, axis=-1)
            zs_ddot = np.repeat(zs_ddot.mean(axis=-1, keepdims=True), self.n_corner, axis=-1)
        cutoff = self.params.get("lowpass_hz")
        if cutoff:
            a = 1.0 - math.exp(-2 * math.pi * cutoff * self.dt_control)  # exact first order
            if self._filtered is None:
                self._filtered = (zs_dot.copy(), zs_ddot.copy())
            v, acc = self._filtered
            v += a * (zs_dot - v)
            acc += a * (zs_ddot - acc)
            zs_dot, zs_ddot = v, acc
        rate = self.params.get("hold_hz")
        if rate:
            self._since_hold += self.dt_control
            if self._since_hold >= 1.0 / rate - 1e-12:
                self._held = (zs_dot.copy(), zs_ddot.copy())
                self._since_hold = 0.0
            zs_dot, zs_ddot = self._held
        return zs_dot, zs_ddot

    def force(self, s):
        zs_dot, zs_ddot = self._selector_inputs(s)
        use_sh = laws.frs_selects_skyhook_omega2(zs_dot, zs_ddot, self._omega2)
        if self.params.get("swap_modes"):
            use_sh = ~use_sh
        self.mode[...] = ~use_sh
        uns = self.params.get("uns_sign", 1.0) * s.zu_dot
        force = self._neg_c_a * np.where(use_sh, s.zs_dot, uns)
        limit = self.params.get("rate_limit_n_per_s")
        if limit:
            step = limit * self.dt_control
            force = self._last_force + np.clip(force - self._last_force, -step, step)
            self._last_force = force
        return force


class STFTMixed(MixedSkyhookUNS):
    """Mixed SH/UNS switched by an STFT estimate of the sprung-acceleration frequency."""

    def __init__(self, corners, **params):
        self.estimator = STFTEstimator(
            fs_hz=params["fs_hz"],
            window_s=params["window_s"],
            zero_pad=params["zero_pad"],
            interpolate=params["interpolate"],
        )
        super().__init__(corners, **params)

    def reset(self, n_sim, dt_control, mode=None, f_est=None):
        super().reset(n_sim, dt_control, mode, f_est)
        decimation = self.estimator.fs_hz * dt_control
        # the estimator samples every `every` control steps; the control rate must be an
        # integer multiple of the sensor rate so samples are evenly spaced
        self.every = int(round(1.0 / decimation))
        if self.every < 1 or abs(self.every * decimation - 1.0) > 1e-9:
            raise ValueError(
                f"{self.name}: control period {dt_control} s is not a whole fraction of the"
                f" {self.estimator.fs_hz} Hz sensor period"
            )
        self.estimator.reset((n_sim, self.n_corner))
        self._calls = 0
        self.f_est[...] = 0.0

    def select_skyhook(self, s):
        # the estimate, and so the band, only changes on a sensor sample (every `every` steps)
        if self._calls % self.every == 0:
            self.f_est[...] = self.estimator.push(s.zs_ddot)
            self._use_sh = laws.band_selects_skyhook(self.f_est, self.crossovers)
        self._calls += 1
        return self._use_sh


def tone_costs(qc: QuarterCar, f_hz: np.ndarray, laws: Sequence[str]):
    """Each law's per-tone share of the frequency-domain indices on ``qc``.

    Returns ``(acc, td, n_c, n_rh)``: ``acc[i]`` is law i's |H_acc|²/N_c on the J_c band and
    ``td[i]`` its |H_td|²/N_rh on the J_rh band (zero outside), N_c and N_rh the passive
    car's energies over those bands, so a law chosen per frequency has
    ``J_c = ∫ acc df`` over the band. The per-tone oracle of scripts/beyond_limits.py and
    the GH band of :func:`groundhook_band_hz` both pick by ``acc + w·td``.
    """
    from unsprung.linear.quarter_car import frequency_response
    from unsprung.metrics.kpi import BAND_COMFORT, BAND_ROAD_HOLDING

    f = np.asarray(f_hz, dtype=float)
    comfort = (f >= BAND_COMFORT[0]) & (f <= BAND_COMFORT[1])
    holding = (f >= BAND_ROAD_HOLDING[0]) & (f <= BAND_ROAD_HOLDING[1])
    passive = frequency_response(qc, f, "passive")
    n_c = float(np.trapezoid(np.abs(passive.sprung_acc[comfort]) ** 2, f[comfort]))
    n_rh = float(np.trapezoid(np.abs(passive.tyre_defl[holding]) ** 2, f[holding]))
    responses = [frequency_response(qc, f, law) for law in laws]
    acc = np.array([np.abs(r.sprung_acc) ** 2 / n_c * comfort for r in responses])
    td = np.array([np.abs(r.tyre_defl) ** 2 / n_rh * holding for r in responses])
    return acc, td, n_c, n_rh


def groundhook_band_hz(qc: QuarterCar, road_holding_weight: float) -> tuple[float, float]:
    """The band around wheel hop (Hz) where GH beats both SH and UNS on ``qc``.

    At each frequency of a fine grid the law of SH, UNS and GH (active, gain ``c_a``) with
    the lowest cost ``acc + w·td`` of :func:`tone_costs` wins (``w`` the weight on road
    holding); the band is GH's winning interval that holds the wheel-hop resonance, or the
    empty band ``(inf, inf)`` if GH does not win there.
    """
    from unsprung.linear.quarter_car import resonances_hz

    f = np.geomspace(0.3, 40.0, 4000)
    acc, td, _, _ = tone_costs(qc, f, ("sh", "uns", "gh"))
    gh = np.argmin(acc + road_holding_weight * td, axis=0) == 2
    hop = int(np.argmin(np.abs(f - resonances_hz(qc)[1])))
    if not gh[hop]:
        return (np.inf, np.inf)
    lo, hi = hop, hop
    while lo > 0 and gh[lo - 1]:
        lo -= 1
    while hi < f.size - 1 and gh[hi + 1]:
        hi += 1
    return (float(f[lo]), float(f[hi]))


class ThreeModeSTFT(STFTMixed):
    """Mixed SH / UNS / GH by the STFT estimate: GH in a band around wheel hop.

    Outside the band it is the STFT law (SH or UNS by the SH/UNS crossovers); inside,
    Groundhook ``F = +c_a ż_u`` damps the hub against the road where road holding is lost.
    The band is each corner's :func:`groundhook_band_hz` at ``road_holding_weight`` unless
    ``gh_band_hz`` gives one for every corner.
    """

    mode_names = ("SH", "UNS", "GH")

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        given = params.get("gh_band_hz")
        if given is not None:
            lo, hi = (float(v) for v in given)
            if not 0 < lo < hi:
                raise ValueError(f"gh_band_hz must be (low, high) with 0 < low < high, got {given}")
            bands = [(lo, hi)] * len(corners)
        else:
            bands = [groundhook_band_hz(qc, params["road_holding_weight"]) for qc in corners]
        self.gh_band = np.array(bands)  # (n_corner, 2), Hz

    def force(self, s):
        use_sh = self.select_skyhook(s)  # updates f_est at the sensor rate
        in_band = (self.f_est >= self.gh_band[:, 0]) & (self.f_est <= self.gh_band[:, 1])
        self.mode[...] = np.where(in_band, 2, np.where(use_sh, 0, 1))
        sh_or_uns = np.where(use_sh, laws.skyhook(s.zs_dot, self.c_a), laws.uns(s.zu_dot, self.c_a))
        return np.where(in_band, laws.groundhook(s.zu_dot, self.c_a), sh_or_uns)


class FrequencyBlend(Controller):
    """Frequency-shaped blend of SH and UNS, no frequency estimator:
    ``F_c = −c_a (W_SH(s) ż_s + W_UNS(s) ż_u)`` with ``W_SH + W_UNS = 1``.

    ``W_UNS`` is UNS's share: for crossovers f1 < f2 < f3 … (SH below f1, UNS above, SH
    again above f2 …: each corner's own, :func:`corner_crossovers`) it is the alternating
    sum of first-order high-passes ``HP_f1 − HP_f2 + HP_f3 …``, so that it is 0 well below
    f1 and tends to 1 (or 0) in each band as the switch would. Since ``W_SH = 1 − W_UNS``,
    ``F_c = −c_a ż_s + c_a W_UNS(ż_s − ż_u)``: one bank of high-passes on the stroke rate.
    Each high-pass is the exact discretisation of ``s / (s + ω)`` for a signal held over a
    control period: ``y_k = λ (y_(k−1) + x_k − x_(k−1))``, ``λ = e^(−ω Δt)``.
    """

    mode_names = ("blend",)

    def __init__(self, corners, **params):
        # before the base class, whose constructor resets the filters
        self.crossovers = corner_crossovers(corners, params.get("crossovers_hz"))
        super().__init__(corners, **params)

    def reset(self, n_sim, dt_control, mode=None, f_est=None):
        super().reset(n_sim, dt_control, mode, f_est)
        self._lam = np.exp(-2 * np.pi * self.crossovers * dt_control)  # (n_corner, k); inf → 0
        k = self.crossovers.shape[-1]
        self._sign = np.where(np.arange(k) % 2 == 0, 1.0, -1.0)
        self._hp = np.zeros((n_sim, self.n_corner, k))
        self._last = None

    def force(self, s):
        rate = s.zs_dot - s.zu_dot  # the stroke rate the blend filters
        if self._last is None:
            self._last = rate.copy()
        self._hp += (rate - self._last)[..., None]
        self._hp *= self._lam
        self._last = rate.copy()
        w_uns = (self._hp * self._sign).sum(axis=-1)
        return -self.c_a * s.zs_dot + self.c_a * w_uns


class LPMixed(STFTMixed):
    """Mixed SH/UNS switched by a recursive, windowless frequency estimate of the body's
    acceleration (:class:`~unsprung.control.estimators.LinearPredictionEstimator`) at the
    STFT's sensor rate: exact on a tone, a latency of its time constant. The sampling and
    the band logic are the STFT law's; only the estimator differs."""

    def __init__(self, corners, **params):
        self.estimator = LinearPredictionEstimator(params["fs_hz"], params["time_constant_s"])
        MixedSkyhookUNS.__init__(self, corners, **params)  # not STFTMixed's: no STFT
