"""Ride metrics against closed forms and their algebraic properties."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from unsprung.metrics.kpi import (
    a_peak,
    aw,
    control_effort,
    crest_factor,
    msdv,
    performance_index,
    ride_comfort,
    sigma_fz,
    vdv,
)
from unsprung.metrics.weighting import WF, WK, WMS, WV, apply_weighting


def _settled_weighted_sine(weighting, amp, f_hz, fs_hz, periods):
    """Weighted sine and the slice of whole periods after the start-up transient.

    The filter starts at rest, so the first seconds carry its transient. The sine is run for
    the filter's settling time (pole envelope down to 1e-6) first and only the last
    ``periods`` whole periods are scored.
    """
    n_tail = int(round(periods * fs_hz / f_hz))
    n_settle = int(np.ceil(weighting.settling_time(1e-6) * fs_hz))
    t = np.arange(n_settle + n_tail) / fs_hz
    y = apply_weighting(amp * np.sin(2 * np.pi * f_hz * t), fs_hz, weighting)
    return y[-n_tail:], n_tail / fs_hz


@pytest.mark.parametrize("f_hz", [1.0, 5.0, 8.0, 16.0])
def test_vdv_of_weighted_sine(f_hz):
    amp, fs = 1.3, 1000.0
    y, T = _settled_weighted_sine(WV, amp, f_hz, fs, periods=40)
    expected = amp * WV.magnitude(f_hz) * (3 * T / 8) ** 0.25  # ∫ sin⁴ over whole periods = 3T/8
    # the tail still carries the 1e-6 transient residue; the sum over whole periods of a
    # sampled sin⁴ is exact for > 4 samples per period, so 1e-4 is generous
    assert vdv(y, fs) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("f_hz", [0.1, 0.2, 0.5])
def test_msdv_of_weighted_sine(f_hz):
    amp, fs = 0.7, 100.0
    y, T = _settled_weighted_sine(WMS, amp, f_hz, fs, periods=10)
    expected = amp * WMS.magnitude(f_hz) * (T / 2) ** 0.5
    assert msdv(y, fs) == pytest.approx(expected, rel=1e-4)


def test_aw_crest_and_peak_of_sine():
    fs, f = 1000.0, 5.0  # 200 samples a period: the crest falls on a sample
    t = np.arange(4000) / fs  # 20 whole periods
    x = 2.0 * np.sin(2 * np.pi * f * t)
    assert aw(x) == pytest.approx(2.0 / np.sqrt(2), rel=1e-12)
    assert crest_factor(x) == pytest.approx(np.sqrt(2), rel=1e-6)
    assert a_peak(-x) == pytest.approx(2.0, rel=1e-6)


def test_sigma_fz_hand_computed():
    # wheel 0: load alternates 4000 / 6000 around 5000 → |ΔF/F0| = 0.2 at every sample
    # wheel 1: constant at 5000 except one of four samples at 5500 → sqrt(0.1²/4) = 0.05
    f_z = np.array([[4000.0, 5000.0], [6000.0, 5000.0], [4000.0, 5500.0], [6000.0, 5000.0]])
    result = sigma_fz(f_z, [5000.0, 5000.0])
    np.testing.assert_allclose(result.per_wheel, [0.2, 0.05])
    assert result.mean == pytest.approx(0.125)


def test_sigma_fz_rejects_nonpositive_static_load():
    with pytest.raises(ValueError, match="f_z0"):
        sigma_fz(np.ones((3, 2)), [1.0, 0.0])


def test_control_effort_hand_computed():
    f_c = np.array([[10.0, -3.0, 0.0, 1.0], [-25.0, 2.0, 0.0, 1.0], [5.0, 4.0, 0.0, -1.0]])
    result = control_effort(f_c)
    np.testing.assert_allclose(result.per_wheel, [25.0, 4.0, 0.0, 1.0])
    assert result.mean == pytest.approx(7.5)


def test_performance_index_closed_form():
    # |H|² = f on a grid, |H_nom|² = 1: J over [1, 3] is ∫f df / ∫1 df = 4 / 2 = 2, exactly
    # for the trapezoid rule on a linear integrand (band edges fall between grid points)
    f = np.linspace(0.5, 10.0, 77)
    assert performance_index(f, np.sqrt(f), np.ones_like(f), (1.0, 3.0)) == pytest.approx(2.0)
    assert performance_index(f, np.ones_like(f), np.ones_like(f), (1.0, 3.0)) == pytest.approx(1.0)


def test_performance_index_rejects_band_outside_grid():
    f = np.linspace(1.0, 10.0, 10)
    with pytest.raises(ValueError, match="cover"):
        performance_index(f, f, f, (0.5, 5.0))


finite = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False, allow_infinity=False)
signals = arrays(np.float64, st.integers(1, 400), elements=finite)
scales = st.floats(min_value=1e-3, max_value=1e3)


@settings(max_examples=60, deadline=None)
@given(signals, scales)
def test_doses_homogeneous_of_degree_one(a, k):
    fs = 200.0
    np.testing.assert_allclose(vdv(k * a, fs), k * vdv(a, fs), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(msdv(k * a, fs), k * msdv(a, fs), rtol=1e-9, atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(signals, signals)
def test_vdv_fourth_power_additive_over_concatenation(a, b):
    fs = 100.0
    lhs = vdv(np.concatenate([a, b]), fs) ** 4
    np.testing.assert_allclose(lhs, vdv(a, fs) ** 4 + vdv(b, fs) ** 4, rtol=1e-9, atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(st.floats(min_value=0.01, max_value=100.0))
def test_weighted_doses_homogeneous(k):
    rng = np.random.default_rng(3)
    a = rng.standard_normal(2000)
    base, scaled = ride_comfort(a, 500.0), ride_comfort(k * a, 500.0)
    for key in ("vdv_v", "vdv_ms", "msdv", "a_peak", "aw_v"):
        assert scaled[key] == pytest.approx(k * base[key], rel=1e-9)


def _sine(amp, f_hz, fs_hz, periods):
    t = np.arange(int(round(periods * fs_hz / f_hz))) / fs_hz
    return amp * np.sin(2 * np.pi * f_hz * t), periods / f_hz


def test_ride_comfort_doses_of_a_slow_sine_use_the_motion_sickness_weighting():
    """0.2 Hz, 100 periods (500 s) at 100 Hz: VDV_ms = A·|Wms|·(3T/8)^¼, MSDV = A·|Wms|·(T/2)^½.

    ``ride_comfort`` weights the record from rest, so the filter's start-up (Wms's slowest
    pole decays in about 10 s) is in the dose: measured 0.12 % and 0.22 % low; 1 % bounds
    it. Wv passes only 0.125 of a 0.2 Hz tone against Wms's 0.979: a dose of the wrong
    signal is 8 × too small.
    """
    amp, f, fs = 0.5, 0.2, 100.0
    x, T = _sine(amp, f, fs, 100)
    out = ride_comfort(x, fs)
    w = WMS.magnitude(f)
    assert out["vdv_ms"] == pytest.approx(amp * w * (3 * T / 8) ** 0.25, rel=0.01)
    assert out["msdv"] == pytest.approx(amp * w * (T / 2) ** 0.5, rel=0.01)


def test_ride_comfort_weights_the_whole_record_and_scores_only_its_rows():
    """A 0.2 Hz sine run in for 101¼ periods (506 s, Wms settles to 1e-6 in 32 s), then 10
    periods scored from a crest: VDV_ms, MSDV and the peak are the steady sine's closed
    forms (measured within 2e-8). Weighted from the scored rows alone, the filter would
    read the crest as a jump from zero and ring: 2.1 % and 3.2 % low. A spike in the run-in
    is not the scored record's peak."""
    amp, f, fs = 0.5, 0.2, 100.0
    n_in, n_scored = int(round(101.25 / f * fs)), int(round(10 / f * fs))
    t = np.arange(n_in + n_scored) / fs
    x = amp * np.sin(2 * np.pi * f * t)
    x[n_in // 2] = 20.0  # in the run-in, long before the scored rows
    scored, T = slice(n_in, None), n_scored / fs
    out = ride_comfort(x, fs, scored=scored)
    w = WMS.magnitude(f)
    assert out["vdv_ms"] == pytest.approx(amp * w * (3 * T / 8) ** 0.25, rel=1e-4)
    assert out["msdv"] == pytest.approx(amp * w * (T / 2) ** 0.5, rel=1e-4)
    assert out["a_peak"] == pytest.approx(amp, rel=1e-9)  # a crest falls on a sample


def test_iso_family_weights_by_the_exact_wk_and_wf():
    """Tones where the exact ISO filters and the Zuo–Nayfeh fits differ by about 10 %.

    At 50 Hz |Wk|/|Wv| = 0.896, at 0.8 Hz |Wf|/|Wms| = 0.901; the frequency-domain weighting
    is within 0.1 % of the continuous filter there, so 1 % separates the two families. The
    0.8 Hz tone fades in over 50 s (sin² envelope): a sudden start would ring Wf's 0.16 Hz
    peak, 19 × its gain at 0.8 Hz, and that transient would dominate the dose. For a slow
    envelope the weighted signal is |W|·env·sin, so MSDV² = |W|²·∫env² dt / 2 (measured
    within 0.1 %).
    """
    x, T = _sine(1.0, 50.0, 1000.0, 1000)  # 20 s
    iso = ride_comfort(x, 1000.0, weighting="iso")
    assert iso["aw_v"] == pytest.approx(WK.magnitude(50.0) / np.sqrt(2), rel=0.01)
    assert iso["vdv_v"] == pytest.approx(WK.magnitude(50.0) * (3 * T / 8) ** 0.25, rel=0.01)
    zn = ride_comfort(x, 1000.0)
    assert zn["aw_v"] == pytest.approx(WV.magnitude(50.0) / np.sqrt(2), rel=0.01)
    fs, f = 100.0, 0.8
    t = np.arange(int(200 * fs)) / fs
    env = np.where(t < 50.0, np.sin(0.5 * np.pi * t / 50.0) ** 2, 1.0)
    x = env * np.sin(2 * np.pi * f * t)
    dose = np.sqrt(np.sum(env**2) / fs / 2)
    assert ride_comfort(x, fs, weighting="iso")["msdv"] == pytest.approx(
        WF.magnitude(f) * dose, rel=0.01
    )
    assert ride_comfort(x, fs)["msdv"] == pytest.approx(WMS.magnitude(f) * dose, rel=0.01)


def test_sigma_fz_normalises_each_wheel_by_its_own_static_load():
    # eq. 2.16 by hand with unequal static loads (front 4000 N, rear 6000 N): each wheel at
    # its own static load plus ±400 N square waves gives 400/4000 and 400/6000
    f_z0 = np.array([4000.0, 6000.0])
    wave = 400.0 * np.array([1.0, -1.0] * 50)
    loads = f_z0 + wave[:, None]
    out = sigma_fz(loads, f_z0)
    np.testing.assert_allclose(out.per_wheel, [0.1, 400.0 / 6000.0], rtol=1e-12)
    assert out.mean == pytest.approx((0.1 + 400.0 / 6000.0) / 2, rel=1e-12)
    np.testing.assert_array_equal(sigma_fz(np.tile(f_z0, (10, 1)), f_z0).per_wheel, [0.0, 0.0])


def test_one_table_names_every_value_a_run_reports():
    """Every key a run's row carries has its unit and definition in metrics.quantities, and the
    per-wheel suffixes are the car's corners (so ``sigma_fz_rl`` finds its unit)."""
    from unsprung.car.vehicle import CORNERS
    from unsprung.metrics.quantities import CORNER_SUFFIXES, QUANTITIES, unit
    from unsprung.study.columns import ROW_KEYS

    assert CORNER_SUFFIXES == tuple(CORNERS)
    # counts and flags have no unit
    counts = {"stop_hits", "bottoming_hits", "seat_driver_basic_method", "seat_rear_basic_method"}
    assert all(unit(k) or k in counts for k in ROW_KEYS), [k for k in ROW_KEYS if not unit(k)]
    assert unit("sigma_fz_rl") == "–" and unit("e_c_fl") == "N" and unit("vdv_v") == "m/s^1.75"
    assert unit("sigma_fz_xx") == "" and unit("a_peak_fl") == ""  # not a per-wheel quantity
    assert unit("seat_rear_z_vdv") == "m/s^1.75" and unit("seat_driver_roll_aw") == "rad/s²"
    assert all(q.definition for q in QUANTITIES.values())
