"""Control laws, estimators and the registry."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from unsprung.control import CornerState, build_controller, get_law, law_names, laws
from unsprung.control.estimators import STFTEstimator
from unsprung.errors import InputError
from unsprung.linear.quarter_car import IWM
from unsprung.quarter.inputs import bump
from unsprung.quarter.rig import simulate_quarter_car

ALL_NAMES = [
    "passive",
    "sh",
    "gh",
    "hybrid",
    "uns",
    "lqr",
    "frs",
    "stft",
    "sa-sh-2state",
    "sa-sh-linear",
    "sa-sh-add",
    "sa-gh-2state",
    "sa-gh-linear",
    "sa-gh-add",
    "sa-hybrid",
    "sa-mixed-sh-add",
]


def test_registry_has_every_cli_name():
    # the sixteen laws of the thesis, the thesis-crossover variants, the eq. 4.16 and FRS
    # forensics diagnostics and the laws beyond the thesis
    beyond = ["sh-uns-gh", "blend", "mixed-lp", "h2", "h2-preview", "sh-preview"]
    diagnostics = ["frs-qc", "stft-qc", "frs-printed", "frs-variant", "frs-thesis"]
    assert sorted(law_names()) == sorted([*ALL_NAMES, *diagnostics, *beyond])
    for name in [*ALL_NAMES, *beyond, "frs-variant"]:
        spec = get_law(name)
        for p in spec.params.values():
            assert p.unit and p.description


def test_unknown_controller_lists_the_names():
    with pytest.raises(InputError) as info:
        build_controller("skyhook2", [IWM])
    for name in ALL_NAMES:
        assert name in str(info.value)


def test_controller_names_are_taken_in_any_case_and_a_typo_gets_a_suggestion():
    # the tables print "UNS" and "FRS-QC": typed back, they are the laws of those names, and
    # the controller built carries the registered name (the tables' rows key on it)
    from unsprung.control.registry import canonical_law_name

    assert canonical_law_name("UNS") == "uns"
    assert canonical_law_name("Frs-QC") == "frs-qc"
    assert build_controller("SH", [IWM]).name == "sh"
    assert get_law("STFT") is get_law("stft")
    with pytest.raises(InputError, match=r"'unz' \(did you mean 'uns'\?\)"):
        canonical_law_name("unz")
    with pytest.raises(InputError) as info:  # nothing near: no suggestion, the whole list
        canonical_law_name("qqqqqqqq")
    assert "did you mean" not in str(info.value) and "passive" in str(info.value)


def test_the_command_line_takes_a_law_in_capitals(capsys):
    from unsprung.cli import main

    # UNS is accepted (the road, checked next, is what is refused), unz is not
    assert main(["run", "--controller", "UNS", "--road", "no_such_road", "--speed", "10"]) == 2
    assert "no_such_road" in capsys.readouterr().err
    assert main(["run", "--controller", "unz", "--road", "flat", "--speed", "10"]) == 2
    assert "did you mean 'uns'" in capsys.readouterr().err


def test_unknown_parameter_is_named():
    with pytest.raises(InputError, match="'beta'"):
        build_controller("hybrid", [IWM], beta=0.3)


def test_every_law_runs_one_second_without_nan():
    road = bump(total_s=1.0, start_s=0.2)  # the bump sits inside the first second
    trace, _ = simulate_quarter_car(ALL_NAMES, road)
    for i, name in enumerate(ALL_NAMES):
        assert np.all(np.isfinite(trace.z_s[:, i])), name
        assert np.all(np.isfinite(trace.f_c[:, i])), name
    # the bump moved every car, and every active law pushed
    assert np.all(np.ptp(trace.z_s, axis=0) > 0.01)
    active = [i for i, n in enumerate(ALL_NAMES) if n != "passive"]
    assert np.all(np.max(np.abs(trace.f_c[:, active]), axis=0) > 1.0)


def _state(values):
    zs, zsd, zu, zud, sd = values
    return CornerState(zs, zsd, zu, zud, np.zeros_like(zs), sd, np.zeros_like(zs))


def test_active_law_signs_follow_design():
    # docs/conventions.md, "Signs": SH −c_a ż_s, GH +c_a ż_u, hybrid −c_a(α ż_s − (1−α) ż_u), UNS
    # −c_a ż_u
    one = np.ones((1, 1))
    s = _state((2 * one, 0 * one, 3 * one, 0 * one, -1 * one))
    c_a = IWM.c_a
    expect = {
        "sh": -c_a * 2,
        "gh": c_a * 3,
        "uns": -c_a * 3,
        "hybrid": -c_a * (0.25 * 2 - 0.75 * 3),
    }
    for name, f in expect.items():
        ctrl = build_controller(name, [IWM], **({"alpha": 0.25} if name == "hybrid" else {}))
        assert ctrl(s)[0, 0] == pytest.approx(f), name


SEMI_ACTIVE = [n for n in ALL_NAMES if n.startswith("sa-")]
corner = arrays(
    np.float64, (8, 1), elements=st.floats(-5, 5, allow_nan=False, allow_infinity=False)
)


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(SEMI_ACTIVE), corner, corner, corner, corner)
def test_semi_active_laws_never_add_energy(name, zs_dot, zs_ddot, zu_dot, zu_ddot):
    stroke_dot = zs_dot - zu_dot
    s = CornerState(
        zs_dot, zs_ddot, zu_dot, zu_ddot, np.zeros_like(zs_dot), stroke_dot, np.zeros_like(zs_dot)
    )
    ctrl = build_controller(name, [IWM])
    ctrl.reset(len(zs_dot), 1e-3)
    f = ctrl(s)
    # dissipative, and no more than the c_a of damping the damper can add
    assert np.all(f * stroke_dot <= 1e-12)
    assert np.all(np.abs(f) <= IWM.c_a * np.abs(stroke_dot) + 1e-9)


@pytest.mark.parametrize("ratio", [0.3, 0.7, 1.0, 1.5, 3.0, 10.0])
def test_frs_fraction_matches_eq_4_11(ratio):
    # ż_s = A sin(ωt): "faster than α" holds where sin²(ωt) < ω²/(α² + ω²) (eq. 4.11), a
    # fraction (2/π)·asin(ω/√(α²+ω²)) of a period for uniformly distributed phase
    alpha = 2 * np.pi * 4.0
    omega = ratio * alpha
    t = (np.arange(100_000) + 0.5) / 100_000 * 2 * np.pi / omega
    amp = 0.3
    faster = laws.faster_than(amp * np.sin(omega * t), amp * omega * np.cos(omega * t), alpha)
    expected = 2 / np.pi * np.arcsin(omega / np.hypot(alpha, omega))
    # 1e5 samples per period: each of the four switches per period is placed to within one
    # sample, so the fraction is exact to 4e-5
    assert faster.mean() == pytest.approx(expected, abs=1e-4)


def test_band_logic_of_design_7_2():
    f = np.array([0.0, 1.0, 1.75, 1.8, 5.0, 8.72, 9.0, 9.57, 9.6, 20.0])
    sh = laws.band_selects_skyhook(f, np.array([1.75, 8.72, 9.57]))
    assert sh.tolist() == [True, True, True, False, False, True, True, True, False, False]
    # a corner with one crossover (and padding): SH below it, UNS above
    one = laws.band_selects_skyhook(f, np.array([1.75, np.inf, np.inf]))
    assert one.tolist() == [True, True, True] + [False] * 7


def test_frs_counts_the_selectors_that_read_faster():
    # at a velocity zero (acceleration peak) every selector reads "faster": 3 → UNS; at a
    # velocity peak (zero acceleration) none does: 0 → SH; a one-crossover corner: 1 → UNS
    crossovers = np.array([[1.75, 8.72, 9.57], [1.6, np.inf, np.inf]])
    w = 2 * np.pi * 5.0
    at_zero = laws.frs_selects_skyhook(np.zeros((1, 2)), np.full((1, 2), w), crossovers)
    at_peak = laws.frs_selects_skyhook(np.ones((1, 2)), np.zeros((1, 2)), crossovers)
    assert at_zero.tolist() == [[False, False]]
    assert at_peak.tolist() == [[True, True]]
    # between f2 and f3 (9.2 Hz) at the phase where |z̈/ż| = ω: faster than f1, f2, not f3
    w = 2 * np.pi * 9.2
    sel = laws.frs_selects_skyhook(np.ones((1, 1)), np.full((1, 1), w), crossovers[:1])
    assert sel.tolist() == [[True]]


@pytest.mark.parametrize("interpolate", [False, True])
@pytest.mark.parametrize("f_hz", [1.0, 3.0, 7.0, 12.0, 7.3])
def test_stft_estimates_pure_sines_within_one_bin(f_hz, interpolate):
    est = STFTEstimator(interpolate=interpolate)
    est.reset((1,))
    t = np.arange(est.n) / est.fs_hz  # exactly one window
    for x in 0.5 * np.sin(2 * np.pi * f_hz * t + 0.3):
        out = est.push(np.array([x]))
    tol = est.bin_hz if not interpolate else 0.1 * est.bin_hz
    assert abs(out[0] - f_hz) <= tol


def test_stft_is_zero_before_the_window_fills_and_at_rest():
    est = STFTEstimator()
    est.reset((2,))
    for _ in range(est.n - 1):
        out = est.push(np.array([1.0, 0.0]))
    assert np.all(out == 0.0)
    out = est.push(np.array([1.0, 0.0]))
    assert out[1] == 0.0  # still at rest: no vibration, estimate 0 Hz


def test_stft_tracks_a_slow_chirp():
    est = STFTEstimator(interpolate=True)
    est.reset((1,))
    fs, duration = est.fs_hz, 60.0
    t = np.arange(int(duration * fs)) / fs
    f_inst = 1.0 + 9.0 * t / duration  # 1 → 10 Hz over 60 s: 0.15 Hz/s
    x = np.sin(2 * np.pi * np.cumsum(f_inst) / fs)
    est_f = np.array([est.push(np.array([xi]))[0] for xi in x])
    # the window centre lags the newest sample by half a window (1 s, 0.15 Hz)
    lagged = 1.0 + 9.0 * np.clip(t - 1.0, 0, None) / duration
    after = t > 2.0
    assert np.max(np.abs(est_f[after] - lagged[after])) < est.bin_hz


def test_stft_controller_switches_by_the_band_of_its_latest_estimate():
    # the band is computed once per sensor sample and held between samples; the force
    # must be what the band logic gives for the estimate current at every control step
    rng = np.random.default_rng(3)
    ctrl = build_controller("stft", [IWM, IWM])
    ctrl.reset(3, 1e-3)
    t = np.arange(4000) * 1e-3
    wave = np.sin(2 * np.pi * np.array([0.8, 5.0, 12.0])[:, None, None] * t)  # (3, 1, n)
    for i in range(t.size):
        zs_ddot = wave[..., i] + 0.05 * rng.standard_normal((3, 2))
        zs_dot, zu_dot = rng.standard_normal((2, 3, 2))
        s = _state([zs_dot, zs_ddot, zu_dot, np.zeros((3, 2)), np.zeros((3, 2))])
        f = ctrl(s)
        use_sh = laws.band_selects_skyhook(ctrl.f_est, ctrl.crossovers)
        # SH is −c_a ż_s, UNS −c_a ż_u (docs/conventions.md), written out rather than taken from
        # laws
        expect = np.where(use_sh, -IWM.c_a * s.zs_dot, -IWM.c_a * s.zu_dot)
        np.testing.assert_array_equal(f, expect)
    # after the window filled, the three sines sit in SH, UNS and UNS bands (f1 1.75 Hz,
    # f2 8.7 Hz, f3 9.6 Hz: 12 Hz is above f3)
    np.testing.assert_array_equal(ctrl.mode[:, 0], [0, 1, 1])


def test_stft_rejects_bad_settings():
    with pytest.raises(ValueError, match="zero_pad"):
        STFTEstimator(zero_pad=0)
    ctrl = build_controller("stft", [IWM])
    with pytest.raises(ValueError, match="sensor period"):
        ctrl.reset(1, 0.003)  # 3 ms is not a whole fraction of 10 ms


@pytest.mark.parametrize("name", ["stft-qc", "frs-qc"])
def test_qc_variants_use_the_quarter_car_crossovers_and_their_own_name(name):
    from unsprung.linear.quarter_car import QuarterCar

    front = QuarterCar(m_s=429.0, m_u=69.0, k_s=25e3, c_s=2500.0, k_t=300e3, c_t=100.0)
    ctrl = build_controller(name, [front] * 4)
    assert ctrl.name == name
    # every corner switches at the Table 3.2 quarter car's crossovers, the literals of
    # docs/conventions.md (0.5 %), not at its own single one near 1.6 Hz
    for row in ctrl.crossovers:
        np.testing.assert_allclose(row, [1.751, 8.717, 9.570], rtol=5e-3)


def test_mixed_controllers_take_crossovers_from_the_corner():
    from unsprung.linear.quarter_car import QuarterCar, crossovers_hz

    # a full-car front corner (Table 2.2 damper): SH and UNS cross only once
    front = QuarterCar(m_s=429.0, m_u=69.0, k_s=25e3, c_s=2500.0, k_t=300e3, c_t=100.0)
    assert len(crossovers_hz(front)) == 1
    ctrl = build_controller("frs", [IWM, front])
    np.testing.assert_allclose(ctrl.crossovers[0], crossovers_hz(IWM))
    np.testing.assert_allclose(ctrl.crossovers[1], [crossovers_hz(front)[0], np.inf, np.inf])
    given = build_controller("stft", [IWM], crossovers_hz=(1.0, 5.0, 6.0))
    assert given.crossovers[0].tolist() == [1.0, 5.0, 6.0]
    with pytest.raises(ValueError, match="increasing"):
        build_controller("frs", [IWM], crossovers_hz=(5.0, 1.0, 6.0))


def test_frs_controller_switches_as_the_band_logic_and_applies_the_selected_law():
    # the controller precomputes its crossovers' ω² (rad/s) and compares z̈² with ω²ż²: it
    # must select where laws.frs_selects_skyhook (crossovers in Hz, the ratio formed) does,
    # and apply −c_a ż_s there and −c_a ż_u elsewhere. Ratios spread evenly in log over
    # 0.3–30 Hz put samples on both sides of every crossover (1.75, 8.72, 9.57 Hz and 1.6 Hz
    # + padding); crossovers squared in Hz instead of rad/s would read "faster" below them.
    from unsprung.linear.quarter_car import QuarterCar

    front = QuarterCar(m_s=429.0, m_u=69.0, k_s=25e3, c_s=2500.0, k_t=300e3, c_t=100.0)
    ctrl = build_controller("frs", [IWM, front])
    rng = np.random.default_rng(11)
    n = 4000
    zs_dot = rng.normal(0.0, 0.2, (n, 2))
    w = 2 * np.pi * np.exp(rng.uniform(np.log(0.3), np.log(30.0), (n, 2)))
    zs_ddot = w * zs_dot * rng.choice([-1.0, 1.0], (n, 2))
    zs_dot[:10] = 0.0  # at rest in velocity: the ratio's limits
    zu_dot = rng.normal(0.0, 0.5, (n, 2))
    zeros = np.zeros((n, 2))
    state = CornerState(zs_dot, zs_ddot, zu_dot, zeros, zeros, zeros, zeros)
    ctrl.reset(n, 1e-3)
    force = ctrl(state)
    sh = laws.frs_selects_skyhook(zs_dot, zs_ddot, ctrl.crossovers)
    assert 0.1 < sh.mean() < 0.9  # both laws are used
    np.testing.assert_array_equal(ctrl.mode, ~sh)
    expected = np.where(sh, laws.skyhook(zs_dot, ctrl.c_a), laws.uns(zu_dot, ctrl.c_a))
    np.testing.assert_array_equal(force, expected)


def test_frs_printed_is_skyhook_above_f1_only():
    # Eq. 4.16 as printed: the (not faster than f2 and faster than f3) clause is empty for
    # f2 < f3, so the selector reduces to "faster than f1". On a pure sine of w rad/s,
    # "faster than ω" holds for the fraction (2/π)·arctan(w/ω) of the period (eq. 4.11):
    # mostly UNS below f1 = 1.75 Hz (0.5 Hz: 18 % SH), mostly SH above it (5 Hz: 78 %),
    # whatever f2 and f3 say. 1e5 samples over one period place each switch to a sample,
    # so the fraction is exact to 4e-5.
    from unsprung.linear.quarter_car import crossovers_hz

    ctrl = build_controller("frs-printed", [IWM])
    w1 = 2 * np.pi * crossovers_hz(IWM)[0]
    for f_hz, expect_sh in ((0.5, False), (5.0, True), (9.2, True), (20.0, True)):
        w = 2 * np.pi * f_hz
        t = (np.arange(100_000) + 0.5) / 100_000 / f_hz
        zs_dot, zs_ddot = np.sin(w * t), w * np.cos(w * t)
        state = type("S", (), {"zs_dot": zs_dot[:, None], "zs_ddot": zs_ddot[:, None]})
        frac = ctrl.select_skyhook(state).mean()
        np.testing.assert_allclose(frac, 2 / np.pi * np.arctan(w / w1), atol=1e-4)
        assert (frac > 0.5) == expect_sh
    with pytest.raises(ValueError, match="three crossovers"):
        build_controller("frs-printed", [IWM], crossovers_hz=(1.0, 2.0))


def test_a_comparison_keys_its_tables_on_the_registered_names(tmp_path):
    # compare (and the scenario scripts, through it) takes "PASSIVE" and writes "passive"
    import csv

    from unsprung.cli import main

    road = tmp_path / "r.toml"
    road.write_text('name = "r"\ndescription = "r"\nlength_m = 16.0\nwidth_m = 4.0\nseed = 3\n'
                    "lead_in_m = 8.0\ntaper_m = 1.0\nrun_out_m = 6.0\n[surface.iso8608]\n"
                    'class = "C"\n')  # fmt: skip
    out = tmp_path / "out"
    argv = ["compare", "--roads", str(road), "--speeds", "72", "--controllers", "PASSIVE",
            "--out", str(out), "--no-rrd", "--jobs", "1"]  # fmt: skip
    assert main(argv) == 0
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [r["controller"] for r in rows] == ["passive"]


def _random_states(n=400, corners=4, seed=5):
    rng = np.random.default_rng(seed)
    zs_dot = rng.normal(0.0, 0.2, (n, corners))
    w = 2 * np.pi * np.exp(rng.uniform(np.log(0.3), np.log(30.0), (n, corners)))
    zs_ddot = w * zs_dot * rng.choice([-1.0, 1.0], (n, corners))
    zu_dot = rng.normal(0.0, 0.5, (n, corners))
    zeros = np.zeros((n, corners))
    return CornerState(zs_dot, zs_ddot, zu_dot, zeros, zeros, zeros, zeros)


def test_frs_variant_at_its_defaults_is_frs_and_each_switch_does_what_it_says():
    # the diagnostic FRS variants of the forensics study: at the defaults the same forces
    # as frs to the bit; each switch changes the law in the one way it names, checked
    # against frs's own selector on the same states
    corners = [IWM] * 4
    state = _random_states()
    n = state.zs_dot.shape[0]
    frs = build_controller("frs", corners)
    frs.reset(n, 1e-3)
    base = frs(state).copy()
    sh = laws.frs_selects_skyhook(state.zs_dot, state.zs_ddot, frs.crossovers)

    def force(**params):
        ctrl = build_controller("frs-variant", corners, **params)
        ctrl.reset(n, 1e-3)
        return ctrl(state), ctrl

    np.testing.assert_array_equal(force()[0], base)
    swapped, ctrl = force(swap_modes=True)  # UNS where SH was chosen, and back
    np.testing.assert_array_equal(ctrl.mode, sh)
    np.testing.assert_array_equal(
        swapped, np.where(~sh, laws.skyhook(state.zs_dot, frs.c_a), laws.uns(state.zu_dot, frs.c_a))
    )
    signed, _ = force(uns_sign=-1.0)  # F = +c_a ż_u in UNS: Groundhook there
    np.testing.assert_array_equal(signed, np.where(sh, base, -base))
    np.testing.assert_array_equal(
        signed, np.where(sh, base, laws.groundhook(state.zu_dot, frs.c_a))
    )
    # frs-thesis is that build, registered
    thesis = build_controller("frs-thesis", corners)
    thesis.reset(n, 1e-3)
    np.testing.assert_array_equal(thesis(state), signed)
    # the crossovers' figures read as rad/s: the selector of crossovers 2π lower
    as_rad, _ = force(hz_as_rad=True)
    sh_low = laws.frs_selects_skyhook(state.zs_dot, state.zs_ddot, frs.crossovers / (2 * np.pi))
    np.testing.assert_array_equal(
        as_rad,
        np.where(sh_low, laws.skyhook(state.zs_dot, frs.c_a), laws.uns(state.zu_dot, frs.c_a)),
    )
    # on the body's heave: every corner of a car in the same mode, that of the mean signals
    _, cog = force(selector="cog")
    assert np.all(cog.mode == cog.mode[:, :1])
    heave = laws.frs_selects_skyhook(state.zs_dot.mean(axis=1, keepdims=True),
                                     state.zs_ddot.mean(axis=1, keepdims=True),
                                     frs.crossovers[:1])  # fmt: skip
    np.testing.assert_array_equal(cog.mode[:, 0], ~heave[:, 0])
    with pytest.raises(ValueError, match="selector"):
        build_controller("frs-variant", corners, selector="body")


def test_frs_variant_filters_holds_and_rate_limits_its_steps():
    corners = [IWM]
    dt = 1e-3
    ctrl = build_controller("frs-variant", corners, rate_limit_n_per_s=1000.0)
    ctrl.reset(1, dt)
    big = CornerState(*(np.full((1, 1), v) for v in (2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    # SH on ż_s = 2 m/s asks for −1600 N; the force moves by 1000 N/s × 1 ms = 1 N a step
    steps = [float(ctrl(big)[0, 0]) for _ in range(5)]
    np.testing.assert_allclose(steps, [-1.0, -2.0, -3.0, -4.0, -5.0])
    # held at 100 Hz on a 1 kHz loop: the selector's inputs change every 10th step only
    held = build_controller("frs-variant", corners, hold_hz=100.0)
    held.reset(1, dt)
    modes = []
    for k in range(30):
        # a 0.3 Hz vibration (below f1 = 1.75 Hz: SH), then from step 5 a 5 Hz one (between
        # f1 and f2 = 8.7 Hz: UNS) — the hold sees the change at step 10, not at 5
        w = 2 * np.pi * (0.3 if k < 5 else 5.0)
        s = CornerState(*(np.full((1, 1), v) for v in (1.0, w, 0.0, 0.0, 0.0, 0.0, 0.0)))
        held(s)
        modes.append(int(held.mode[0, 0]))
    assert len(set(modes[:10])) == 1 and modes[10] != modes[9] and len(set(modes[10:])) == 1
    # a first-order low-pass of the selector's inputs: a step in z̈_s reaches it as
    # 1 − exp(−2π f_c t): at f_c = 10 Hz after 16 ms, 63 % of the way
    lp = build_controller("frs-variant", corners, lowpass_hz=10.0)
    lp.reset(1, dt)
    lp(CornerState(*(np.full((1, 1), v) for v in (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))))
    for _ in range(16):
        lp(CornerState(*(np.full((1, 1), v) for v in (1.0, 100.0, 0.0, 0.0, 0.0, 0.0, 0.0))))
    expected = 100.0 * (1 - np.exp(-2 * np.pi * 10.0 * 16e-3))
    assert lp._filtered[1][0, 0] == pytest.approx(expected, rel=1e-9)
