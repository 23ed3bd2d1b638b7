"""The joint calibration's fit (unsprung.study.joint_fit) on outputs made here with known
answers: exact quadratics, a known optimum, unknowns with identical or no effect."""

import numpy as np
import pytest

from unsprung.study import joint_fit as jf


def test_unit_coordinates_span_the_range_and_a_factor_is_even_in_its_log():
    lin = jf.Unknown("m_u", 40.0, 100.0)
    assert lin.unit(40.0) == pytest.approx(-1.0) and lin.unit(100.0) == pytest.approx(1.0)
    assert lin.unit(70.0) == pytest.approx(0.0)
    factor = jf.Unknown("psd_a_scale", 0.25, 4.0, log=True)
    # 1 is the geometric middle of [0.25, 4]: a factor 4 down as far as 4 up
    assert factor.unit(1.0) == pytest.approx(0.0, abs=1e-12)
    assert factor.unit(0.5) == pytest.approx(-factor.unit(2.0))
    for u in (-1.0, -0.3, 0.0, 0.8):
        assert factor.unit(factor.value(u)) == pytest.approx(u)
        assert lin.unit(lin.value(u)) == pytest.approx(u)


def _samples(n=40, d=3, seed=1):
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (n, d))


def test_exact_quadratics_are_recovered_with_zero_leave_one_out_error():
    u = _samples()
    truth = np.array([[0.1, 0.5, -0.2, 0.0, 0.3, 0.0, 0.0], [-0.4, 0.0, 1.0, 0.7, 0.0, -0.5, 0.2]])
    y = np.hstack([np.ones((u.shape[0], 1)), u, u**2]) @ truth.T
    reach = np.array([[True, True, False], [False, True, True]])
    s = jf.fit_surrogates(u, y, reach)
    np.testing.assert_allclose(s.coef, truth, atol=1e-10)
    assert np.all(s.loo_rms < 1e-10)
    # an unknown that does not reach an output gets no coefficient, even with noise on y
    noisy = y + np.random.default_rng(2).normal(0.0, 0.05, y.shape)
    s = jf.fit_surrogates(u, noisy, reach)
    assert s.coef[0, 3] == 0.0 and s.coef[0, 6] == 0.0 and s.coef[1, 1] == 0.0
    # the leave-one-out error of noise σ is about σ (a bit more: the fit's own error)
    assert 0.04 < np.median(s.loo_rms) < 0.08


def test_missing_outputs_are_left_out_of_their_own_fit_only():
    u = _samples()
    y = np.column_stack([1.0 + u[:, 0], 2.0 - u[:, 1]])
    y[:5, 0] = np.nan
    s = jf.fit_surrogates(u, y, np.ones((2, 3), bool))
    np.testing.assert_allclose(s.coef[0, :4], [1.0, 1.0, 0.0, 0.0], atol=1e-10)
    np.testing.assert_allclose(s.coef[1, :4], [2.0, 0.0, -1.0, 0.0], atol=1e-10)


def test_too_few_samples_for_the_terms_is_an_error():
    u = _samples(n=6, d=3)
    with pytest.raises(ValueError, match="6 samples for 7 surrogate terms"):
        jf.fit_surrogates(u, u[:, :1], np.ones((1, 3), bool))


def _linear_truth(u_star, slopes):
    """Surrogates of y_k = slopes_k · (u - u*): E = 0 at u* alone (slopes span the space)."""
    coef = np.hstack([-(slopes @ u_star)[:, None], slopes, np.zeros_like(slopes)])
    return jf.Surrogates(coef, np.zeros(len(slopes)))


def test_the_fit_finds_a_known_optimum_and_a_subset_fits_its_own_outputs():
    u_star = np.array([0.35, -0.6, 0.1])
    slopes = np.array([[1.0, 0.2, 0.0], [0.0, 1.0, -0.3], [0.4, 0.0, 1.0], [1.0, 1.0, 1.0]])
    s = _linear_truth(u_star, slopes)
    fit = jf.minimise(s, np.arange(4), seed=3)
    np.testing.assert_allclose(fit.u, u_star, atol=1e-4)
    assert fit.e_predicted < 1e-4
    # two outputs that both ignore unknown 2... set the other unknowns alone: u* in 0 and 1
    other = _linear_truth(np.array([-0.2, 0.5, 0.0]), slopes[:2] * [1, 1, 0])
    both = jf.Surrogates(np.vstack([s.coef, other.coef]), np.zeros(6))
    part = jf.minimise(both, np.array([4, 5]), seed=3)
    np.testing.assert_allclose(part.u[:2], [-0.2, 0.5], atol=1e-4)


def test_a_profile_is_flat_along_an_unknown_that_reaches_nothing():
    u_star = np.array([0.3, -0.4, 0.0])
    slopes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, -1.0, 0.0]])
    s = _linear_truth(u_star, slopes)
    levels = np.linspace(-1.0, 1.0, 5)
    flat = jf.profile(s, np.arange(3), 2, levels)
    assert np.ptp(flat) < 1e-4
    # along unknown 0, E grows with the distance from 0.3: (|Δ| + 0 + |Δ|) / 3
    steep = jf.profile(s, np.arange(3), 0, levels)
    np.testing.assert_allclose(steep, 2 * np.abs(levels - 0.3) / 3, atol=2e-4)


def test_unknowns_with_parallel_effects_cannot_be_told_apart():
    slopes = np.array([[1.0, 2.0, 0.0], [0.5, 1.0, 1.0], [-1.0, -2.0, 0.3]])
    s = _linear_truth(np.zeros(3), slopes)
    pairs = jf.confusable(s, np.zeros(3), np.arange(3))
    assert [(a, b) for a, b, _ in pairs] == [(0, 1)]
    assert pairs[0][2] == pytest.approx(1.0)
    # opposite effects are as confusable (one undoes the other moved the same way)
    s = _linear_truth(np.zeros(3), slopes * [1.0, -1.0, 1.0])
    ((a, b, cos),) = jf.confusable(s, np.zeros(3), np.arange(3))
    assert (a, b) == (0, 1) and cos == pytest.approx(-1.0)
    # the quadratic term counts: at u = 0.5 a γ u² term tilts an effect
    quad = jf.Surrogates(np.array([[0.0, 1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 0.0, 0.0]]),
                         np.zeros(2))  # fmt: skip
    np.testing.assert_allclose(quad.effects(np.array([0.0, 0.5])), [[1.0, 2.0], [0.0, 1.0]])


def test_the_leave_one_out_error_is_that_of_refits_without_each_sample():
    # written out: refit the surrogate without sample i, predict sample i (the closed form
    # e_i / (1 - h_ii) must agree with it to rounding)
    u = _samples(n=25, d=2, seed=4)
    rng = np.random.default_rng(6)
    y = (0.3 * u[:, 0] - 0.2 * u[:, 1] ** 2 + rng.normal(0.0, 0.05, 25))[:, None]
    s = jf.fit_surrogates(u, y, np.ones((1, 2), bool))
    basis = np.hstack([np.ones((25, 1)), u, u**2])
    errors = []
    for i in range(25):
        keep = np.arange(25) != i
        beta, *_ = np.linalg.lstsq(basis[keep], y[keep, 0], rcond=None)
        errors.append(y[i, 0] - basis[i] @ beta)
    assert s.loo_rms[0] == pytest.approx(np.sqrt(np.mean(np.square(errors))), rel=1e-9)
