"""The full car's sensed signals and tyre loads against references that share no code with them.

- sensed ``zs_dot``, ``zu_dot`` and stroke velocity against the rigid-body kinematics of
  ``qpos``/``qvel`` (free-joint velocity, rotation, slide-joint rate), not the sensors;
- every semi-active law dissipates in the traces of a rough-road run: ``F_c·(ż_s − ż_u) ≤ 0``
  with the trace's velocities (sensor data, not the plant's sensed ``stroke_dot``);
- the trace's tyre loads against Newton's second law for the whole car, and each wheel's
  load formula against MuJoCo's own contact force (``mj_contactForce``).
"""

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from unsprung.car.config import SimConfig
from unsprung.car.plant import FullCarPlant
from unsprung.car.simulate import simulate, simulate_batch
from unsprung.car.vehicle import CORNERS, build_car
from unsprung.control import LAWS
from unsprung.road import load_road

SEMI_ACTIVE = sorted(n for n, spec in LAWS.items() if spec.kind == "semi-active")

# one worker for the module: its module fixtures are whole simulations, built once
pytestmark = pytest.mark.xdist_group("full_car_signals")


@pytest.fixture(scope="module")
def potholes():
    return load_road("gerotek_potholes")


def _kinematic_velocities(model, qpos, qvel):
    """World vertical velocity of each corner's body site and hub, from the joints alone."""
    rot = Rotation.from_quat(qpos[[4, 5, 6, 3]]).as_matrix()  # MuJoCo (w, x, y, z)
    v, w_local = qvel[0:3], qvel[3:6]  # free joint: linear in world, angular in body frame
    zs, zu, rate = [], [], []
    for c in CORNERS:
        r_body = model.site(f"{c}_body_site").pos
        joint = model.joint(f"{c}_susp")
        q, qd = qpos[joint.qposadr[0]], qvel[joint.dofadr[0]]
        r_hub = model.body(f"{c}_hub").pos + np.array([0.0, 0.0, q])  # slides along body z
        zs.append((v + rot @ np.cross(w_local, r_body))[2])
        zu.append((v + rot @ np.cross(w_local, r_hub) + rot[:, 2] * qd)[2])
        rate.append(rot[2, 2])
    return np.array(zs), np.array(zu), np.array(rate)


def test_sensed_velocities_are_the_rigid_body_kinematics(potholes):
    model, info = build_car(potholes)
    plant = FullCarPlant(model, info, [potholes], [60 / 3.6], SimConfig())
    rng = np.random.default_rng(7)
    worst = {"zs": 0.0, "zu": 0.0, "stroke": 0.0}
    largest = 0.0
    for k in range(3000):  # 3 s at 60 km/h: into the potholes
        if k % 20 == 0:
            plant.drive()
        plant.ctrl[:, plant._a_damper] = rng.uniform(-800, 800, 4)  # stir the suspension
        plant.step_physics()  # patches, mj_step, sensors from the state (car.kinematics)
        if k % 100 == 99:
            s = plant.sense()
            zs, zu, cos_tilt = _kinematic_velocities(model, plant.qpos[0], plant.qvel[0])
            worst["zs"] = max(worst["zs"], np.abs(s.zs_dot[0] - zs).max())
            worst["zu"] = max(worst["zu"], np.abs(s.zu_dot[0] - zu).max())
            # the hub slides along the body's z axis: ż_s − ż_u = cos(tilt)·(extension rate)
            # plus ω × (a few cm of stroke); pitch and roll stay below 0.05 rad here, so the
            # two agree to 1.3e-3 of the rate plus 1e-4 m/s
            gap = np.abs(s.stroke_dot[0] - (zs - zu)) - 1.3e-3 * np.abs(zs - zu)
            worst["stroke"] = max(worst["stroke"], gap.max())
            largest = max(largest, np.abs(zs - zu).max())
    assert largest > 0.3  # the check saw the suspension working, m/s
    # the sensors read the same state: equal to rounding
    assert worst["zs"] < 1e-9
    assert worst["zu"] < 1e-9
    assert worst["stroke"] < 1e-4


@pytest.fixture(scope="module")
def pothole_stretch(potholes):
    """36 m of the potholes road from 25 m: single-track potholes at 30, 50 and 60 m and
    one across both tracks at 40 m, every wheel dropping into one (a quarter of the road's
    length, so a quarter of the steps)."""
    return potholes.window(25.0, 36.0)


@pytest.fixture(scope="module")
def passive_run(pothole_stretch):
    return simulate(pothole_stretch, 10.0, "passive")


def test_tyre_loads_balance_the_car_by_newtons_second_law(passive_run):
    """Σ (F_z − F_z0) = m_s·a_z,cog + Σ m_u·z̈_u + Σ m_below·z̈_below: vertical momentum.

    The only vertical forces on the car are gravity and the ground. The 1 kg below each
    tyre spring is left out (≤ 1 kg·(g + its acceleration) per wheel), as are the slide
    joints' tilt (pitch < 0.05 rad of a few hundred N of drive force); both are under 2 %
    of the dynamic load's RMS, which a tyre load scaled by even 5 % exceeds.
    """
    tr, info = passive_run.trace, passive_run.info
    load = (tr.f_z - info.f_z0).sum(axis=1)
    # accelerations are one physics step old: row k + 1 holds the accelerations at
    # t_(k+1) − acc_age_s, where the load is interpolated between rows k and k + 1 (the
    # midpoint at the default 0.5 ms step under a 1 ms record: second order in the step)
    share = tr.acc_age_s / tr.dt
    assert 0.0 < share <= 1.0
    load = load[1:] - share * (load[1:] - load[:-1])
    inertia = info.sprung_mass * tr.a_z[1:] + (info.m_u * tr.zu_ddot[1:]).sum(axis=1)
    sl = tr.scored
    rms_load = np.sqrt(np.mean(load[sl] ** 2))
    rms_gap = np.sqrt(np.mean((load - inertia)[sl] ** 2))
    assert rms_load > 1000.0  # N: the potholes load the tyres
    assert rms_gap < 0.02 * rms_load


def test_kpis_score_the_cog_and_the_tyre_loads_over_the_scored_rows(passive_run):
    """a_peak is max |a_z| of the CoG over the scored rows, σ_Fz eq. 2.16 over the same rows
    with each wheel's own static load: both written out here, equal to rounding."""
    tr, info, kpis = passive_run.trace, passive_run.info, passive_run.kpis
    sl = tr.scored
    assert 0 < sl.start < sl.stop < tr.t.size  # lead-in and run-out are left out
    assert kpis["a_peak"] == pytest.approx(np.abs(tr.a_z[sl]).max(), rel=1e-12)
    per_wheel = np.sqrt(np.mean(((tr.f_z[sl] - info.f_z0) / info.f_z0) ** 2, axis=0))
    assert kpis["sigma_fz"] == pytest.approx(per_wheel.mean(), rel=1e-9)
    for c, value in zip(CORNERS, per_wheel, strict=True):
        assert kpis[f"sigma_fz_{c}"] == pytest.approx(value, rel=1e-9)


def test_trace_stroke_velocity_is_the_body_less_the_hub(passive_run):
    # the trace's stroke_dot (joint rates) against its velocity sensors. The hub slides along
    # the body's z axis: over the whole run pitch and roll reach 0.054 rad, so the two differ
    # by 1.5e-3 of the rate plus tilt × body rate × stroke (≤ 0.054 × 1 rad/s × 0.1 m): 3e-3
    # relative and 0.01 m/s bound it; a sign error is off by twice the rate (> 0.2 m/s)
    tr = passive_run.trace
    relative = tr.zs_dot - tr.zu_dot
    assert np.abs(relative).max() > 0.1
    assert np.all(np.abs(tr.stroke_dot - relative) < 3e-3 * np.abs(relative) + 0.01)


def test_sensed_accelerations_of_a_car_rolling_on_a_flat_road_are_zero():
    # world vertical accelerations, gravity removed: a car at steady speed on a flat road has
    # none (the accelerometers read +g; forgetting to remove it leaves 9.81 m/s²)
    road = load_road("flat")
    model, info = build_car(road)
    plant = FullCarPlant(model, info, [road], [36 / 3.6], SimConfig())
    for k in range(1000):
        if k % 20 == 0:
            plant.drive()
        plant.step_physics()
    s = plant.sense()
    assert np.abs(s.zs_ddot).max() < 0.05
    assert np.abs(s.zu_ddot).max() < 0.05


def test_each_tyre_load_is_the_contact_force_on_its_wheel():
    """Per wheel, ``CarInfo.tyre_load`` against the normal force MuJoCo's contact puts on
    that wheel's probe, while the hubs ring after a kick (wheel hop, 11 Hz).

    The car rests on its own flat ground in plain MuJoCo. The tread below the tyre spring
    (1 kg) is held by a stiff contact, so the two differ by 1 kg times its acceleration:
    well under 2 % of the dynamic load, which is several hundred N here. Stepped with
    MuJoCo's implicit integrator at 1 ms, and the contacts at 2 ms: in plain MuJoCo, RK4
    (the car's) lets the 1 kg tread ring on its contact at several hundred hertz, and the
    model's softer 8 ms contact lets the kicked treads hop off the ground (the gap 26 % of
    the dynamic load on the front left, measured), neither of which the car sees, since its
    treads are seated on their patches every step (FullCarPlant.update_patches). The formula
    is the tyre spring's and does not depend on the contact.
    """
    model, info = build_car()
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    model.opt.timestep = 1e-3
    model.pair_solref[:, 0] = 0.002
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for _ in range(2000):  # settle 2 s
        mujoco.mj_step(model, data)
    kicks = {"fl": 0.3, "fr": -0.2, "rl": 0.25, "rr": -0.3}  # m/s on each hub
    for c, dv in kicks.items():
        data.qvel[model.joint(f"{c}_susp").dofadr[0]] += dv
    probe = {model.geom(f"{c}_probe").id: i for i, c in enumerate(CORNERS)}
    q_tyre = [model.joint(f"{c}_tyre").qposadr[0] for c in CORNERS]
    v_tyre = [model.joint(f"{c}_tyre").dofadr[0] for c in CORNERS]
    formula, contact = [], []
    force = np.zeros(6)
    for _ in range(300):
        mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)  # contact forces of the state the formula reads
        normal = np.zeros(4)
        for j in range(data.ncon):
            con = data.contact[j]
            corner = probe.get(con.geom1, probe.get(con.geom2))
            if corner is not None:
                mujoco.mj_contactForce(model, data, j, force)
                normal[corner] += force[0] * con.frame[2]  # normal along the frame's x axis
        contact.append(normal)
        formula.append(info.tyre_load(data.qpos[q_tyre], data.qvel[v_tyre]))
    contact, formula = np.array(contact), np.array(formula)
    dynamic = contact - info.f_z0
    assert np.all(np.abs(dynamic).max(axis=0) > 300.0)  # every wheel's load moved, N
    gap = np.sqrt(np.mean((formula - contact) ** 2, axis=0))
    rms = np.sqrt(np.mean(dynamic**2, axis=0))
    assert np.all(gap < 0.02 * rms), (gap, rms)


def test_traction_control_shares_the_demand_by_load_and_holds_an_airborne_wheel():
    """share_torque against the law written out: wheel i gets T·F_z,i / ΣF_z less
    k_ω (ω_i − v_i / R), k_ω = 2π · 20 Hz · 1.3 kg·m² (the wheel's real spin inertia,
    models/iwm_car.xml); a wheel with no load gets only the feedback that brings it back to
    its rolling speed."""
    model, info = build_car()
    plant = FullCarPlant(model, info, [load_road("flat")], [60 / 3.6], SimConfig())
    plant._drive_torque[:] = 400.0  # N·m, the car's demand
    rl = CORNERS.index("rl")
    plant.qpos[0, plant._q_tyre[rl]] = info.tyre_hang_q[rl]  # rl in the air: no load
    plant.qvel[0, plant._v_tyre[rl]] = 0.0
    spin = plant._v_spin
    v = plant.sensordata[0, plant._i_hub_vx]
    plant.qvel[0, spin[rl]] *= 1.03  # rl spun 3 % above its rolling speed
    plant.share_torque()
    f_z = info.tyre_load(plant.qpos[0, plant._q_tyre], plant.qvel[0, plant._v_tyre])
    assert f_z[rl] == 0.0 and np.all(f_z[[0, 1, 3]] > 1000.0)
    omega = plant.qvel[0, spin] * (0.02 / 0.31)  # real wheel speed from the probe's (r_p / R)
    k_w = 2 * np.pi * 20.0 * 1.3
    expected = 400.0 * f_z / f_z.sum() - k_w * (omega - v / 0.31)
    np.testing.assert_allclose(plant.ctrl[0, plant._a_motor], expected, rtol=1e-4, atol=1e-3)
    assert plant.ctrl[0, plant._a_motor[rl]] < -10.0  # braked back towards rolling speed


def test_a_landing_tread_carries_its_load_at_the_step_it_lands():
    """No step starts with a tread inside its ground patch and no load. Every step of 4 s on
    the fatigue road at 60 km/h (wheels leave the ground a third of the time there): after
    the treads are seated for the next step, each is on its patch (within the seating depth,
    1 µm) with the tyre's load, or above it and hanging with none; a probe that ended its
    step inside the next patch (a wheel landing, or the road rising into a tread) has been
    raised onto it — the load does not wait a step for the contact to push the tread up."""
    fatigue = load_road("gerotek_fatigue")
    model, info = build_car()
    plant = FullCarPlant(model, info, [fatigue], [60 / 3.6], SimConfig())
    landings, hung = 0, np.zeros(4, dtype=bool)
    for k in range(4000):
        if k % 20 == 0:
            plant.drive()
        plant.share_torque()
        plant.batch.step(stage=plant._step_stage)  # step_physics, one piece at a time
        plant._refresh_sensors()
        q_before = plant.qpos[0, plant._q_tyre].copy()
        plant.update_patches()  # the next step's patches, treads seated on them
        plan = (plant._patch_step - 1) % plant._plan_steps  # 1: the enveloping tyre
        normal, offset = plant._plan_normal[plan, 0], plant._plan_offset[plan, 0]
        probe = plant.sensordata[0, plant._i_wheel_pos]  # the probes, treads seated
        gap = (normal * probe).sum(-1) - offset
        along = normal @ plant._state_sensors.chassis_z[0]  # the tread slides along chassis z
        q = plant.qpos[0, plant._q_tyre]
        gap_before = gap - (q - q_before) * along  # where the step left them
        f_z = info.tyre_load(q, plant.qvel[0, plant._v_tyre])
        assert np.all(gap >= -1.01e-6), (k, gap_before, gap)  # none left inside its patch
        # above its patch: no load (on it, the load may still be zero where the tyre's
        # damper cancels its spring as the hub rises: the ground cannot pull)
        assert np.all(f_z[gap > 0.0] == 0.0), (k, gap, f_z)
        landings += int(np.sum((gap_before < -1e-4) & hung & (f_z > 0.0)))
        hung = f_z == 0.0
    assert landings >= 20  # wheels did land here, from the air to 0.1 mm or more inside


def test_the_seats_accelerometers_are_the_rigid_bodys_kinematics(passive_run):
    # A seat's vertical reading against the CoG's world vertical acceleration plus the
    # body's angular accelerations times the seat's offsets (written here from the model
    # file: driver x −0.443, y +0.37 m; rear x −1.243, y −0.37 m from the sprung CoG):
    # z_seat ≈ a_z + α_roll·y − α_pitch·x for small angles (a point ahead, +x, falls as
    # the body pitches about +y). What the small-angle form leaves out — the tilt's share
    # of gravity g(1 − cos θ) ≤ 9.81·0.054²/2 = 0.014 m/s², the centripetal ω²r ≤ 1² × 1.3
    # m/s² only at the peaks, the forward acceleration × tilt — stays under 4 % of the
    # signal's RMS; a seat on the wrong side or a wrong column is off by tens of per cent
    tr = passive_run.trace
    sl = tr.scored
    alpha = np.gradient(tr.body_rate, tr.dt, axis=0)[sl]
    for k, (x_s, y_s) in enumerate(((-0.442912, 0.37), (-1.242912, -0.37))):
        expected = tr.a_z[sl] + alpha[:, 0] * y_s - alpha[:, 1] * x_s
        got = tr.seat_acc[sl, k, 2]
        rms = np.sqrt(np.mean(expected**2))
        assert rms > 0.3  # the potholes move the seats
        assert np.sqrt(np.mean((got - expected) ** 2)) < 0.04 * rms, k
    # and the KPIs score them: the driver's z aw is the Wk-weighted RMS of that signal over
    # the scored rows, the weighting run over the whole record from rest
    from unsprung.metrics.kpi import aw
    from unsprung.metrics.weighting import apply_weighting

    fs = 1.0 / tr.dt
    z_w = apply_weighting(tr.seat_acc[:, 0, 2], fs, "wk")[sl]
    assert passive_run.kpis["seat_driver_z_aw"] == pytest.approx(float(aw(z_w)), rel=1e-9)
    # pitch is the rotation about y, the body rate's second component, weighted by We
    pitch_w = apply_weighting(np.gradient(tr.body_rate[:, 1], tr.dt), fs, "we")[sl]
    assert passive_run.kpis["seat_rear_pitch_aw"] == pytest.approx(float(aw(pitch_w)), rel=1e-9)
    # the driver's absorbed power and the rear seat's shock dose are of the same signals
    # (ISO 2631-5 of the scored rows alone: its day is the record repeated)
    from unsprung.metrics.absorbed_power import absorbed_power_vertical
    from unsprung.metrics.iso2631_5 import shock_dose

    power = absorbed_power_vertical(tr.seat_acc[:, 0, 2], fs, scored=sl)
    assert passive_run.kpis["seat_driver_absorbed_power"] == pytest.approx(power, rel=1e-9)
    rear = shock_dose({a: tr.seat_acc[sl, 1, i] for i, a in enumerate("xyz")}, fs, about_rest=True)
    assert passive_run.kpis["seat_rear_sed_8h"] == pytest.approx(rear.s_ed, rel=1e-9)
    assert passive_run.kpis["seat_rear_shock_dz"] == pytest.approx(rear.dose["z"], rel=1e-9)


# the ten semi-active laws' runs last: a failure in the cheaper tests above stops a run
# (pytest -x, as the mutation runner uses it) before this fixture is built
@pytest.fixture(scope="module")
def semi_active_runs(pothole_stretch):
    runs = simulate_batch(pothole_stretch, 10.0, SEMI_ACTIVE)
    return dict(zip(SEMI_ACTIVE, runs, strict=True))


def test_there_are_semi_active_laws_to_check():
    assert len(SEMI_ACTIVE) >= 8


@pytest.mark.parametrize("name", SEMI_ACTIVE)
def test_semi_active_forces_dissipate_in_the_trace(semi_active_runs, name):
    run = semi_active_runs[name]
    tr = run.trace
    assert run.ok
    stroke_velocity = tr.zs_dot - tr.zu_dot  # from the velocity sensors
    # the force of row k was computed from the state recorded at row k − 1
    power = tr.f_c[1:] * stroke_velocity[:-1]
    assert np.abs(tr.f_c).max() > 300.0  # the law does act, N
    # ≤ 1e-3 W: the trace holds forces and velocities in single precision (7 digits of
    # ~1 kN and ~1 m/s); a law pushing with the stroke gives hundreds of W
    assert power.max() < 1e-3
