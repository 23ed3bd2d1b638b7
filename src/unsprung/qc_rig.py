"""The MuJoCo quarter-car rig (``models/quarter_car.xml``), stepped by the shared loop.

One batch holds one simulation per controller; every controller sees the same road input.
Parameters live in the MJCF file; a :class:`~unsprung.quarter_car.QuarterCar` given here
is written into the model through ``MjSpec`` (masses, stiffnesses, damping and the
equilibrium ``springref``), and :func:`rig_parameters` reads them back from the compiled
model, so the model is the one source of truth.

The rig integrates with RK4 at the road input's step (default 1 ms) and the controllers
run once per step with the force held over the step (a sampled-data controller: on average
the force lags the state by half a step). The rig equals the continuous analytic model with
that half-step delay to within 0.1 % up to 12 Hz; UNS is delay-sensitive — 0.5 ms moves its
sprung-acceleration response by up to 6 % near and above wheel hop — so the verification
against the continuous model runs the rig at a 0.25 ms step.

Sensing is ideal: velocities and displacements are those of the current state;
accelerations are those of the last physics step (an accelerometer sample 1 ms old), since
the acceleration of the coming step depends on the force being computed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import mujoco.batch
import numpy as np

from unsprung import kpi
from unsprung.control.controllers import Controller
from unsprung.control.registry import build_controller
from unsprung.control.state import CornerState
from unsprung.errors import SimulationError
from unsprung.loop import assign, run_closed_loop
from unsprung.qc_inputs import RoadInput
from unsprung.quarter_car import IWM, QuarterCar, check_stable, linear_gains, state_space
from unsprung.resources import models_dir

GRAVITY = 9.81


def rig_model(qc: QuarterCar = IWM, timestep: float | None = None) -> mujoco.MjModel:
    """Compile ``models/quarter_car.xml`` with the parameters of ``qc`` (and ``timestep``, s)."""
    spec = mujoco.MjSpec.from_file(str(models_dir() / "quarter_car.xml"))
    if timestep is not None:
        spec.option.timestep = timestep
    g = -spec.option.gravity[2]
    spec.body("hub").mass = qc.m_u
    spec.body("body").mass = qc.m_s
    tyre, susp = spec.joint("tyre"), spec.joint("susp")
    tyre.stiffness[0] = qc.k_t
    tyre.damping[0] = qc.c_t
    tyre.springref = (qc.m_s + qc.m_u) * g / qc.k_t
    susp.stiffness[0] = qc.k_s
    susp.damping[0] = qc.c_s
    susp.springref = qc.m_s * g / qc.k_s
    return spec.compile()


def rig_parameters(model: mujoco.MjModel, c_a: float = IWM.c_a) -> QuarterCar:
    """Read the quarter car back from a compiled rig model."""
    tyre, susp = model.joint("tyre"), model.joint("susp")
    return QuarterCar(
        m_s=float(model.body("body").mass[0]),
        m_u=float(model.body("hub").mass[0]),
        k_s=float(susp.stiffness[0]),
        c_s=float(model.dof_damping[susp.dofadr[0]]),
        k_t=float(tyre.stiffness[0]),
        c_t=float(model.dof_damping[tyre.dofadr[0]]),
        c_a=c_a,
    )


@dataclass
class QCTrace:
    """Recorded signals, arrays ``(n_steps, n_sim)`` sampled every physics step."""

    t: np.ndarray
    z_r: np.ndarray
    z_s: np.ndarray
    z_u: np.ndarray
    zs_dot: np.ndarray
    zu_dot: np.ndarray
    zs_ddot: np.ndarray
    zu_ddot: np.ndarray
    f_c: np.ndarray
    f_z: np.ndarray
    mode: np.ndarray
    f_est: np.ndarray


class QuarterCarRig:
    """Plant of the shared loop: ``n_sim`` quarter cars on one road input."""

    n_corner = 1

    def __init__(self, model: mujoco.MjModel, road: RoadInput, n_sim: int, c_a: float):
        if abs(model.opt.timestep - road.dt) > 1e-12:
            raise ValueError(f"road input dt {road.dt} s differs from the model's timestep")
        self.model = model
        self.road = road
        self.n_sim = n_sim
        self.dt_control = model.opt.timestep
        self.params = rig_parameters(model, c_a)
        self.static_tyre_load = (self.params.m_s + self.params.m_u) * -model.opt.gravity[2]
        self.batch = mujoco.batch.Batch(model, n_sim, nthread=1)
        self.batch.reset()
        self.qpos = self.batch.bind("qpos")
        self.qvel = self.batch.bind("qvel")
        self.qacc = self.batch.bind("qacc")
        self.ctrl = self.batch.bind("ctrl")
        self.state = CornerState.zeros(n_sim, 1)
        self._i_tyre = model.joint("tyre").qposadr[0]
        self._i_susp = model.joint("susp").qposadr[0]
        self._a_damper = model.actuator("damper_act").id
        self._a_road = model.actuator("road_act").id
        n = road.n_steps
        shape = (n, n_sim)
        self.trace = QCTrace(
            t=(np.arange(n) + 1) * road.dt,
            z_r=np.broadcast_to(road.z_r[:, None], shape),
            **{
                k: np.zeros(shape)
                for k in ("z_s", "z_u", "zs_dot", "zu_dot", "zs_ddot", "zu_ddot", "f_c", "f_z")
            },
            mode=np.zeros(shape, dtype=np.int8),
            f_est=np.full(shape, np.nan),
        )
        self.groups = []

    def sense(self) -> CornerState:
        s, it, isu = self.state, self._i_tyre, self._i_susp
        s.zu_dot[:, 0] = self.qvel[:, it]
        s.stroke_dot[:, 0] = self.qvel[:, isu]
        s.zs_dot[:, 0] = s.zu_dot[:, 0] + s.stroke_dot[:, 0]
        s.zu_ddot[:, 0] = self.qacc[:, it]
        s.zs_ddot[:, 0] = self.qacc[:, it] + self.qacc[:, isu]
        s.stroke[:, 0] = self.qpos[:, isu]  # equilibrium is qpos = 0 (springref)
        s.tyre_defl[:, 0] = self.qpos[:, it] - self._z_r_now
        return s

    def actuate(self, f_c: np.ndarray) -> None:
        self.ctrl[:, self._a_damper] = f_c[:, 0]
        self._f_c = f_c

    def advance(self, k: int) -> None:
        p, road = self.params, self.road
        self.ctrl[:, self._a_road] = p.k_t * road.z_r[k] + p.c_t * road.zr_dot[k]
        self.batch.step()
        tr, it, isu = self.trace, self._i_tyre, self._i_susp
        tr.z_u[k] = self.qpos[:, it]
        tr.z_s[k] = self.qpos[:, it] + self.qpos[:, isu]
        tr.zu_dot[k] = self.qvel[:, it]
        tr.zs_dot[k] = self.qvel[:, it] + self.qvel[:, isu]
        tr.zu_ddot[k] = self.qacc[:, it]
        tr.zs_ddot[k] = self.qacc[:, it] + self.qacc[:, isu]
        tr.f_c[k] = self._f_c[:, 0]
        # road height at the end of the step, between the two midpoint samples (O(dt²))
        z_r_end = 0.5 * (road.z_r[k] + road.z_r[min(k + 1, road.n_steps - 1)])
        tr.f_z[k] = self.static_tyre_load - p.k_t * (tr.z_u[k] - z_r_end)
        for g in self.groups:
            tr.mode[k, g.rows] = g.controller.mode[:, 0]
            tr.f_est[k, g.rows] = g.controller.f_est[:, 0]
        self._z_r_now = z_r_end
        if not np.all(np.isfinite(tr.z_s[k])):
            bad = int(np.flatnonzero(~np.isfinite(tr.z_s[k]))[0])
            raise SimulationError("state is not finite (NaN or inf)", (k + 1) * road.dt, bad)

    def set_initial_state(self, x0: tuple[float, float, float, float]) -> None:
        """Start every simulation from ``(stroke, ż_s, z_u − z_r, ż_u)`` off equilibrium."""
        stroke, zs_dot, tyre_defl, zu_dot = x0
        self.qpos[:, self._i_susp] = stroke
        self.qpos[:, self._i_tyre] = tyre_defl + self.road.z_r[0]
        self.qvel[:, self._i_tyre] = zu_dot
        self.qvel[:, self._i_susp] = zs_dot - zu_dot

    def run(self, groups) -> QCTrace:
        self.groups = groups
        self._z_r_now = 0.0
        run_closed_loop(self, groups, self.road.n_steps)
        return self.trace


def check_linear_stability(controller: Controller, qc: QuarterCar) -> None:
    """For a linear law, refuse a closed loop that is unstable (with the eigenvalue)."""
    try:
        g_s, g_u = linear_gains(controller.name, qc.c_a, controller.params.get("alpha", 0.5))
    except ValueError:
        return
    check_stable(state_space(qc, g_s, g_u)[0], f"quarter car with {controller.name}")


def simulate_quarter_car(
    names: Sequence[str],
    road: RoadInput,
    qc: QuarterCar = IWM,
    overrides: dict[str, dict] | None = None,
    x0: tuple[float, float, float, float] | None = None,
) -> tuple[QCTrace, list[Controller]]:
    """Run each named controller on the rig over ``road``, all in one batch.

    ``x0`` optionally starts every car off equilibrium (stroke m, ż_s m/s, tyre deflection
    m, ż_u m/s). Returns the trace (column ``i`` is ``names[i]``) and the controllers.
    """
    model = rig_model(qc, timestep=road.dt)
    params = rig_parameters(model, qc.c_a)
    overrides = overrides or {}
    controllers = [build_controller(n, [params], **overrides.get(n, {})) for n in names]
    for c in controllers:
        check_linear_stability(c, params)
    rig = QuarterCarRig(model, road, len(controllers), qc.c_a)
    if x0 is not None:
        rig.set_initial_state(x0)
    return rig.run(assign(controllers)), controllers


def qc_kpis(trace: QCTrace, road: RoadInput, static_load: float, weighting="zuo-nayfeh"):
    """Table 5.1/5.2 KPIs per simulation: a_peak, VDV_v, VDV_ms, msdv, σ_Fz, e_c.

    ``sigma_fz`` is eq. 2.16 (dimensionless); ``sigma_fz_n`` the standard deviation of the
    tyre load in N, the unit the thesis's quarter-car tables print.
    """
    fs = 1.0 / road.dt
    sl = road.scored
    out = []
    for i in range(trace.z_s.shape[1]):
        row = kpi.ride_comfort(trace.zs_ddot[sl, i], fs, weighting)
        f_z = trace.f_z[sl, i]
        row["sigma_fz"] = kpi.sigma_fz(f_z, static_load).mean
        row["sigma_fz_n"] = float(np.std(f_z))
        row["e_c"] = kpi.control_effort(trace.f_c[sl, i]).mean
        out.append(row)
    return out
