"""The full car against closed forms: statics, natural frequencies, heave response."""

import mujoco
import numpy as np
import pytest

from sine_road import sine_road
from unsprung.car.linear import from_car, wheelbase_phasors, with_velocity_feedback
from unsprung.car.simulate import SimConfig, simulate_batch
from unsprung.car.vehicle import C_A, CORNERS, build_car, car_info, car_spec

G = 9.81


def _settled(model, seconds=2.0):
    data = mujoco.MjData(model)
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return data


def _contact_loads(model, data):
    loads = dict.fromkeys(CORNERS, 0.0)
    force = np.zeros(6)
    for i in range(data.ncon):
        mujoco.mj_contactForce(model, data, i, force)
        probe = model.geom(data.contact[i].geom1).name
        loads[probe[:2]] += force[0]
    return np.array([loads[c] for c in CORNERS])


@pytest.mark.parametrize("vehicle", ["iwm", "conventional"])
def test_statics_of_table_2_2(vehicle):
    model, info = build_car(vehicle=vehicle)
    assert info.total_mass == pytest.approx(1619.96, abs=1e-9)
    assert info.wheelbase == pytest.approx(2.8, abs=1e-9)
    unsprung = {"iwm": 70.0, "conventional": 56.0}[vehicle]
    np.testing.assert_allclose(info.m_u + info.m_below, unsprung)
    data = _settled(model)
    loads = _contact_loads(model, data)  # measured contact forces, not our formula
    # static front share of the tyre loads: CoG 1.725 m ahead of the rear axle of 2.8 m
    assert (loads[0] + loads[1]) / loads.sum() == pytest.approx(1.725 / 2.8, rel=0.005)
    np.testing.assert_allclose(loads, info.f_z0, rtol=1e-3)
    for i, c in enumerate(CORNERS):
        tyre = model.joint(f"{c}_tyre")
        compression = data.qpos[tyre.qposadr[0]] - model.qpos_spring[tyre.qposadr[0]]
        spring_load = loads[i] - info.m_below[i] * G  # the tread and wheel sit below it
        # static tyre deflection F_z0 / k_t (1 %: 2 s of settling)
        assert compression == pytest.approx(spring_load / info.k_t[i], rel=0.01)
        stroke = data.qpos[model.joint(f"{c}_susp").qposadr[0]]
        assert abs(stroke) < 1e-4  # suspension at its static design position
    # design ride height: the sprung CoG 0.55 m above the road, less the treads' sink into
    # their patches (the contact's own depth under the tyre load: about 0.5 mm with the 8 ms
    # contact, docs/physics.md; the simulator's seating keeps its treads within micrometres
    # of the surface), the CoG 1.725 m ahead of the rear axle of 2.8 m
    depth = {model.geom(con.geom1).name[:2]: -con.dist for con in data.contact}
    sink = np.array([depth[c] for c in CORNERS])
    assert np.all((sink > 2e-4) & (sink < 1e-3)), sink
    front, rear = sink[:2].mean(), sink[2:].mean()
    drop = rear + (front - rear) * 1.725 / 2.8
    assert data.qpos[2] == pytest.approx(info.cog_height - drop, abs=2e-4)


def test_file_literals_match_the_derived_numbers():
    raw = mujoco.MjSpec.from_file(
        str(__import__("unsprung.resources").resources.models_dir() / "iwm_car.xml")
    )
    derived = car_spec("iwm")
    assert raw.body("chassis").mass == pytest.approx(derived.body("chassis").mass, abs=1e-9)
    for c in CORNERS:
        assert raw.body(f"{c}_hub").pos[0] == pytest.approx(
            derived.body(f"{c}_hub").pos[0], abs=1e-5
        )
        for j in ("susp", "tyre"):
            assert raw.joint(f"{c}_{j}").springref == pytest.approx(
                derived.joint(f"{c}_{j}").springref, abs=1e-5
            )


def _low_damping_model():
    spec = car_spec("iwm")
    for c in CORNERS:
        spec.joint(f"{c}_susp").damping[0] = 20.0
        spec.joint(f"{c}_tyre").damping[0] = 0.0
    model = spec.compile()
    return model, car_info(model)


def _dominant_frequency(x, dt, f_lo, f_hi):
    """Peak of a Hann-windowed spectrum in [f_lo, f_hi], refined by a parabola (Hz)."""
    x = (x - x.mean()) * np.hanning(x.size)
    n = 16 * x.size
    mag = np.abs(np.fft.rfft(x, n))
    f = np.fft.rfftfreq(n, dt)
    band = np.flatnonzero((f >= f_lo) & (f <= f_hi))
    k = band[np.argmax(mag[band])]
    a, b, c = np.log(mag[k - 1 : k + 2])
    return f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])


def test_wheel_hop_and_body_bounce_frequencies():
    model, info = _low_damping_model()
    data = _settled(model, 1.0)
    dt = model.opt.timestep
    n = int(20.0 / dt)
    # kick the front-left hub (wheel hop) and the front of the body (front bounce)
    data.qvel[model.joint("fl_susp").dofadr[0]] += 0.05
    data.qvel[model.joint("rr_susp").dofadr[0]] += 0.05
    pitch_rate = 0.02 / info.wheelbase  # front corners up 0.02 m/s, rear axle still
    data.qvel[2] += 0.02 * -info.rear_axle_x / info.wheelbase
    data.qvel[4] -= pitch_rate
    hub = {c: model.site(f"{c}_hub_site").id for c in ("fl", "rr")}
    body = {c: model.site(f"{c}_body_site").id for c in ("fl", "rl")}
    rec = {k: np.zeros(n) for k in ("fl_hub", "rr_hub", "fl_body", "rl_body")}
    for k in range(n):
        mujoco.mj_step(model, data)
        rec["fl_hub"][k] = data.site_xpos[hub["fl"], 2] - data.site_xpos[body["fl"], 2]
        rec["rr_hub"][k] = data.site_xpos[hub["rr"], 2]
        rec["fl_body"][k] = data.site_xpos[body["fl"], 2]
        rec["rl_body"][k] = data.site_xpos[body["rl"], 2]
    qcs = info.quarter_cars()
    for key, i in (("fl_hub", 0), ("rr_hub", 3)):
        hop = np.sqrt((qcs[i].k_s + qcs[i].k_t) / qcs[i].m_u) / (2 * np.pi)
        assert _dominant_frequency(rec[key], dt, 6.0, 20.0) == pytest.approx(hop, rel=0.03)
    # body bounce of each corner, eq. 3.1 on its quarter car; front and rear decouple as the
    # pitch inertia is close to m_s·a·b (dynamic index 1.03), so each corner keeps its own
    for key, i in (("fl_body", 0), ("rl_body", 2)):
        qc = qcs[i]
        bounce = np.sqrt(qc.k_s * qc.k_t / (qc.k_s + qc.k_t) / qc.m_s) / (2 * np.pi)
        assert _dominant_frequency(rec[key], dt, 0.5, 4.0) == pytest.approx(bounce, rel=0.03)


#: Linear laws as (body gain, hub gain) of F_c = −c_a (g_s ż_s + g_u ż_u), docs/conventions.md,
#: "Signs".
LINEAR_LAWS = {"passive": (0.0, 0.0), "sh": (1.0, 0.0), "uns": (0.0, 1.0), "gh": (0.0, -1.0)}


def _heave_amplitudes(f_hz, controllers):
    """Measured CoG heave acceleration amplitude of each controller's run on a sine road,
    and the closed-loop linear 7-DOF car's, m/s²."""
    speed = 10.0  # m/s; wavelength v/f: 10, 5, 2 and 1 m
    amplitude = 0.003 if f_hz < 5 else 0.0015  # small: no lift-off, linear springs
    road = sine_road(speed / f_hz, amplitude)
    # the rigid tyre: on a road constant across, its wheel centre follows the sine as the
    # linear car's point contact does (the enveloping tyre would average it over 0.22 m)
    config = SimConfig(settle_s=1.0, tyre="rigid")
    runs = simulate_batch(road, speed * 3.6, controllers, config=config)
    model, info = build_car()
    open_loop = from_car(model, info)
    phasors = wheelbase_phasors(info, np.array([f_hz]), speed)
    measured, expected = [], []
    for name, run in zip(controllers, runs, strict=True):
        lin = with_velocity_feedback(open_loop, C_A, *LINEAR_LAWS[name])
        q = lin.response(np.array([f_hz]), phasors)[0]
        expected.append((2 * np.pi * f_hz) ** 2 * abs(q[0]) * amplitude)
        tr = run.trace
        # steady state: from 1.5 s after the rear axle is on the sine to the front axle
        # leaving it
        t_front_in = (road.scored_start_m - (tr.pos[0, 0] + info.front_axle_x)) / speed
        t0 = t_front_in + info.wheelbase / speed + 1.5
        t1 = t_front_in + 40.0 / speed
        periods = int((t1 - t0) * f_hz)
        sel = (tr.t >= t0) & (tr.t < t0 + periods / f_hz)
        t = tr.t[sel] - tr.acc_age_s  # accelerations are one physics step old
        basis = np.column_stack(
            [np.sin(2 * np.pi * f_hz * t), np.cos(2 * np.pi * f_hz * t), np.ones_like(t)]
        )
        coef, *_ = np.linalg.lstsq(basis, tr.a_z[sel], rcond=None)
        measured.append(np.hypot(coef[0], coef[1]))
    return np.array(measured), np.array(expected)


@pytest.mark.parametrize("f_hz", [1.0, 2.0, 5.0, 10.0])
def test_heave_response_to_a_sine_road_matches_the_linear_full_car(f_hz):
    (measured,), (expected,) = _heave_amplitudes(f_hz, ["passive"])
    assert measured == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("f_hz", [1.0, 2.0, 5.0, 10.0])
def test_active_laws_heave_response_matches_the_closed_loop_linear_full_car(f_hz):
    """Active SH, UNS and GH on the MuJoCo car against the 7-DOF car closed by the same law.

    The reference folds ``F_c`` into the linear car's damping matrix (no code of
    ``unsprung.control``); 5 % as for the passive car (the linear model's small-angle and
    no-lift-off idealisation; the 1 ms control step's half-step delay adds < 1 % at 10 Hz).
    Measured: within 1.9 %. A law with a wrong sign or a wrong sensed velocity moves the
    response by far more: at 1 and 2 Hz SH lowers the heave by 21 and 29 % against passive,
    GH raises it by 10 and 23 %.
    """
    laws = ["sh", "uns", "gh"]
    measured, expected = _heave_amplitudes(f_hz, laws)
    for name, m, e in zip(laws, measured, expected, strict=True):
        assert m == pytest.approx(e, rel=0.05), name


def test_corner_quarter_cars_share_out_the_sprung_mass():
    # Table 2.2 and the model file's literals: m_s = 1619.96 − 4·70 = 1339.96 kg in all, and
    # per corner the static load over g less the corner's 70 kg (69 above, 1 below the tyre)
    _, info = build_car()
    m_s = np.array([qc.m_s for qc in info.quarter_cars()])
    assert m_s.sum() == pytest.approx(1339.96, rel=1e-9)
    f_z0 = np.array([4895.24319, 4895.24319, 3050.66061, 3050.66061])  # N, the file's numbers
    np.testing.assert_allclose(m_s, f_z0 / 9.81 - 70.0, rtol=1e-8)


def test_roll_frequency_matches_the_7dof_car_with_the_same_roll_axis():
    """A roll kick of the car at rest (plain MuJoCo, its own flat ground) rings at the damped
    roll frequency of the 7-DOF car rolling about wheel-centre height (3 %).

    The tyres' lateral friction acts at the probes on the wheel centres, so the MuJoCo car
    rolls about an axis 0.31 m above the road, its CoG 0.24 m above that: measured 1.455 Hz
    against 1.475 Hz; the same linear car rolling about its CoG would give 1.589 Hz (9 %
    off), and a ground-level axis lower still.
    """
    model, info = build_car()
    data = _settled(model, 1.0)
    data.qvel[3] += 0.2  # roll rate, rad/s (free joint: body frame; at rest body = world)
    dt = model.opt.timestep
    roll = np.zeros(4000)
    for k in range(roll.size):
        mujoco.mj_step(model, data)
        qw, qx, qy, qz = data.qpos[3:7]
        roll[k] = np.arctan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
    r = roll - roll[-1000:].mean()
    up = np.nonzero((r[:-1] < 0) & (r[1:] >= 0))[0]
    measured = 1.0 / (np.mean(np.diff(up[:4])) * dt)  # the first three damped periods
    a, _ = from_car(model, info).state_matrices()
    values, vectors = np.linalg.eig(a)
    roll_mode = np.argmax(np.abs(vectors[2]) * (values.imag > 0))
    expected = values[roll_mode].imag / (2 * np.pi)
    assert 1.3 < expected < 1.7  # the roll mode, not another
    assert measured == pytest.approx(expected, rel=0.03)
