"""IRI (ASTM E1926) against the golden car's closed-form frequency response, and the ISO 8608
classes against their bounds."""

import math

import numpy as np
import pytest

from unsprung.road.iri import IRI_SPEED_MPS, iri, iso8608_class, rectified_slope

# ASTM E1926's golden car per unit sprung mass, written out here (not read from the code)
K1, K2, C, MU = 653.0, 63.3, 6.0, 0.15


def closed_form_slope(wavelength_m: float, amplitude_m: float) -> float:
    """Mean |ż_s − ż_u| / v of the golden car at 80 km/h in steady state on a sine profile,
    from its frequency response: the 2 × 2 complex system of the two masses' equations."""
    v = 80.0 / 3.6
    w = 2 * math.pi * v / wavelength_m
    s = 1j * w
    m = np.array([[s * s + C * s + K2, -(C * s + K2)],
                  [-(C * s + K2), MU * s * s + C * s + K2 + K1]])  # fmt: skip
    z_s, z_u = np.linalg.solve(m, np.array([0.0, K1]))
    relative_velocity = abs(s * (z_s - z_u)) * amplitude_m
    return (2 / math.pi) * relative_velocity / v  # the mean of |sin| is 2/π


@pytest.mark.parametrize("wavelength_m", [0.5, 1.0, 2.5, 5.0, 10.0, 25.0])
def test_golden_car_on_a_sine_is_its_closed_form_response(wavelength_m):
    # 40 wavelengths sampled every 10 mm; the mean over the last 20 (whole periods, the
    # start's transient decayed: the body mode's ζ ≈ 0.38 halves it every 0.25 s = 6 m).
    # A sine sampled 50 times a period and taken as linear between samples has its
    # slope's amplitude low by at most (π/50)²/6 = 0.07 %: 0.3 % covers it
    dx = 0.01
    amplitude = 0.005
    x = np.arange(int(round(40 * wavelength_m / dx)) + 1) * dx
    slope = rectified_slope(amplitude * np.sin(2 * np.pi * x / wavelength_m), dx)
    tail = slope[-int(round(20 * wavelength_m / dx)) :]
    assert tail.mean() == pytest.approx(closed_form_slope(wavelength_m, amplitude), rel=3e-3)


@pytest.mark.parametrize("wavelength_m", [0.5, 1.0, 2.5, 10.0])
def test_the_iri_smooths_by_a_quarter_metre_moving_average(wavelength_m):
    # with smoothing, a sine is scaled by the 25-sample (0.25 m at 10 mm) moving average's
    # gain sin(π k dx/λ) / (k sin(π dx/λ)); the IRI of a long sine is then the closed form
    # times that gain. The whole 800 m is scored, start included: the car starts on the
    # smoothed profile's first height, up to 3 mm off the steady response at λ = 0.5 m,
    # whose body-mode transient (a few metres) adds 0.15 % there over 800 m; 0.5 % allowed
    dx, amplitude, k = 0.01, 0.005, 25
    x = np.arange(int(round(800.0 / dx)) + 1) * dx
    profile = amplitude * np.sin(2 * np.pi * x / wavelength_m)
    gain = math.sin(math.pi * k * dx / wavelength_m) / (k * math.sin(math.pi * dx / wavelength_m))
    expected = 1000 * closed_form_slope(wavelength_m, amplitude) * abs(gain)
    assert iri(profile, dx) == pytest.approx(expected, rel=5e-3)
    assert iri(profile, dx, smooth=False) == pytest.approx(expected / abs(gain), rel=5e-3)


def test_a_flat_road_and_a_steady_grade_have_no_roughness():
    dx = 0.02
    x = np.arange(5001) * dx
    assert iri(np.zeros_like(x), dx) == 0.0
    # a 2 % grade: the car starts on it moving with it (the standard's 11 m start)
    assert iri(0.02 * x + 1.0, dx) < 1e-9
    assert IRI_SPEED_MPS == pytest.approx(22.222, abs=1e-3)


def test_bad_profiles_are_refused():
    with pytest.raises(ValueError, match="two finite"):
        iri(np.array([0.0]), 0.02)
    with pytest.raises(ValueError, match="two finite"):
        iri(np.array([0.0, np.nan, 0.0]), 0.02)


@pytest.mark.parametrize(
    ("g0", "cls"),
    [(16e-6, "A"), (31.9e-6, "A"), (32.1e-6, "B"), (64e-6, "B"), (256e-6, "C"),
     (1024e-6, "D"), (4096e-6, "E"), (16384e-6, "F"), (65536e-6, "G"), (262144e-6, "H"),
     (1e-9, "A"), (10.0, "H")],
)  # fmt: skip
def test_iso8608_class_bounds(g0, cls):
    # ISO 8608 Table 1: class means 16·4^k ·10⁻⁶ m³, bounds at their geometric midpoints
    # (A < 32, B 32–128, C 128–512 … ·10⁻⁶ m³)
    assert iso8608_class(g0) == cls


def expected_iri_of_spectrum(g0_m3: float, band_cpm=(0.05, 20.0), base_m: float = 0.25):
    """The mean IRI of a Gaussian road with G(φ) = G0 (φ/0.1)^-2 over ``band_cpm``: the
    golden car's relative velocity is Gaussian, its mean |·| is √(2/π) σ, and σ² is the
    integral of the car's closed-form response times the moving average's and the PSD."""
    phi = np.geomspace(*band_cpm, 4000)
    v = 80.0 / 3.6
    response = []
    for p in phi:  # the relative slope |s (z_s − z_u)| / v per unit height, s = j 2π v φ
        s = 2j * math.pi * v * p
        m = np.array([[s * s + C * s + K2, -(C * s + K2)],
                      [-(C * s + K2), MU * s * s + C * s + K2 + K1]])  # fmt: skip
        z_s, z_u = np.linalg.solve(m, np.array([0.0, K1]))
        response.append(abs(s * (z_s - z_u)) / v)
    average = np.sinc(phi * base_m)  # numpy's sinc(x) = sin(πx)/(πx)
    integrand = (np.array(response) * average) ** 2 * g0_m3 * (phi / 0.1) ** -2.0
    sigma = math.sqrt(np.trapezoid(integrand, phi))
    return 1000 * math.sqrt(2 / math.pi) * sigma


def test_the_iri_of_a_random_class_c_road_is_its_spectrums():
    # a 5 km Gaussian profile made here (random phases, amplitudes from ISO 8608's class C
    # mean G(φ0) = 256e-6 m³, waviness 2, 0.05–20 cycles/m) at 50 mm: its IRI against the
    # mean the spectrum gives. The amplitudes are the spectrum's own, only the phases are
    # random, so one realisation scatters little (0.3 % over four seeds tried); 2 % allows
    # for that and the 50 mm sampling
    rng = np.random.default_rng(2024)
    dx, length = 0.05, 5000.0
    n = int(length / dx)
    phi = np.fft.rfftfreq(n, dx)
    band = (phi >= 0.05) & (phi <= 20.0)
    g = np.zeros_like(phi)
    g[band] = 256e-6 * (phi[band] / 0.1) ** -2.0
    amplitude = np.sqrt(2 * g * (phi[1] - phi[0]))
    spectrum = amplitude * np.exp(2j * math.pi * rng.random(phi.size)) * n / 2
    profile = np.fft.irfft(spectrum, n)
    assert np.var(profile) == pytest.approx(np.trapezoid(g, phi), rel=0.02)  # the PSD's
    expected = expected_iri_of_spectrum(256e-6, base_m=5 * dx)  # 5 samples: 0.25 m
    assert iri(profile, dx) == pytest.approx(expected, rel=0.02)


def test_roads_show_gives_each_wheel_tracks_iri_and_the_fitted_class(capsys):
    import json

    from unsprung.cli import main
    from unsprung.road import load_road

    assert main(["roads", "show", "iso8608_c", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    road = load_road("iso8608_c")
    # the wheel tracks at ±0.8 m, the scored section's profile
    assert s["iri_m_per_km"]["left"] == pytest.approx(iri(road.track(0.8), road.dx), rel=1e-12)
    assert s["iri_m_per_km"]["right"] == pytest.approx(iri(road.track(-0.8), road.dx), rel=1e-12)
    # a 200 m class C road: near its spectrum's mean IRI, 8.6 m/km (the two tracks read
    # 8.9 and 8.5; a 200 m realisation scatters by several per cent: 10 % allowed)
    expected = expected_iri_of_spectrum(256e-6, base_m=12 * road.dx)  # 12 samples: 0.24 m
    for side in ("left", "right"):
        assert s["iri_m_per_km"][side] == pytest.approx(expected, rel=0.10)
    assert s["iso8608_class_fit"] == "C"
    assert main(["roads", "show", "flat", "--json"]) == 0
    flat = json.loads(capsys.readouterr().out)
    assert flat["iri_m_per_km"] == {"left": 0.0, "right": 0.0} and flat["iso8608_class_fit"] is None
