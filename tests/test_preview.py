"""Road preview: the optimal feedforward's closed forms, the law on a linear quarter car, and
where the previewed road comes from."""

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from unsprung.control import preview
from unsprung.control.h2 import (
    design_for_constraints,
    h2_indices,
    preview_powers,
    preview_weights,
)
from unsprung.control.loop import assign, run_closed_loop
from unsprung.control.registry import build_controller
from unsprung.control.road_ahead import PreviewSensor, RoadAhead, chain_lengths
from unsprung.control.state import CornerState
from unsprung.linear.quarter_car import IWM

#: h2's default constraints: tyre deflection at passive's, RMS force at UNS's.
CONSTRAINED = ("wv", 1.0, 1.0, 1.0, 1e-7)


@pytest.fixture(scope="module")
def design():
    return design_for_constraints(IWM, *CONSTRAINED)


def _cost(design, tau):
    p = design.plant
    a_cl = design.closed_loop()
    j0 = preview.cost_without_preview(design.riccati, p.e)
    return j0 - preview.cost_reduction(a_cl, p.b, p.e, design.riccati, design.r_total, tau)


def _weighted(design, powers):
    return (
        design.q_c * powers["comfort"]
        + design.q_rh * powers["holding"]
        + design.r_f * powers["force"]
    )


def test_preview_powers_add_up_to_the_cost_formula(design):
    # Two independent computations of the same number: the cost from the finite-horizon
    # Gramian (J(τ) = EᵀPE − EᵀP W(τ) P E / R) and the weighted sum of the three output
    # powers from the loop's impulse response with its feedforward (stepped state and
    # costate, observability Gramian after the impulse). Both are exact up to rounding;
    # they agree to 1e-10 measured, 1e-8 allowed. A feedforward of the wrong sign or
    # kernel, or a preview window integrated over the wrong span, breaks the sum.
    for tau in (0.0, 0.01, 0.06, 0.36, 1.0):
        assert _weighted(design, preview_powers(design, tau)) == pytest.approx(
            _cost(design, tau), rel=1e-8
        )


def _noncausal_optimum(design) -> float:
    """The cost of the best law that knows the whole road, future included, by frequency:
    at each ω the force minimising |Z_w + Z_u U|² (a least-squares problem), integrated.
    Independent of the Riccati solution and of the preview formula."""
    p = design.plant
    q_c, q_rh, r_f = design.q_c, design.q_rh, design.r_f
    c_z = np.vstack([math.sqrt(q_c) * p.c_c, math.sqrt(q_rh) * p.c_rh, np.zeros_like(p.c_c)])
    d_z = np.array([math.sqrt(q_c) * p.d_c, 0.0, math.sqrt(r_f)])
    f = np.geomspace(1e-4, 1e5, 200_001)
    n = p.a.shape[0]
    density = np.empty(f.size)
    for k0 in range(0, f.size, 20_000):  # in blocks: (s I − A)⁻¹ for 20 000 frequencies
        s = 2j * np.pi * f[k0 : k0 + 20_000]
        m = s[:, None, None] * np.eye(n) - p.a
        g_w = np.linalg.solve(m, np.broadcast_to(p.e, (s.size, n))[..., None])[..., 0]
        g_u = np.linalg.solve(m, np.broadcast_to(p.b, (s.size, n))[..., None])[..., 0]
        z_w = g_w @ c_z.T
        z_u = g_u @ c_z.T + d_z
        cross = np.einsum("ki,ki->k", z_u.conj(), z_w)
        norm_u = np.einsum("ki,ki->k", z_u.conj(), z_u).real
        density[k0 : k0 + 20_000] = (np.abs(z_w) ** 2).sum(axis=1) - np.abs(cross) ** 2 / norm_u
    return 2.0 * scipy.integrate.trapezoid(density, f)  # two-sided power, f in Hz


def test_the_cost_falls_with_the_preview_to_the_noncausal_limit(design):
    taus = [0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
    costs = [_cost(design, t) for t in taus]
    assert all(b < a for a, b in zip(costs, costs[1:], strict=False))  # strictly falling
    limit = _cost(design, math.inf)
    # the loop's slowest mode (−1.5 rad/s) is gone after 10 s: a finite preview tends to it
    assert _cost(design, 10.0) == pytest.approx(limit, rel=1e-9)
    assert costs[-1] > limit
    # the limit is the non-causal optimum, from the frequency domain (a log grid 0.1 mHz –
    # 100 kHz; the tyre deflection's density falls as f⁻², so the tail is below 1e-4)
    assert limit == pytest.approx(_noncausal_optimum(design), rel=1e-3)
    assert limit < 0.6 * costs[0]  # and preview is worth something on this car


def test_zero_preview_is_the_h2_design(design):
    assert np.array_equal(design_for_constraints(IWM, *CONSTRAINED, 0.0).k, design.k)
    assert h2_indices(IWM, design, 0.0) == h2_indices(IWM, design)
    assert np.array_equal(preview_weights(design, 1e-3, 0), [0.0])


def test_the_constrained_preview_design_holds_its_constraints():
    # with 60 ms of preview the re-tuned design has tyre deflection at passive's and RMS force
    # at UNS's (the Brent solves' tolerances are 1e-6 in log10 of the weights), and comfort
    # well below h2's (0.77 of passive's power; 0.53 measured here)
    tau = 0.06
    d = design_for_constraints(IWM, *CONSTRAINED, tau)
    index = h2_indices(IWM, d, tau)
    assert index["holding"] == pytest.approx(1.0, rel=1e-4)
    assert index["force_rms"] == pytest.approx(1.0, rel=1e-4)
    assert (
        index["comfort"]
        < 0.8 * h2_indices(IWM, design_for_constraints(IWM, *CONSTRAINED))["comfort"]
    )


def test_chain_weights_are_the_continuous_feedforward(design):
    # u_ff = −R⁻¹ ∫₀^τ h(σ) ż_r(t+σ) dσ, h(σ) = Bᵀ e^(A_cᵀσ) P E, by quadrature, against the
    # chain's Σ w_j z_r(t + jΔ) for a road of two tones (2 and 9 Hz). With the velocity
    # constant over each period the chain is second-order accurate in Δ: at 1 ms the error
    # is below 1e-3 of the force; the chain's direction reversed, its Δ or sign wrong, is off
    # by its size.
    p = design.plant
    a_cl = design.closed_loop()
    pe = design.riccati @ p.e
    tau, dt = 0.12, 1e-3

    def z_r(t):
        return 0.01 * np.sin(2 * np.pi * 2 * t + 0.3) + 0.003 * np.sin(2 * np.pi * 9 * t)

    def z_r_dot(t):
        return 0.01 * 2 * np.pi * 2 * np.cos(
            2 * np.pi * 2 * t + 0.3
        ) + 0.003 * 2 * np.pi * 9 * np.cos(2 * np.pi * 9 * t)

    def integrand(sigma):
        return p.b @ scipy.linalg.expm(a_cl.T * sigma) @ pe * z_r_dot(sigma)

    exact = -scipy.integrate.quad(integrand, 0.0, tau, limit=400)[0] / design.r_total
    n = round(tau / dt)
    weights = preview_weights(design, dt, n)
    chain = z_r(np.arange(n + 1) * dt)
    assert weights @ chain == pytest.approx(exact, rel=1e-3)
    assert abs(weights.sum()) < 1e-9 * np.abs(weights).sum()  # blind to a height offset


# --- the law on a linear quarter car -----------------------------------------------------


class _Track:
    """A road of white velocity along x (the preview's design road), piecewise linear on
    knots v·dt apart, one per corner."""

    def __init__(self, n_car, speed, dt, length_s, seed):
        rng = np.random.default_rng(seed)
        n = round(length_s / dt) + 2000
        self.dx = speed * dt
        self.velocity = rng.standard_normal((n_car, 4, n)) / math.sqrt(dt)  # unit intensity
        self.z = np.concatenate(
            [np.zeros((n_car, 4, 1)), np.cumsum(self.velocity * dt, axis=-1)], axis=-1
        )

    def heights(self, x):
        u = x / self.dx
        i = np.clip(np.floor(u).astype(int), 0, self.z.shape[-1] - 2)
        f = u - i
        lo = np.take_along_axis(self.z, i[..., None], -1)[..., 0]
        hi = np.take_along_axis(self.z, i[..., None] + 1, -1)[..., 0]
        return lo + f * (hi - lo)


class _LinearPlant:
    """The quarter car of the H2 design (LQR coordinates) on every corner of ``n_car`` cars,
    its force and the road velocity held over each step (exact zero-order hold), and the
    plant interface the closed loop and a preview law read."""

    n_corner = 4
    control_hold = 1

    def __init__(self, n_car, speed, dt, track):
        from unsprung.control.lqr import lqr_matrices

        a, b, e, self.c_acc, self.d_acc = lqr_matrices(IWM)
        self.n_sim, self.dt_control, self.track = n_car, dt, track
        block = np.zeros((6, 6))
        block[:4, :4], block[:4, 4], block[:4, 5] = a * dt, b * dt, e * dt
        f = scipy.linalg.expm(block)
        self.phi, self.gam_f, self.gam_w = f[:4, :4], f[:4, 4], f[:4, 5]
        self.x = np.zeros((n_car, 4, 4))
        self.force = np.zeros((n_car, 4))
        self.state = CornerState.zeros(n_car, 4)
        self.mode = np.zeros((n_car, 4), dtype=np.int8)
        self.f_est = np.full((n_car, 4), np.nan)
        self.target_speed = np.full(n_car, speed)
        self.wheelbase_m = 2.6
        self.k = 0
        self.acc = []

    def road_view(self, rows):
        return self

    def wheel_x(self):
        return np.full((self.n_sim, 4), self.k * self.track.dx)

    def heights(self, x):
        return self.track.heights(x)

    def sense(self):
        s, x = self.state, self.x
        s.stroke[...], s.zs_dot[...], s.tyre_defl[...], s.zu_dot[...] = np.moveaxis(x, -1, 0)
        s.zs_ddot[...] = x @ self.c_acc + self.d_acc * self.force
        return s

    def actuate(self, f_c):
        self.force = f_c.copy()

    def advance(self, k):
        self.acc.append(self.x @ self.c_acc + self.d_acc * self.force)
        w = self.track.velocity[..., k]
        self.x = (
            self.x @ self.phi.T + self.force[..., None] * self.gam_f + w[..., None] * self.gam_w
        )
        self.k = k + 1

    def controller_failed(self, rows, t, controller, exc):
        raise exc


def _comfort_power(acc, dt, skip):
    """Power of the sprung acceleration weighted by Wv (its design weighting), ZOH-discretised."""
    import scipy.signal

    from unsprung.metrics.weighting import WV

    num, den, _ = scipy.signal.cont2discrete((WV.num, WV.den), dt, method="bilinear")
    y = scipy.signal.lfilter(np.ravel(num), den, np.asarray(acc), axis=0)[skip:]
    return float(np.mean(y**2)) * dt  # per unit intensity of the road velocity


def test_the_law_on_a_linear_quarter_car_meets_its_closed_form():
    # The whole law: the delay chain of the ideal source, the per-car designs and weights and
    # the feedback, on the linear quarter car of its design, driven by the white road velocity
    # it is designed for (16 cars × 4 corners × 12 s). The comfort power with 1 m of preview
    # at 10 m/s (τ = 0.1 s) over that of h2 without must be the closed form's ratio, 0.515
    # (measured 0.517 over 40 s; over 12 s three road seeds gave 0.508–0.526: ±1.5 %). 5 %
    # allowed; a feedforward of the wrong sign gives > 1, a chain read backwards or one
    # period out is far off (the mutants of scripts/mutants.py).
    speed, dt, seconds = 10.0, 1e-3, 12.0
    n_control = round(seconds / dt)
    skip = round(2.0 / dt)
    powers = {}
    for preview_m in (0.0, 1.0):
        track = _Track(16, speed, dt, seconds, seed=3)
        plant = _LinearPlant(16, speed, dt, track)
        law = build_controller("h2-preview", [IWM] * 4, source="ideal", preview_m=preview_m)
        run_closed_loop(plant, assign([law], 16), n_control)
        powers[preview_m] = _comfort_power(plant.acc, dt, skip)
    tau = 1.0 / speed
    d0 = design_for_constraints(IWM, *CONSTRAINED)
    d1 = design_for_constraints(IWM, *CONSTRAINED, tau)
    expected = h2_indices(IWM, d1, tau)["comfort"] / h2_indices(IWM, d0)["comfort"]
    assert powers[1.0] / powers[0.0] == pytest.approx(expected, rel=0.05)
    assert expected < 0.55


class _SineTrack(_Track):
    """A road of one wave along x, sampled on the same knots."""

    def __init__(self, n_car, speed, dt, length_s, wavelength_m, amplitude_m):
        n = round(length_s / dt) + 2000
        self.dx = speed * dt
        x = np.arange(n + 1) * self.dx
        self.z = np.broadcast_to(
            amplitude_m * np.sin(2 * np.pi * x / wavelength_m), (n_car, 4, n + 1)
        )
        self.velocity = np.diff(self.z, axis=-1) / dt


def test_sh_preview_cancels_a_road_its_wheels_follow():
    # A 1 Hz wave (10 m at 10 m/s): the wheel follows the road and the passive suspension
    # passes c_s ż_r + k_s z_r to the body; sh-preview's feedforward cancels that (its
    # high-pass at 0.5 Hz and 3 Hz low-pass, with the 50 ms lead, leave ~25 %), skyhook alone
    # does not: the body's acceleration is below half of skyhook's. The feedforward's sign
    # reversed doubles what reaches the body.
    speed, dt, seconds = 10.0, 1e-3, 8.0
    rms = {}
    for name in ("sh", "sh-preview"):
        track = _SineTrack(1, speed, dt, seconds, 10.0, 0.02)
        plant = _LinearPlant(1, speed, dt, track)
        params = {"source": "ideal"} if name == "sh-preview" else {}
        law = build_controller(name, [IWM] * 4, **params)
        run_closed_loop(plant, assign([law], 1), round(seconds / dt))
        rms[name] = float(np.sqrt(np.mean(np.asarray(plant.acc)[4000:] ** 2)))
    assert rms["sh-preview"] < 0.5 * rms["sh"]


def test_zero_preview_law_is_h2_force_for_force():
    rng = np.random.default_rng(1)
    state = CornerState(*(rng.normal(0, 0.05, (3, 4)) for _ in range(7)))
    track = _Track(3, 10.0, 1e-3, 1.0, seed=0)
    forces = {}
    for name, params in (("h2", {}), ("h2-preview", {"preview_m": 0.0, "source": "ideal"})):
        law = build_controller(name, [IWM] * 4, **params)
        law.reset(3, 1e-3)
        if name == "h2-preview":
            law.attach_road(_LinearPlant(3, 10.0, 1e-3, track))
        forces[name] = [law(state).copy() for _ in range(3)]
    assert np.array_equal(np.array(forces["h2"]), np.array(forces["h2-preview"]))


# --- where the road comes from -------------------------------------------------------------


class _View:
    """Cars driving along x over a known road (one per side), at ``drift`` × their target
    speed."""

    def __init__(self, speed, dt, wheelbase=2.6, drift=1.0):
        self.target_speed = np.asarray(speed, float)
        self.actual = drift * self.target_speed
        self.wheelbase_m, self.dt, self.k = wheelbase, dt, 0
        self.offset = np.array([wheelbase, wheelbase, 0.0, 0.0])  # fronts ahead of rears

    def road(self, x, side):
        return 0.02 * np.sin(2 * np.pi * x / 1.5 + side) + 0.004 * np.sin(2 * np.pi * x / 0.5)

    def wheel_x(self):
        return self.k * self.dt * self.actual[:, None] + self.offset

    def heights(self, x):
        side = np.array([0.0, 1.0, 0.0, 1.0])
        return self.road(x, side)


@pytest.mark.parametrize("drift", [1.0, 1.02])
def test_ideal_and_sensor_chains_are_the_road_ahead(drift):
    # The chain assumes the target speed over its span. At that speed it is the road ahead;
    # 2 % faster, an entry of age a (pushed a periods ago, at the wheel then plus the span
    # and the latency at the target speed) lies a·Δ·(v − v_target) short of where the chain
    # puts it — which is where the latency costs: ignored, the sensor's entries would be
    # 50 periods younger (1e-3 m off on this road).
    dt, speed = 1e-3, np.array([10.0, 16.0])
    lengths = chain_lengths("ideal", 1.0, speed, dt)
    side = np.array([0.0, 1.0, 0.0, 1.0])[:, None]
    for source, sensor, tol in (
        ("ideal", None, 1e-12),  # the true road, exactly
        # no noise, a 1 mm cell: interpolation only (error ≤ h'' dx² / 8 ≈ 1.2e-7 m)
        ("sensor", PreviewSensor(noise_m=0.0, resolution_m=0.001, latency_s=0.05), 1e-6),
    ):
        view = _View(speed, dt, drift=drift)
        road = RoadAhead(source, view, lengths, dt, sensor)
        lag = 50 if source == "sensor" else 0
        j = np.arange(road.n_max + 1)
        for k in range(300):
            view.k = k
            chain = road(None)
            if k < 200:  # the ring's start assumed the target speed
                continue
            span = (lengths[..., None] + lag) * (speed[:, None, None] * dt)
            age = lengths[..., None] + lag - j
            x = view.wheel_x()[..., None] + span - age * (view.actual[:, None, None] * dt)
            used = j <= lengths[..., None]
            error = np.where(used, chain - view.road(x, side), 0.0)
            assert np.abs(error).max() < tol, (source, k)


def test_sensor_errors_are_per_cell_and_shared_by_a_side():
    dt, speed = 1e-3, np.array([10.0])
    view = _View(speed, dt)
    lengths = chain_lengths("sensor", 1.0, speed, dt)
    sensor = PreviewSensor(noise_m=0.003, resolution_m=0.05, latency_s=0.0)
    road = RoadAhead("sensor", view, lengths, dt, sensor)
    errors = []
    for k in range(2000):
        view.k = k
        chain = road(None)
        x = view.wheel_x()[..., None] + np.arange(road.n_max + 1) * speed[0] * dt
        errors.append(chain[..., -1] - view.road(x[..., -1], np.array([0.0, 1.0, 0.0, 1.0])))
    errors = np.array(errors)[:, 0]
    # a left wheel's error is its side's: fl and rl read the same cells (at 2.6 m apart, the
    # same error 260 steps later); left and right are independent
    assert np.allclose(errors[260:, 2], errors[:-260, 0], atol=1e-12)
    assert abs(np.corrcoef(errors[:, 0], errors[:, 1])[0, 1]) < 0.2
    # linear interpolation between cells of σ: the mean square is σ² (1 − 2f + 2f²) averaged
    # over f, 2σ²/3
    assert np.sqrt(np.mean(errors**2)) == pytest.approx(0.003 * math.sqrt(2 / 3), rel=0.15)


def test_wheelbase_chain_is_the_front_corners_road_a_wheelbase_later():
    # A hub that follows the road exactly (ż_u = ż_r, tyre deflection 0): the rear corners'
    # chain is the road the fronts met, which is the rears' own road ahead. The hub height
    # estimate is high-passed at 0.1 Hz: on the road's 1.5 m wave at 10 m/s (6.7 Hz) a
    # 0.015 rad phase lead, an error of 3e-4 m, so ≤ 6e-4 m between two points of the chain;
    # the 0.5 m wave's is 10 × smaller. A chain one period out would be off by the road's
    # slope × 1 cm, 1.3e-3 m. The front corners have no preview.
    # The car drives 2 % faster than its target: the delay comes from the wheels' positions
    # (a delay from the target speed would read the fronts' road 5 cm off, 5e-3 m here).
    # The hub moves on its tyre besides (a 12 Hz, 3 mm deflection the sensed tyre deflection
    # gives back): the road is hub height less deflection (plus would be 6 mm off).
    dt, speed = 1e-3, np.array([10.0])
    view = _View(speed, dt, drift=1.02)
    lengths = chain_lengths("wheelbase", 1.0, speed, dt)
    assert lengths[0].tolist() == [0, 0, 100, 100]
    road = RoadAhead("wheelbase", view, lengths, dt)
    state = CornerState.zeros(1, 4)
    side = np.array([0.0, 1.0, 0.0, 1.0])
    worst = 0.0
    for k in range(6000):
        view.k = k
        x = view.wheel_x()
        t = k * dt
        # ż_u = ż_r + ḋ at each wheel (central difference of the road along x), d the
        # tyre's deflection (z_u − z_r)
        slope = (view.road(x + 1e-6, side) - view.road(x - 1e-6, side)) / 2e-6
        deflection = 0.003 * np.sin(2 * np.pi * 12.0 * t)
        rate = 0.003 * 2 * np.pi * 12.0 * np.cos(2 * np.pi * 12.0 * t)
        state.zu_dot[...] = slope * view.actual[0] + rate
        state.tyre_defl[...] = deflection
        chain = road(state)
        if k > 5000:  # the estimate's start (it knows no height) decayed: e^(−2π·0.1·5)
            truth = view.road(x[:, 2:, None] + np.arange(101) * 10.0 * dt, side[2:, None])
            # against the road under the wheel now: the estimate's offset, which the law is
            # blind to, decays over 1.6 s
            ahead = chain[:, 2:, :101] - chain[:, 2:, :1]
            worst = max(worst, np.abs(ahead - (truth - truth[..., :1])).max())
    assert worst < 8e-4
    with pytest.raises(ValueError, match="at most the wheelbase"):
        RoadAhead("wheelbase", view, chain_lengths("wheelbase", 3.0, speed, dt), dt)


def test_a_block_of_cars_at_two_speeds_is_each_car_alone():
    # h2-preview designs each car's corners for its own preview time and reads its own
    # chain: two cars at 10 and 16 m/s in one block get, car by car, the forces each gets
    # alone; with wheelbase preview their front corners are h2's (no preview there).
    dt = 1e-3
    rng = np.random.default_rng(5)
    states = [CornerState(*(rng.normal(0, 0.05, (2, 4)) for _ in range(7))) for _ in range(40)]

    def forces(name, speeds, rows, **params):
        law = build_controller(name, [IWM, IWM, IWM.with_(m_u=80.0), IWM.with_(m_u=80.0)], **params)
        law.reset(len(rows), dt)
        if name == "h2-preview":
            law.attach_road(_View(np.array(speeds), dt))
        return np.array([law(CornerState(*(getattr(s, f)[rows] for f in SIGNALS))).copy()
                         for s in states])  # fmt: skip

    from unsprung.control.state import SIGNALS

    params = {"source": "wheelbase", "preview_m": 1.0}
    both = forces("h2-preview", [10.0, 16.0], [0, 1], **params)
    for i, v in enumerate((10.0, 16.0)):
        np.testing.assert_allclose(both[:, i], forces("h2-preview", [v], [i], **params)[:, 0],
                                   rtol=1e-12, atol=1e-9)  # fmt: skip
    h2 = forces("h2", [10.0, 16.0], [0, 1])
    np.testing.assert_allclose(both[..., :2], h2[..., :2], rtol=1e-12, atol=1e-9)
    assert np.abs(both[..., 2:] - h2[..., 2:]).max() > 1.0  # the rears are not h2's


def test_a_sensor_cannot_read_past_its_range():
    view = _View(np.array([16.7]), 1e-3)
    lengths = chain_lengths("sensor", 15.0, view.target_speed, 1e-3)
    with pytest.raises(ValueError, match="past its range of 15 m"):
        RoadAhead("sensor", view, lengths, 1e-3, PreviewSensor())


def test_a_preview_law_on_a_plant_without_a_road_is_one_clear_error():
    from unsprung.quarter.inputs import chirp
    from unsprung.quarter.rig import simulate_quarter_car

    with pytest.raises(ValueError, match="reads the road ahead"):
        simulate_quarter_car(["h2-preview"], chirp(1e-3, 1.0, 2.0, 0.5))


# --- on the full car ----------------------------------------------------------------------


def test_preview_on_the_full_car_buys_comfort_at_the_same_road_holding():
    # 40 m of the parallel corrugations at 60 km/h (its whole road: h2 0.57 → ideal preview
    # 1.38 / 2.42 of VDV_v, wheelbase 2.17 / 2.42). The wiring is what fails here: a road
    # view read at the wrong wheel or sign, a chain the plant does not feed, would leave the
    # preview laws no better than h2 (or worse).
    from unsprung.car.simulate import simulate_batch
    from unsprung.road import load_road

    road = load_road("gerotek_parallel_corrugations").window(60.0, 40.0)
    laws = ["h2", ("h2-preview", {"source": "ideal"}), ("h2-preview", {"source": "wheelbase"})]
    h2, ideal, wheelbase = (r.kpis for r in simulate_batch(road, 60.0, laws))
    assert ideal["vdv_v"] < 0.75 * h2["vdv_v"]
    assert wheelbase["vdv_v"] < 0.97 * h2["vdv_v"]
    for run in (ideal, wheelbase):
        assert run["sigma_fz"] < 1.03 * h2["sigma_fz"]


def test_bad_preview_parameters_are_refused_when_the_law_is_built():
    # before any run (a sweep builds each law once to fail its runs with the reason)
    for params, field in (
        ({"source": "lidar"}, "source must be one of wheelbase, sensor, ideal"),
        ({"preview_m": -1.0}, "preview_m must be a number ≥ 0 m, got -1.0"),
        ({"sensor_resolution_m": 0.0}, "resolution_m must be a finite number > 0"),
        ({"sensor_noise_m": float("nan")}, "sensor_noise_m must be a number ≥ 0"),
    ):
        with pytest.raises(ValueError, match=field):
            build_controller("h2-preview", [IWM] * 4, **params)
    with pytest.raises(ValueError, match="lead_s must be a number ≥ 0 s"):
        build_controller("sh-preview", [IWM] * 4, lead_s=-0.1)
