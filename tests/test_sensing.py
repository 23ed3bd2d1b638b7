"""Realistic sensing and the lagging actuator (``car.sensing``) against closed forms."""

import math

import numpy as np
import pytest

from unsprung.car.config import SimConfig
from unsprung.car.sensing import ActuatorLag, G, RealisticSensing, SensorSpec
from unsprung.car.simulate import simulate_batch
from unsprung.cli import main
from unsprung.control.state import CornerState
from unsprung.errors import InputError
from unsprung.road import load_road

DT = 1e-3


def _feed(sensing, acc_s, acc_u=None):
    """Push per-step accelerations (n,) through ``sensing``; the velocity estimates (n, 2)."""
    out = []
    for k in range(acc_s.size):
        state = CornerState.zeros(1, 4)
        state.zs_ddot[...] = acc_s[k]
        state.zu_ddot[...] = 0.0 if acc_u is None else acc_u[k]
        sensing.apply(state)
        out.append((state.zs_dot[0, 0], state.stroke_dot[0, 0]))
    return np.array(out)


def test_velocity_estimate_is_the_velocity_through_the_double_high_pass():
    # a 2 Hz tone of acceleration, no noise, no bias: after the start transient the estimate
    # is the true velocity through the discrete filters' exact response, the high-pass
    # λ(1 − z⁻¹)/(1 − λz⁻¹) then the leaky integrator Δt/(1 − λz⁻¹) (a wrong leak or a
    # missing stage is off by far more than the 1e-3 held here)
    f, f_hp = 2.0, 0.3
    sensing = RealisticSensing(1, DT, SensorSpec(0.0, 0.0, f_hp, 0.0))
    t = np.arange(20_000) * DT
    w = 2 * math.pi * f
    est = _feed(sensing, np.cos(w * t))[:, 0]
    lam = math.exp(-2 * math.pi * f_hp * DT)
    z = np.exp(1j * w * DT)
    h = lam * (1 - 1 / z) / (1 - lam / z) * DT / (1 - lam / z)
    expected = np.real(h * np.exp(1j * w * t))
    tail = slice(10_000, None)  # 10 s: the transients (τ = 0.53 s) are gone
    assert np.max(np.abs(est[tail] - expected[tail])) < 1e-3 * np.max(np.abs(expected))
    # and that response is the continuous s²/(s + ω_hp)² of the docstring to 0.5 %
    s = 1j * w
    cont = s**2 / (s + 2 * math.pi * f_hp) ** 2 / s  # from acceleration to velocity
    assert abs(h) == pytest.approx(abs(cont), rel=5e-3)


def test_accelerometer_noise_has_the_density_of_its_figure_and_bias_does_not_drift():
    spec = SensorSpec(noise_density_g_rthz=300e-6, bias_g=0.0, highpass_hz=0.3)
    sensing = RealisticSensing(50, DT, spec, seed=1)
    state = CornerState.zeros(50, 4)
    sensing.apply(state)
    sigma = 300e-6 * G * math.sqrt(0.5 / DT)  # 0.0658 m/s² over the 500 Hz band
    assert np.std(state.zs_ddot) == pytest.approx(sigma, rel=0.05)  # 200 samples: ±5 %
    # a bias alone (no motion, no noise): the estimate returns to zero, it does not ramp
    biased = RealisticSensing(1, DT, SensorSpec(0.0, 0.05, 0.3, 0.0), seed=2)
    assert np.all(np.abs(biased.bias) > 0)
    est = _feed(biased, np.zeros(15_000))
    assert np.max(np.abs(est[-1000:, 0])) < 1e-3 * G * 0.05  # 10 τ later: under 0.1 %


def test_stroke_rate_is_the_difference_of_the_two_estimates():
    sensing = RealisticSensing(1, DT, SensorSpec(0.0, 0.0, 0.3, 0.0))
    t = np.arange(3000) * DT
    est = _feed(sensing, np.sin(5 * t), 0.5 * np.sin(5 * t))
    body_only = _feed(RealisticSensing(1, DT, SensorSpec(0.0, 0.0, 0.3, 0.0)), np.sin(5 * t))
    np.testing.assert_allclose(est[:, 1], 0.5 * body_only[:, 0], rtol=1e-9, atol=1e-12)


def test_actuator_lag_follows_a_step_as_a_first_order_system():
    lag = ActuatorLag(1, DT, 0.01)
    applied = [lag(np.full((1, 4), 1000.0))[0, 0] for _ in range(50)]
    k = np.arange(1, 51)
    np.testing.assert_allclose(applied, 1000.0 * (1 - np.exp(-k * DT / 0.01)), rtol=1e-12)
    assert applied[9] == pytest.approx(1000.0 * (1 - math.exp(-1.0)))  # 63 % at t = τ


def test_sensing_acts_only_through_the_law():
    # passive reads no sensor and commands no force: its run is bit for bit the same under
    # realistic sensing and a lagging actuator; UNS, which reads ż_u, is not
    road = load_road("gerotek_potholes").window(36.0, 12.0)
    laws = ["passive", "uns"]
    ideal = simulate_batch(road, 60.0, laws)
    real = simulate_batch(road, 60.0, laws, config=SimConfig(sensing="realistic",
                                                             actuator_lag_s=0.01))  # fmt: skip
    assert all(r.ok for r in ideal + real)
    skip = {"wall_time_s"}
    assert {k: v for k, v in ideal[0].kpis.items() if k not in skip} == {
        k: v for k, v in real[0].kpis.items() if k not in skip
    }
    assert real[1].kpis["e_c"] != ideal[1].kpis["e_c"]
    # the lag smooths the force: its largest step between two control periods is smaller
    steps = [np.abs(np.diff(r.trace.f_c, axis=0)).max() for r in (ideal[1], real[1])]
    assert steps[1] < steps[0]


def test_bad_sensing_settings_are_one_line_errors(capsys):
    with pytest.raises(InputError, match="sensing must be one of ideal, realistic"):
        SimConfig(sensing="perfect")
    with pytest.raises(InputError, match="actuator_lag_s"):
        SimConfig(actuator_lag_s=-0.01)
    assert main(["run", "--road", "flat", "--speed", "30", "--actuator-lag", "2"]) == 2
    err = capsys.readouterr().err
    assert "--actuator-lag must be in [0, 0.5] s, got 2" in err
    assert len(err.strip().splitlines()) == 1


def test_the_law_holds_its_force_between_updates_at_its_control_rate():
    # at 100 Hz a law computes its force every tenth 1 ms step and the actuator holds it:
    # the recorded force is constant over each block of ten steps and moves between blocks;
    # passive, which commands nothing, runs bit for bit as at 1 kHz. SH runs compiled, blend
    # is called by the loop: both paths hold
    road = load_road("gerotek_potholes").window(36.0, 6.0)
    laws = ["passive", "sh", "blend"]
    fast = simulate_batch(road, 60.0, laws)
    slow = simulate_batch(road, 60.0, laws, config=SimConfig(control_rate_hz=100.0))
    assert all(r.ok for r in fast + slow)
    skip = {"wall_time_s"}
    assert {k: v for k, v in fast[0].kpis.items() if k not in skip} == {
        k: v for k, v in slow[0].kpis.items() if k not in skip
    }
    for law in (1, 2):
        f_c = slow[law].trace.f_c
        blocks = f_c[: f_c.shape[0] // 10 * 10].reshape(-1, 10, 4)
        assert np.all(blocks == blocks[:, :1]), laws[law]  # held within each 10 ms
        moved = np.mean(np.any(blocks[1:, 0] != blocks[:-1, 0], axis=-1))
        assert moved > 0.9, laws[law]  # updated each
        at_1khz = fast[law].trace.f_c
        assert np.mean(np.any(at_1khz[1:] != at_1khz[:-1], axis=-1)) > 0.9  # every step there


def test_a_control_rate_off_the_physics_rate_is_a_one_line_error(capsys):
    with pytest.raises(InputError, match="control_rate_hz 300 Hz is not a whole fraction"):
        SimConfig(control_rate_hz=300.0)
    assert SimConfig(control_rate_hz=250.0).control_hold == 4
    # the STFT samples at 100 Hz: a 250 Hz law period is not a whole fraction of it
    args = ["run", "--road", "flat", "--speed", "30", "--controller", "stft"]
    assert main([*args, "--control-rate", "250"]) == 2
    err = capsys.readouterr().err
    assert "controller 'stft'" in err and "sensor period" in err
    assert len(err.strip().splitlines()) == 1
