"""The car's position and velocity sensors, computed in numpy from the state.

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

The products are stacked, one small product per car (never one product over the batch,
whose summation order a BLAS may choose by its size), so a car's bits do not depend on the
batch around it.
"""

from __future__ import annotations

import numpy as np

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
        self.q_susp = model.jnt_qposadr[joint["susp"]]
        self.q_tyre = model.jnt_qposadr[joint["tyre"]]
        self.v_susp = model.jnt_dofadr[joint["susp"]]
        self.v_tyre = model.jnt_dofadr[joint["tyre"]]
        adr = {
            kind: np.array([model.sensor(name.format(c=c)).adr[0] for c in CORNERS])
            for name, kind in _CORNER_SENSORS
        }
        self.adr = adr
        self._slide_q = np.concatenate((self.q_susp, self.q_tyre))
        self._products(model, adr)

    def _products(self, model, adr: dict) -> None:
        """The constant matrices of :meth:`fill`'s three stacked products.

        Per car, every output point is ``T + [W | R] b``: R the chassis rotation, W = R [ω]×
        (a body-frame velocity turned into the world), T the chassis position or velocity
        and ``b`` (6) the point's column of B (6, 12): for the body sites and hubs (their
        velocities) ``(r, e_z ḣ)``, for the wheel centres (their positions) ``(0, r)``, where
        r = r0 + e_z·h is the point's chassis-frame offset below h of slide travel (0 for a
        body site, s for a hub, s + t for a wheel centre). B is linear in ``qpos`` and
        ``qvel``: ``B = B0 + qpos Pq + qvel Pv``.
        """
        nq, nv = model.nq, model.nv
        b0 = np.zeros((6, 12))
        b0[:3, :4], b0[:3, 4:8], b0[3:, 8:] = self.site_r.T, self.hub_r.T, self.hub_r.T
        p_q, p_v = np.zeros((nq, 6, 12)), np.zeros((nv, 6, 12))
        for c in range(4):
            p_q[self.q_susp[c], 2, 4 + c] = 1.0  # hub offset: s
            p_q[self.q_susp[c], 5, 8 + c] = 1.0  # wheel centre offset: s + t
            p_q[self.q_tyre[c], 5, 8 + c] = 1.0
            p_v[self.v_susp[c], 5, 4 + c] = 1.0  # hub slide rate ṡ along e_z
        self._b0 = b0.reshape(72)
        self._p_q, self._p_v = p_q.reshape(nq, 72), p_v.reshape(nv, 72)
        # ω (3) → [ω]× | I (3 × 6, row-major), R @ that = [W | R]
        skew = np.zeros((3, 3, 6))
        for k in range(3):
            skew[k, :, :3] = np.cross(np.eye(3)[k], np.eye(3)).T  # column j: e_k × e_j
        self._skew = skew.reshape(3, 18)
        self._identity = np.concatenate((np.zeros((3, 3)), np.eye(3)), axis=1).reshape(18)
        xyz = np.arange(3)[:, None]
        # sensordata addresses (3, 12): body-site and hub velocities, wheel-centre positions;
        # (12,) of strokes and tyre travels, (4,) of stroke rates
        self._point_adr = (
            np.concatenate((adr["body_vel"], adr["hub_vel"], adr["wheel_pos"]))[None, :] + xyz
        )
        self._joint_adr = np.concatenate((adr["susp_pos"], adr["tyre_pos"]))
        self._rate_adr = adr["susp_vel"]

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

    def fill(self, qpos: np.ndarray, qvel: np.ndarray, out: np.ndarray) -> None:
        """Write the sensors of the state ``(qpos, qvel)`` (n_sim, ·) into ``out``.

        Three stacked products per car (:meth:`_products`): the rotation matrix from the
        quaternion's outer product, ``[W | R]`` from it and ω, and every point from
        ``[W | R]`` and B. Few, whole-array operations: each costs a few microseconds
        whatever its size. A stacked product is one small product per car, so a car's bits
        do not depend on the batch around it.
        """
        n = qpos.shape[0]
        quat = qpos[:, 3:7]
        outer = quat[:, :, None] * quat[:, None, :]  # q qᵀ (n, 4, 4)
        rot = np.matmul(outer.reshape(n, 1, 16), _QUAT_TO_ROT).reshape(n, 3, 3)
        #: the chassis z axis in the world (n, 3) of the state last filled in
        self.chassis_z = rot[:, :, 2]
        skew = np.matmul(qvel[:, None, 3:6], self._skew)  # [ω]× | 0 (n, 1, 18)
        skew += self._identity
        w_r = np.matmul(rot, skew.reshape(n, 3, 6))  # [W | R]
        b = np.matmul(qpos[:, None, :], self._p_q)  # (n, 1, 72)
        b += np.matmul(qvel[:, None, :], self._p_v)
        b += self._b0
        points = np.matmul(w_r, b.reshape(n, 6, 12))  # (n, 3, 12)
        points[:, :, :8] += qvel[:, :3, None]  # body sites and hubs move with the chassis
        points[:, :, 8:] += qpos[:, :3, None]  # wheel centres: where the chassis is
        out[:, self._point_adr] = points
        out[:, self._joint_adr] = qpos[:, self._slide_q]
        out[:, self._rate_adr] = qvel[:, self.v_susp]


def _quaternion_to_rotation() -> np.ndarray:
    """The (16, 9) matrix taking q qᵀ of a unit quaternion (w, x, y, z), flattened (index
    4a + b), to its rotation matrix, row-major: each entry a sum of signed terms, e.g.
    R_00 = w² + x² − y² − z² and R_01 = 2xy − 2wz."""
    w, x, y, z = range(4)
    out = np.zeros((16, 9))
    diagonal = {0: (1, 1, -1, -1), 4: (1, -1, 1, -1), 8: (1, -1, -1, 1)}  # ±w², ±x², ±y², ±z²
    for entry, signs in diagonal.items():
        for i, sign in enumerate(signs):
            out[4 * i + i, entry] = sign
    pairs = {  # 2ab + sign·2cd
        1: (x, y, w, z, -1), 2: (x, z, w, y, 1), 3: (x, y, w, z, 1),
        5: (y, z, w, x, -1), 6: (x, z, w, y, -1), 7: (y, z, w, x, 1),
    }  # fmt: skip
    for entry, (a, b, c, d, sign) in pairs.items():
        out[4 * a + b, entry] = 2.0
        out[4 * c + d, entry] = 2.0 * sign
    return out


_QUAT_TO_ROT = _quaternion_to_rotation()
