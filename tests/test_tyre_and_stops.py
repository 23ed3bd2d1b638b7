"""The tyre load, the rim and the suspension stops of the full car (docs/physics.md).

- the bump and rebound stops and the rim's bottoming against the curves the model file
  documents, in plain MuJoCo;
- F_z ≥ 0, stop counts;
- the KPIs of a rough-road run at the 1 ms step against the same run at 0.25 ms.
"""

import mujoco
import numpy as np
import pytest

from unsprung.car.config import SimConfig
from unsprung.car.simulate import simulate, simulate_batch
from unsprung.car.trace import stop_contacts
from unsprung.car.vehicle import build_car
from unsprung.road import load_road

#: models/iwm_car.xml's documented stop curves F(δ) = a δ + b δ² + c δ³ (δ overtravel, m),
#: and where they engage (hub travel up from static, m), written out here.
BUMP = (0.08, 20e3, 2e6, 4e8)
REBOUND = (-0.10, 50e3, 3e6, 6e8)
#: The rim: 205/55 R16, section height 0.55 · 205 = 112.75 mm less the 17.5 mm J flange and
#: 20 mm of rubber crushed under it: bottoming from 75.25 mm of deflection of the free tyre,
#: a cubic c·x³ past it with c = 2.5e9 N/m³; the tyre's own spring 300 kN/m.
RIM_DEFLECTION, RIM_C, K_T = 0.11275 - 0.0175 - 0.020, 2.5e9, 300e3


def _curve(delta, a, b, c):
    return a * delta + b * delta**2 + c * delta**3


def test_stops_push_back_along_their_documented_curves():
    """The front-left hub driven into its bump stop and its rebound stop at 6 m/s, from 10 mm
    short of each (the car on its own flat ground, plain MuJoCo); at every step the joint's
    spring force less the suspension spring is the stop's force."""
    model, info = build_car()
    data = mujoco.MjData(model)
    joint = model.joint("fl_susp")
    iq, iv = joint.qposadr[0], joint.dofadr[0]
    k_s, q_ref = model.jnt_stiffness[joint.id], model.qpos_spring[iq]
    seen = {"bump": 0.0, "rebound": 0.0}
    for side, q0, v0 in (("bump", BUMP[0] - 0.01, 6.0), ("rebound", REBOUND[0] + 0.01, -6.0)):
        mujoco.mj_resetData(model, data)
        data.qpos[iq] = q0
        data.qvel[iv] = v0
        for _ in range(60):
            mujoco.mj_step(model, data)
            mujoco.mj_forward(model, data)
            q = data.qpos[iq]
            stop = data.qfrc_spring[iv] + k_s * (q - q_ref)  # force on the hub, up positive
            if q > BUMP[0]:
                expected = -_curve(q - BUMP[0], *BUMP[1:])
            elif q < REBOUND[0]:
                expected = _curve(REBOUND[0] - q, *REBOUND[1:])
            else:
                expected = 0.0
            assert stop == pytest.approx(expected, rel=1e-9, abs=1e-6)
            seen[side] = max(seen[side], abs(stop))
    assert seen["bump"] > 5e3 and seen["rebound"] > 5e3  # both stops were driven well in, N
    np.testing.assert_allclose(info.bump_stop_m, BUMP[0])
    np.testing.assert_allclose(info.rebound_stop_m, REBOUND[0])


def test_a_tyre_pressed_past_its_rim_pushes_back_along_the_documented_curve():
    """The front-left and rear-left treads pressed into their tyres from 5 mm short of the rim
    to 25 mm past it (plain MuJoCo, the car on its own flat ground): the tyre joint's passive
    force is the tyre spring plus the rim's cubic from the documented deflection of the free
    tyre (free: where the tyre carries only the 1 kg below it, F_z0/k_t from static)."""
    model, info = build_car()
    data = mujoco.MjData(model)
    for c, f_z0 in (("fl", 4895.24), ("rl", 3050.66)):  # static loads, models/iwm_car.xml
        joint = model.joint(f"{c}_tyre")
        iq, iv = joint.qposadr[0], joint.dofadr[0]
        q_ref = model.qpos_spring[iq]
        free_q = -f_z0 / K_T  # the tyre's free (unloaded) position, from static
        for deflection in np.linspace(RIM_DEFLECTION - 0.005, RIM_DEFLECTION + 0.025, 13):
            mujoco.mj_resetData(model, data)
            data.qpos[iq] = free_q + deflection
            mujoco.mj_forward(model, data)
            rim = -data.qfrc_spring[iv] - K_T * (data.qpos[iq] - q_ref)  # pushing the tread down
            x = max(deflection - RIM_DEFLECTION, 0.0)
            assert rim == pytest.approx(RIM_C * x**3, rel=1e-3, abs=0.5), (c, deflection)
        # the load the code reads back includes it: 20 kN past the rim by 20 mm (0.01 N of
        # rounding in the static loads written above)
        q = np.zeros(4)
        q[["fl", "fr", "rl", "rr"].index(c)] = free_q + RIM_DEFLECTION + 0.02
        load = info.tyre_load(q, np.zeros(4))[["fl", "fr", "rl", "rr"].index(c)]
        assert load == pytest.approx(K_T * (RIM_DEFLECTION + 0.02) + RIM_C * 0.02**3, abs=1.0)


def test_stop_contacts_count_engagements_and_the_deepest_overtravel():
    _, info = build_car()
    travel = np.zeros((8, 4))
    travel[2:4, 0] = [0.085, 0.09]  # one bump hit on fl, 10 mm deep
    travel[6, 0] = 0.081  # a second one
    travel[1:3, 3] = [-0.10, -0.115]  # rr at the rebound stop (0 mm: free), then 15 mm past
    hits, deepest = stop_contacts(travel, info)
    assert hits == 3
    assert deepest == pytest.approx(0.015)
    assert stop_contacts(np.zeros((5, 4)), info) == (0, 0.0)


def test_tyre_load_is_never_negative_and_the_stops_are_counted():
    run = simulate(load_road("gerotek_fatigue"), 60.0, "passive")
    tr = run.trace
    assert tr.f_z.min() >= 0.0
    assert tr.liftoff.any()  # the wheels do leave the ground here: zero load, not negative
    assert run.kpis["stop_hits"] > 0
    assert run.kpis["overtravel_max_m"] > 0.0


def test_rough_road_kpis_converge_in_the_time_step():
    """gerotek_potholes at 60 km/h, passive, at the 1 ms step against 0.25 ms: VDV_v and σ_Fz
    within 0.5 %, a_peak within 1.5 % — the tolerances of scripts/timestep_convergence.py
    against its extrapolated limit, which the 0.25 ms run is within a fifth of the 1 ms
    run's error of (a first-order error of the 1 ms step would show as 4 / 3 of its gap to
    the 0.25 ms run, and already broke 1 % on this road)."""
    road = load_road("gerotek_potholes")
    (coarse,) = simulate_batch(road, 60.0, ["passive"])
    (fine,) = simulate_batch(road, 60.0, ["passive"], config=SimConfig().at_timestep(2.5e-4))
    for key, tol in (("vdv_v", 5e-3), ("sigma_fz", 5e-3), ("a_peak", 1.5e-2)):
        assert coarse.kpis[key] == pytest.approx(fine.kpis[key], rel=tol), key
    # the finer physics under the same 1 kHz control step: the same record, row for row
    assert fine.trace.dt == pytest.approx(1e-3, rel=1e-12)
    assert fine.trace.t.size == coarse.trace.t.size


@pytest.mark.parametrize(
    ("step", "every"),
    [(1e-3, (1, 20, 100)), (5e-4, (2, 20, 100)), (2.5e-4, (4, 20, 100)), (2e-3, (1, 10, 50))],
)
def test_a_finer_step_keeps_the_control_step_in_time(step, every):
    """At a finer physics step the control step stays 1 ms (whole physics steps of it), and
    the driver (every 20 control steps, 50 Hz) and checks (10 Hz) with it; at a coarser one
    the control runs every physics step and the driver and checks keep their rates in
    time. A law sampled at the physics rate would hold its force half a step late, an error
    that halves with the step: the controller's sampling, not the integration."""
    cfg = SimConfig().at_timestep(step)
    assert cfg.timestep == step
    assert (cfg.control_every, cfg.driver_every, cfg.check_every) == every
    assert cfg.control_dt * cfg.driver_every == pytest.approx(0.02)


def test_a_hanging_tread_carries_exactly_nothing_even_as_recorded():
    """The tread of a wheel in the air hangs at q = −F_z0/k_t, where the load is zero; the
    record keeps q in single precision (2e-9 m there), so a hanging tread may read a few
    nanometres off: still exactly 0 N, while a micrometre of real deflection is 0.3 N."""
    _, info = build_car()
    hang = info.tyre_hang_q
    for off in (0.0, 5e-9, -5e-9):
        assert np.all(info.tyre_load(hang + off, np.zeros(4)) == 0.0), off
    recorded = hang.astype(np.float32).astype(float)
    assert np.all(info.tyre_load(recorded, np.zeros(4)) == 0.0)
    np.testing.assert_allclose(info.tyre_load(hang + 1e-6, np.zeros(4)), 0.3, rtol=1e-6)
