"""Absorbed power (Lee & Pradko) and ISO 2631-5:2004's shock dose, against the published
coefficients, closed forms and a transcription of the standard's equations made here."""

import math

import numpy as np
import pytest

from unsprung.errors import InputError
from unsprung.metrics.absorbed_power import ABSORBED_POWER_VERTICAL, absorbed_power_vertical
from unsprung.metrics.iso2631_5 import (
    acceleration_dose,
    horizontal_coefficients,
    horizontal_response,
    r_factor,
    response_peaks,
    shock_dose,
    to_model_rate,
    vertical_response,
)


def _h_absorbed(f_hz):
    """Lee & Pradko's vertical filter, written out: 14.5 s (s + 44) / ((s + 63)(s² + 24 s +
    750)), s = j 2π f."""
    s = 2j * math.pi * f_hz
    return 14.5 * s * (s + 44) / ((s + 63) * (s * s + 24 * s + 750))


def test_absorbed_power_filter_is_the_one_chrono_discretises():
    # Chrono's ChAbsorbed_Power_Vertical::Config gives its digital filter in closed form
    # for a step T (written out below); it is the bilinear transform of our H(s). Exact but
    # for rounding: 1e-9 relative.
    from scipy.signal import bilinear

    t = 1e-3
    b = [29 * t * (22 * t + 1), 29 * t * (22 * t - 1), -29 * t * (22 * t + 1),
         -29 * t * (22 * t - 1)]  # fmt: skip
    p, q = 375 * t * t + 24 * t + 2, 375 * t * t - 24 * t + 2
    a = [(63 * t + 2) * p, (63 * t - 2) * p + (63 * t + 2) * (750 * t * t - 4),
         (63 * t + 2) * q + (63 * t - 2) * (750 * t * t - 4), (63 * t - 2) * q]  # fmt: skip
    b_ours, a_ours = bilinear(ABSORBED_POWER_VERTICAL.num, ABSORBED_POWER_VERTICAL.den, 1 / t)
    np.testing.assert_allclose(b_ours, np.array(b) / a[0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(a_ours, np.array(a) / a[0], rtol=1e-9)


@pytest.mark.parametrize("f_hz", [1.0, 4.0, 10.0])
def test_absorbed_power_of_a_sine_is_its_closed_form(f_hz):
    # A sine of amplitude 1 m/s² = 1/0.3048 ft/s² absorbs |H|² (1/0.3048)² / 2 W. 0.5 %:
    # over 60 s the filter's start from rest (slowest pole −12 rad/s) costs 0.24 % at most;
    # a metre-based (not feet) input would be off by 0.3048² = −91 %, a missing square
    # of H by tens of per cent.
    fs = 1000.0
    t = np.arange(int(60 * fs)) / fs
    expected = abs(_h_absorbed(f_hz)) ** 2 / 0.3048**2 / 2
    got = absorbed_power_vertical(np.sin(2 * math.pi * f_hz * t), fs)
    assert got == pytest.approx(expected, rel=5e-3)


def test_absorbed_power_of_the_scored_rows_has_the_filter_run_in():
    # 4 Hz for 40 s, the last 20 s scored, ten times as strong for the first 10 s: the
    # filter has run in for 10 s at the sine's own amplitude before them (slowest pole
    # −12 rad/s: e^-120), so the mean is the steady sine's to 1e-6 (the 0.5 % of the
    # whole-record test above was the start from rest); a mean that took in the run-in
    # would be tens of times too large
    fs = 1000.0
    t = np.arange(int(40 * fs)) / fs
    a = np.sin(2 * math.pi * 4.0 * t)
    a[: int(10 * fs)] *= 10.0
    expected = abs(_h_absorbed(4.0)) ** 2 / 0.3048**2 / 2
    got = absorbed_power_vertical(a, fs, scored=slice(int(20 * fs), None))
    assert got == pytest.approx(expected, rel=1e-6)


def test_absorbed_power_peaks_at_the_bodys_vertical_resonance():
    # Lee & Pradko: the seated body absorbs most between 4 and 5 Hz
    f = np.linspace(0.5, 30.0, 600)
    peak = f[np.argmax(ABSORBED_POWER_VERTICAL.magnitude(f))]
    assert 4.0 < peak < 5.0


def test_horizontal_model_is_the_standards_at_160_hz():
    # ISO 2631-5:2004's digital SDOF for x and y at 160 Hz, as printed (six digits; Chrono's
    # ChISO2631_5_Wxy carries the same): within half a unit of the last printed digit. A
    # model at another f_n, ζ or rate, or transformed another way, is off by far more.
    b, a = horizontal_coefficients()
    np.testing.assert_allclose(b, [0.0192752, 0.00433451, -0.0167763], atol=5e-8)
    np.testing.assert_allclose(a, [1.0, -1.957115, 0.963949], atol=5e-7)


@pytest.mark.parametrize("f_hz", [0.5, 1.5, 3.0])
def test_horizontal_response_to_a_sine_is_the_sdofs(f_hz):
    # |(2ζω_n jω + ω_n²)/(ω_n² − ω² + 2ζω_n jω)|, f_n = 2.125 Hz, ζ = 0.22: the discrete
    # filter at 160 Hz is within 0.12 % of it up to 3 Hz (the hold's droop), 0.3 % is kept
    wn, z, w = 2 * math.pi * 2.125, 0.22, 2 * math.pi * f_hz
    expected = abs((2 * z * wn * 1j * w + wn**2) / (wn**2 - w**2 + 2j * z * wn * w))
    t = np.arange(int(40 * 160)) / 160.0
    y = horizontal_response(np.sin(w * t))[t > 20]
    basis = np.column_stack([np.sin(w * t[t > 20]), np.cos(w * t[t > 20])])
    amplitude = np.hypot(*np.linalg.lstsq(basis, y, rcond=None)[0])
    assert amplitude == pytest.approx(expected, rel=3e-3)


def test_peaks_between_zero_crossings_and_their_dose():
    # half-sine pulses up of 1, 3, 2 and down of 0.5, 4 (five samples each, the middle one
    # the peak): the compressive peaks are the three up, both signs' are all five
    pulse = np.sin(np.linspace(0, math.pi, 7))[1:-1]
    r = np.concatenate([1 * pulse, -0.5 * pulse, 3 * pulse, -4 * pulse, 2 * pulse])
    np.testing.assert_allclose(response_peaks(r, compression_only=True), [1, 3, 2])
    np.testing.assert_allclose(response_peaks(r, compression_only=False), [1, 0.5, 3, 4, 2])
    assert acceleration_dose([1, 3, 2]) == pytest.approx((1 + 3**6 + 2**6) ** (1 / 6))
    assert acceleration_dose([]) == 0.0


def test_the_horizontal_dose_is_of_the_spines_response_both_signs():
    # one fore-aft pulse backwards (−10 m/s², 100 ms): the dose is the peaks of the
    # model's response (its overshoot included), not the seat's own −10
    fs = 1000.0
    t = np.arange(int(4 * fs)) / fs
    x = np.where((t >= 1.0) & (t < 1.1), -10 * np.sin(math.pi * (t - 1.0) / 0.1), 0.0)
    d_x = shock_dose({"x": x}, fs).dose["x"]
    response = horizontal_response(to_model_rate(x, fs))
    expected = acceleration_dose(response_peaks(response, compression_only=False))
    assert d_x == pytest.approx(expected, rel=1e-12)
    # the 2.1 Hz model passes 0.66 of a 100 ms pulse (D_x 6.65): not the input's own 10
    assert abs(d_x - 10.0) > 1.0


def test_the_bands_of_s_ed():
    from unsprung.metrics.iso2631_5 import ShockDose

    assert ShockDose(1, 1, s_ed=0.4).band.startswith("low")
    assert ShockDose(1, 1, s_ed=0.6).band.startswith("moderate")
    assert ShockDose(1, 1, s_ed=0.9).band.startswith("high")
    assert ShockDose(1, 1).band == "not evaluated"  # no dose (NaN) is no verdict


def test_r_factor_by_hand():
    # one year at age 21 (b = 20, i = 1): S_u1 = 6.75 − 0.066 × 21 = 5.364 MPa, c = 0.25:
    # R = 0.5 × 240^⅙ / 5.114 = 0.5 × 2.49288 / 5.114 = 0.243731
    assert r_factor(0.5, 20, 240, 1) == pytest.approx(0.5 * 240 ** (1 / 6) / 5.114, rel=1e-12)
    # two years sum their sixth powers: the second with S_u2 = 5.298
    two = (0.5 * 240 ** (1 / 6)) * (5.114**-6 + 5.048**-6) ** (1 / 6)
    assert r_factor(0.5, 20, 240, 2) == pytest.approx(two, rel=1e-12)


def test_resampling_to_the_models_rate_keeps_the_band():
    # 1 kHz → 160 Hz: a 10 Hz sine keeps its amplitude (within 0.5 %: the polyphase filter's
    # ripple), the record its duration
    fs = 1000.0
    t = np.arange(int(10 * fs)) / fs
    out = to_model_rate(np.sin(2 * math.pi * 10 * t), fs)
    assert out.size == 1600
    assert np.max(np.abs(out[160:-160])) == pytest.approx(1.0, rel=5e-3)


def test_bad_shock_inputs_are_one_error():
    with pytest.raises(InputError, match="below the model's 160 Hz"):
        shock_dose({"z": np.zeros(100)}, 100.0)
    with pytest.raises(InputError, match="unknown axis 'roll'"):
        shock_dose({"roll": np.zeros(100)}, 1000.0)
    with pytest.raises(InputError, match="same number of samples"):
        shock_dose({"x": np.zeros(100), "z": np.zeros(99)}, 1000.0)
    with pytest.raises(InputError, match="not a positive duration"):
        shock_dose({"z": np.zeros(100)}, 1000.0, daily_s=0.0)
    with pytest.raises(InputError, match="mean is 9.81 m/s²: remove gravity"):
        shock_dose({"z": np.full(1000, 9.81)}, 1000.0)


def test_metrics_does_not_score_shocks_with_gravity_in_the_record(tmp_path, capsys):
    import json

    from unsprung.cli import main

    fs = 500.0
    t = np.arange(int(20 * fs)) / fs
    az = 9.81 + np.sin(2 * math.pi * 4 * t)  # an accelerometer's raw vertical reading
    path = tmp_path / "seat.csv"
    path.write_text("t,az\n" + "".join(f"{a:.6f},{b:.6f}\n" for a, b in zip(t, az, strict=True)))
    assert main(["metrics", str(path), "--axes", "z=az", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["iso2631_5"].startswith("not evaluated: the z column's mean says gravity")
    assert "sed_8h_mpa" not in out and out["absorbed_power_w"] > 0  # the weighting's fine
    assert main(["metrics", str(path), "--axes", "z=az"]) == 0
    assert "ISO 2631-5: not evaluated" in capsys.readouterr().out


def _iso8041_shock_signal():
    """ISO 8041's test signal for the ISO 2631-5 weightings, at 160 Hz for 2 s (m/s²): a
    ramp to 2 in 50 ms, held to 0.2 s, down to −2 at 0.4 s, held to 0.5 s, back to 0 at
    0.55 s, then rest."""
    t = np.arange(321) / 160.0
    return np.select(
        [t <= 0.05, t <= 0.2, t <= 0.4, t <= 0.5, t <= 0.55],
        [40 * t, 2.0, 6 - 20 * t, -2.0, 40 * t - 22],
        0.0,
    )


def test_both_spine_models_meet_iso_8041s_test_signal():
    # ISO 8041's expected values for its shock signal (as Project Chrono's unit test
    # utest_CH_ISO2631 carries them, with ISO 8041's limits of ±10 %): the response's
    # maximum, its minimum and its largest value after 0.5 s. The horizontal model meets
    # them to their printed digits (0.1 % kept). The network comes within 0.6 %, 1.5 % and
    # 1.6 % (2 % kept; the standard's reference computation is not published to more
    # digits): a delay off by one sample, the input read in g or a weight mistyped in its
    # first two digits is off by more.
    u = _iso8041_shock_signal()
    for response, expected, rel in (
        (horizontal_response(u), (3.025, -4.048, 2.065), 1e-3),
        (vertical_response(u), (1.661, -1.512, 0.308), 2e-2),
    ):
        got = (response.max(), response.min(), response[80:].max())
        assert got == pytest.approx(expected, rel=rel)


#: ISO 2631-5:2004's network, w_kj (k = 1…13 rows, j = 1…7) and W_1…W_8, transcribed here
#: again for the check below (Chrono's ChISO2631_5_Wz carries the same table).
STANDARD_W = [
    [0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145],
    [-0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497],
    [-0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001],
    [0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.01280],
    [0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468],
    [0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797],
    [0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529],
    [0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341],
    [-0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135],
    [-0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451],
    [-0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306],
    [-0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216],
    [-0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300],
]


STANDARD_W_OUT = [57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446,
                  21.51959]  # fmt: skip


def _standards_network(a_z):
    """The standard's equations as printed, 1-based: x_j(t) = tanh(Σ_{k=1..4} w_kj a_lz(t−k)
    + Σ_{k=5..12} w_kj a_z(t−k+4) + w_13j), a_lz(t) = Σ_j W_j x_j(t) + W_8, the record
    preceded by zeros."""
    w = lambda k, j: STANDARD_W[k - 1][j - 1]  # noqa: E731
    a = {t: 0.0 for t in range(-8, 1)}
    a.update({t + 1: v for t, v in enumerate(a_z)})
    out = {t: 0.0 for t in range(-8, 1)}
    for t in range(1, len(a_z) + 1):
        x = [math.tanh(sum(w(k, j) * out[t - k] for k in range(1, 5))
                       + sum(w(k, j) * a[t - k + 4] for k in range(5, 13)) + w(13, j))
             for j in range(1, 8)]  # fmt: skip
        out[t] = sum(STANDARD_W_OUT[j] * x[j] for j in range(7)) + STANDARD_W_OUT[7]
    return np.array([out[t] for t in range(1, len(a_z) + 1)])


def test_the_spines_vertical_model_is_the_standards_network():
    # a rough record with shocks of up to 40 m/s² (where tanh bends): every sample as the
    # standard's equations give it, to rounding. A weight, a delay or a bias wrong by one
    # entry moves the response by far more than 1e-9.
    rng = np.random.default_rng(5)
    a_z = rng.normal(0.0, 3.0, 480)
    a_z[100:110] += 40 * np.sin(np.linspace(0, math.pi, 10))
    np.testing.assert_allclose(vertical_response(a_z), _standards_network(a_z), atol=1e-9)


def test_the_network_answers_upward_shocks_more_than_downward():
    # the model's nonlinearity (ISO 2631-5's reason for a network): a 5 Hz sine of 10 m/s²
    # gives a compressive peak half again the input, a tensile one under it
    t = np.arange(int(10 * 160)) / 160.0
    y = vertical_response(10 * np.sin(2 * math.pi * 5 * t))[t > 5]
    assert y.max() > 1.3 * 10 and -y.min() < 10


def test_the_vertical_dose_counts_compression_only():
    # ten half-sine pulses of 20 m/s², 50 ms, one a second: upward (the seat pushing the
    # occupant up) they compress the spine; downward (the seat dropping away) the
    # network's only compressive peaks are its small rebounds, under a quarter of the
    # upward dose — counting the tensile peaks as well would make it about 0.7 of it
    fs = 1000.0
    t = np.arange(int(10 * fs)) / fs
    phase = (t % 1.0) - 0.2
    pulse = np.where((phase >= 0) & (phase < 0.05), np.sin(math.pi * phase / 0.05), 0.0)
    up = shock_dose({"z": 20 * pulse}, fs).dose["z"]
    down = shock_dose({"z": -20 * pulse}, fs).dose["z"]
    assert up > 20 and down < 0.25 * up
    # and the dose is of the network's peaks, not the seat's own (which would give 29.4)
    spine = vertical_response(to_model_rate(20 * pulse, fs))
    assert up == pytest.approx(acceleration_dose(response_peaks(spine, True)), rel=1e-12)


def test_the_daily_dose_and_s_ed():
    # S_ed = (Σ (m_k D_k (t_d/t_m)^⅙)⁶)^⅙, m = 0.015, 0.035, 0.032 MPa/(m/s²) (§5.4): from
    # the record's own doses, and a day twice as long raises it by 2^⅙
    rng = np.random.default_rng(1)
    signals = {a: rng.normal(0.0, s, 20000) for a, s in (("x", 1.0), ("y", 0.5), ("z", 3.0))}
    d = shock_dose(signals, 1000.0, daily_s=3600.0)
    assert d.duration_s == pytest.approx(20.0) and min(d.dose.values()) > 0
    scale = (3600.0 / 20.0) ** (1 / 6)
    expected = sum((m * d.dose[a] * scale) ** 6
                   for a, m in (("x", 0.015), ("y", 0.035), ("z", 0.032))) ** (1 / 6)  # fmt: skip
    assert d.s_ed == pytest.approx(expected, rel=1e-12)
    longer = shock_dose(signals, 1000.0, daily_s=7200.0)
    assert longer.s_ed == pytest.approx(d.s_ed * 2 ** (1 / 6), rel=1e-12)


def test_a_simulated_seat_is_scored_whatever_its_mean():
    # about rest by construction (its reading at rest taken off): a mean of 9.81 is the
    # ride's own, scored, not refused as gravity left in
    assert shock_dose({"z": np.full(1000, 9.81)}, 1000.0, about_rest=True).dose["z"] > 0
