"""The car's position and velocity sensors, computed from the state.

Why: the ground patches and the treads are moved between physics steps, and a
``mujoco.batch`` step that is asked for the forward stages at its new state
(``mjSTAGE_VEL``) computes them twice — once at the end of the step and again at the
start of the next, because the patch poses it was computed with have changed. Those
stages are about a third of a step (measured in docs/performance.md). So the plant steps
without them and reads the position and velocity sensors of the car's simple kinematic
tree from ``qpos`` and ``qvel`` here instead: the chassis (free joint), each corner's hub
on a slide joint along the chassis z axis, its tread on a second slide joint along the
same axis (and the steering hinge, which turns the wheel about its own centre), the wheel
on its spin hinge at the tread's origin. The acceleration sensors still come from MuJoCo:
they are those of the last step in either case.

The computation is compiled (:func:`unsprung.car.kernels.fill_state_sensors`), one car at
a time, so a car's bits do not depend on the batch around it.
"""

from __future__ import annotations

import numpy as np

from unsprung.car import kernels
from unsprung.car.vehicle import CORNERS

#: The sensors this module computes: per corner (name pattern, kind).
_CORNER_SENSORS = (
    ("{c}_body_vel", "body_vel"),
    ("{c}_hub_vel", "hub_vel"),
    ("{c}_susp_pos", "susp_pos"),
    ("{c}_susp_vel", "susp_vel"),
    ("{c}_tyre_pos", "tyre_pos"),
    ("{c}_wheel_pos", "wheel_pos"),
)


def _identity_frame(model, body_id: int) -> bool:
    return bool(np.allclose(model.body_quat[body_id], [1.0, 0.0, 0.0, 0.0], atol=0.0))


class StateSensors:
    """Fill the position and velocity sensors of a sensordata array from the state.

    Parameters
    ----------
    model : mujoco.MjModel
        The car (:mod:`unsprung.car.vehicle`); its kinematic tree is checked to be the one
        described in the module docstring.

    Raises
    ------
    ValueError
        If the tree is not that one (a body turned or offset, a slide joint not along the
        chassis z axis), so that a change of the model file cannot go unnoticed here.
    """

    def __init__(self, model):
        self._check_tree(model)
        hub = np.array([model.body(f"{c}_hub").id for c in CORNERS])
        body_site = [model.site(f"{c}_body_site").id for c in CORNERS]
        #: corner offsets in the chassis frame, m: body sites and hub origins (4, 3)
        self.site_r = model.site_pos[body_site].copy()
        self.hub_r = model.body_pos[hub].copy()
        joint = {
            kind: np.array([model.joint(f"{c}_{kind}").id for c in CORNERS])
            for kind in ("susp", "tyre")
        }
        # indices as intp: one numba signature whatever MuJoCo's index types
        self.q_susp = model.jnt_qposadr[joint["susp"]].astype(np.intp)
        self.q_tyre = model.jnt_qposadr[joint["tyre"]].astype(np.intp)
        self.v_susp = model.jnt_dofadr[joint["susp"]].astype(np.intp)
        self.v_tyre = model.jnt_dofadr[joint["tyre"]].astype(np.intp)
        #: sensordata addresses per corner, by kind (body_vel, hub_vel, …)
        self.adr = {
            kind: np.array([model.sensor(name.format(c=c)).adr[0] for c in CORNERS], np.intp)
            for name, kind in _CORNER_SENSORS
        }
        #: what :func:`unsprung.car.kernels.fill_state_sensors` reads of the model
        self.constants = (
            self.site_r, self.hub_r, self.q_susp, self.q_tyre, self.v_susp,
            *(self.adr[k] for k in ("body_vel", "hub_vel", "wheel_pos", "susp_pos", "tyre_pos",
                                    "susp_vel")),
        )  # fmt: skip
        #: the chassis z axis in the world (n_sim, 3) of the state last filled
        self.chassis_z = np.zeros((0, 3))

    @staticmethod
    def _check_tree(model) -> None:
        chassis = model.body("chassis")
        ok = chassis.jntnum[0] == 1 and model.jnt_type[chassis.jntadr[0]] == 0  # free
        ok &= bool(np.allclose(model.body_ipos[chassis.id], 0.0, atol=0.0))
        ok &= bool(np.allclose(model.body_iquat[chassis.id], [1, 0, 0, 0], atol=0.0))
        for c in CORNERS:
            hub, tread, wheel = (model.body(f"{c}_{b}").id for b in ("hub", "tread", "wheel"))
            ok &= model.body_parentid[hub] == chassis.id
            ok &= all(_identity_frame(model, b) for b in (hub, tread, wheel))
            ok &= bool(np.all(model.body_pos[[tread, wheel]] == 0.0))
            ok &= bool(np.all(model.site_pos[model.site(f"{c}_hub_site").id] == 0.0))
            ok &= model.site_bodyid[model.site(f"{c}_body_site").id] == chassis.id
            for name in (f"{c}_susp", f"{c}_tyre"):
                j = model.joint(name)
                ok &= model.jnt_type[j.id] == 2 and bool(np.all(model.jnt_axis[j.id] == [0, 0, 1]))
                ok &= bool(np.all(model.jnt_pos[j.id] == 0.0))
        if not ok:
            raise ValueError(
                "the car's kinematic tree is not the one unsprung.car.kinematics computes its"
                " sensors for (chassis → hub slide → tread slide → wheel, along chassis z)"
            )

    def fill(self, qpos: np.ndarray, qvel: np.ndarray, out: np.ndarray, raw=None) -> None:
        """Write the sensors of the state ``(qpos, qvel)`` (n_sim, ·) into ``out``.

        The other sensors are copied from ``raw`` (MuJoCo's sensordata), or left as they
        are in ``out`` when it is None. Compiled, one car at a time
        (:func:`unsprung.car.kernels.fill_state_sensors`); :attr:`chassis_z` (n_sim, 3)
        is then the chassis z axis in the world of the state filled.
        """
        n = qpos.shape[0]
        if self.chassis_z.shape[0] != n:
            self.chassis_z = np.zeros((n, 3))
        kernels.fill_state_sensors(
            qpos, qvel, out if raw is None else raw, out, self.chassis_z, self.constants
        )
