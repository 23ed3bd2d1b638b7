"""The plant's per-step work between MuJoCo's steps, compiled with numba.

After every physics step the plant reads the car's position and velocity sensors from the
state (:class:`unsprung.car.kinematics.StateSensors`), puts each wheel's ground patch on the
secant of the wheel-centre surface over the coming step (:mod:`unsprung.car.contact`) and
seats each tread on its patch (:meth:`unsprung.car.plant.FullCarPlant.update_patches`).
As whole-array numpy this costs more than MuJoCo's own step (up to 8 plan-and-seat passes
per step with the enveloping tyre, a few dozen numpy calls each, a few microseconds each
whatever the array size); here it is one call per step for every car of a batch, looping
over cars and corners. Every control step likewise: the corner state from the sensors
(:func:`sense_corners`), the forces checked and clipped into ``ctrl``
(:func:`any_non_finite`, :func:`apply_forces`), the traction control's motor torques
(:func:`share_torque`, with each tyre's load from :func:`tyre_load_at`, the one formula
the traces use too) and the record's row (:func:`record_row`).

Why each car is its own loop: a car's numbers then do not depend on the batch around it
(no reduction spans cars), and a car stops its plan-and-seat passes when its own treads
stay put.

Every quantity the physics depends on is an argument, never a module global: numba
freezes globals into the compiled (and cached) code, and a changed constant in another
module would not invalidate the cache. Sums are written out term by term, in a fixed
order, so a car's bits are the same in every batch and process (docs/performance.md gives
how far they are from a whole-array numpy form, whose matrix products add in another order).
The batch's surface grids come as a tuple of arrays: each number of distinct roads in a
batch is a signature of its own, compiled once and then cached like the rest.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.core.errors import NumbaError

#: What a kernel's first call raises when numba cannot compile it.
NUMBA_ERRORS = (NumbaError,)

_jit = numba.njit(cache=True, nogil=True)


@_jit
def fill_state_sensors(qpos, qvel, raw, out, chassis_z, cst):
    """Position and velocity sensors of the state into ``out`` (n_sim, n_sensordata).

    ``raw`` is MuJoCo's sensordata (its acceleration sensors are of the last step and are
    kept); ``cst`` is :attr:`StateSensors.constants`. ``chassis_z`` (n_sim, 3) receives
    the chassis z axis in the world. Per car: the rotation R of the chassis quaternion;
    ``[W | R]`` with W = R [ω]× (ω in the chassis frame, as MuJoCo's free joint has it);
    body sites' and hubs' velocities ``v + W r + R e_z ḣ`` and wheel centres' positions
    ``p + R r``, r the point's chassis-frame offset below its slide travel.
    """
    site_r, hub_r, q_susp, q_tyre, v_susp, a_body, a_hub, a_wheel, a_spos, a_tpos, a_svel = cst
    n = qpos.shape[0]
    wr = np.empty((3, 6))
    for i in range(n):
        for j in range(out.shape[1]):
            out[i, j] = raw[i, j]
        w, x, y, z = qpos[i, 3], qpos[i, 4], qpos[i, 5], qpos[i, 6]
        # R from q qᵀ, each entry's terms in the order of the (16 × 9) matrix's rows
        wr[0, 3] = ((w * w + x * x) - y * y) - z * z
        wr[0, 4] = -2.0 * (w * z) + 2.0 * (x * y)
        wr[0, 5] = 2.0 * (w * y) + 2.0 * (x * z)
        wr[1, 3] = 2.0 * (w * z) + 2.0 * (x * y)
        wr[1, 4] = ((w * w - x * x) + y * y) - z * z
        wr[1, 5] = -2.0 * (w * x) + 2.0 * (y * z)
        wr[2, 3] = -2.0 * (w * y) + 2.0 * (x * z)
        wr[2, 4] = 2.0 * (w * x) + 2.0 * (y * z)
        wr[2, 5] = ((w * w - x * x) - y * y) + z * z
        ox, oy, oz = qvel[i, 3], qvel[i, 4], qvel[i, 5]
        for r in range(3):  # W = R [ω]×: column j is R (ω × e_j)
            wr[r, 0] = wr[r, 4] * oz - wr[r, 5] * oy
            wr[r, 1] = -wr[r, 3] * oz + wr[r, 5] * ox
            wr[r, 2] = wr[r, 3] * oy - wr[r, 4] * ox
            chassis_z[i, r] = wr[r, 5]
        for c in range(4):
            s = qpos[i, q_susp[c]]
            t = qpos[i, q_tyre[c]]
            s_rate = qvel[i, v_susp[c]]
            hz = s + hub_r[c, 2]
            wz = (s + t) + hub_r[c, 2]
            for r in range(3):
                site = wr[r, 0] * site_r[c, 0] + wr[r, 1] * site_r[c, 1] + wr[r, 2] * site_r[c, 2]
                out[i, a_body[c] + r] = site + qvel[i, r]
                hub = wr[r, 0] * hub_r[c, 0] + wr[r, 1] * hub_r[c, 1] + wr[r, 2] * hz
                out[i, a_hub[c] + r] = (hub + wr[r, 5] * s_rate) + qvel[i, r]
                wheel = wr[r, 3] * hub_r[c, 0] + wr[r, 4] * hub_r[c, 1] + wr[r, 5] * wz
                out[i, a_wheel[c] + r] = wheel + qpos[i, r]
            out[i, a_spos[c]] = s
            out[i, a_tpos[c]] = t
            out[i, a_svel[c]] = s_rate


@_jit
def _surface(coef, g, x, y):
    """The bilinear wheel-centre surface at (x, y) less the grid's offset, and the
    cell's slope factor along y (less 1/dy): ``(h, c2 + c3·fx)``. ``g`` is a grid's row of
    :meth:`SurfaceGrid.constants` (x0, y0, 1/dx, 1/dy, dy, offset, u_max, v_max, cells per
    row)."""
    u = min(max((x - g[0]) * g[2], 0.0), g[6])
    v = min(max((y - g[1]) * g[3], 0.0), g[7])
    ix = int(u)  # u ≥ 0: truncation is floor
    iy = int(v)
    cell = iy * int(g[8]) + ix
    fx = u - ix
    fy = v - iy
    c0 = np.float64(coef[cell, 0])
    c1 = np.float64(coef[cell, 1])
    c2 = np.float64(coef[cell, 2])
    c3 = np.float64(coef[cell, 3])
    return c0 + c2 * fy + (c1 + c3 * fy) * fx, c2 + c3 * fx


@_jit
def _end_height(coef, g, x, y, half_base):
    """C at one end of the secant (the mean of the two cams ``half_base`` either side for
    the tandem, ``half_base`` ≥ 0) and that end's two terms of the plane's slope along y
    (its cams', or the end's and 0), kept apart so the four add in one fixed order."""
    if half_base < 0.0:
        h, sy = _surface(coef, g, x, y)
        return h + g[5], sy * (0.5 / g[4]), 0.0
    ha, sa = _surface(coef, g, x + -half_base, y)
    hb, sb = _surface(coef, g, x + half_base, y)
    return 0.5 * ((ha + g[5]) + (hb + g[5])), sa * (0.25 / g[4]), sb * (0.25 / g[4])


@_jit
def patch_plane(coef, g, x, y, travel, half_base, probe_radius, min_secant):
    """One ground patch: the plane on the secant of C over the coming step.

    ``half_base`` < 0: C itself (a rigid tyre); else the enveloping tyre's tandem, C read
    as the mean of ``C(x ± half_base)``. Returns the mocap position (3), the unnormalised
    quaternion's first three entries (w, x, y: z is 0) and the unit normal (3), as nine
    floats.
    """
    d = max(travel, min_secant)
    # the secant's two ends, at x and x + d (no array: this runs for every corner and pass)
    h0, a0, b0 = _end_height(coef, g, x, y, half_base)
    h1, a1, b1 = _end_height(coef, g, x + d, y, half_base)
    g_y = (((0.0 + a0) + b0) + a1) + b1
    g_x = (h1 - h0) / d
    norm = math.sqrt((1.0 + g_x * g_x) + g_y * g_y)
    inv = 1.0 / norm
    return (
        x + 0.5 * d,
        y,
        0.5 * (h0 + h1) - probe_radius * norm,
        norm + 1.0,
        g_y,
        -g_x,
        -g_x * inv,
        -g_y * inv,
        inv,
    )


@_jit
def patch_planes(coefs, grid, g_row, x, y, travel, half_base, probe_radius, min_secant, out):
    """:func:`patch_plane` over flat arrays: point j on grid ``coefs[grid[j]]`` with the
    constants ``g_row[j]``; ``out`` (n, 9) receives the nine floats of each."""
    for j in range(x.shape[0]):
        p = patch_plane(
            coefs[grid[j]], g_row[j], x[j], y[j], travel[j], half_base[j],
            probe_radius, min_secant,
        )  # fmt: skip
        for k in range(9):
            out[j, k] = p[k]


@_jit
def _plan_car(i, qpos, sens, coefs, grid_of, g, plan_pos, plan_quat, plan_normal,
              plan_offset, cst):  # fmt: skip
    """Plan simulation i's patches: for each of the plan's steps and corners."""
    a_wheel, a_hub, q_tyre, hang_q = cst[0], cst[1], cst[2], cst[3]
    timestep, probe_radius, min_secant, tandem = cst[4], cst[5], cst[6], cst[7]
    radius, cam_shift, q_ra1, q_ra2 = cst[8], cst[9], cst[10], cst[11]
    coef = coefs[grid_of[i]]
    for c in range(4):
        x = sens[i, a_wheel[c]]
        y = sens[i, a_wheel[c] + 1]
        vx = sens[i, a_hub[c]]
        half_base = -1.0
        if tandem:  # l_s / 2 = CAM_SHIFT · a(ρ), from the deflection now (car.tyre)
            rho = max(qpos[i, q_tyre[c]] - hang_q[c], 0.0) / radius
            half_base = cam_shift * (radius * (q_ra2 * rho + q_ra1 * math.sqrt(rho)))
        for k in range(plan_pos.shape[0]):
            p = patch_plane(
                coef, g[i], x + (k * timestep) * vx, y, timestep * vx, half_base,
                probe_radius, min_secant,
            )  # fmt: skip
            plan_pos[k, i, c, 0] = p[0]
            plan_pos[k, i, c, 1] = p[1]
            plan_pos[k, i, c, 2] = p[2]
            plan_quat[k, i, c, 0] = p[3]
            plan_quat[k, i, c, 1] = p[4]
            plan_quat[k, i, c, 2] = p[5]
            plan_normal[k, i, c, 0] = p[6]
            plan_normal[k, i, c, 1] = p[7]
            plan_normal[k, i, c, 2] = p[8]
            plan_offset[k, i, c] = (p[6] * p[0] + p[7] * p[1] + p[8] * p[2]) + probe_radius


@_jit
def _seat_car(i, k, qpos, qvel, sens, chassis_z, plan_normal, plan_offset, cst, seat_depth,
              settled):  # fmt: skip
    """Seat simulation i's treads on plan step k's patches; True if a tread moved by more
    than ``settled`` (m) — a hanging tread left hanging, or one moved by less, has not.

    See :meth:`unsprung.car.plant.FullCarPlant.update_patches` for why and how.
    """
    a_wheel, a_hub, q_tyre, hang_q = cst[0], cst[1], cst[2], cst[3]
    v_tyre, a_tpos = cst[12], cst[13]
    moved = False
    for c in range(4):
        n0, n1, n2 = plan_normal[k, i, c, 0], plan_normal[k, i, c, 1], plan_normal[k, i, c, 2]
        a = a_wheel[c]
        gap = (n0 * sens[i, a] + n1 * sens[i, a + 1] + n2 * sens[i, a + 2]) - plan_offset[k, i, c]
        if not (gap > 0.0 or gap < -seat_depth):
            continue
        z0, z1, z2 = chassis_z[i, 0], chassis_z[i, 1], chassis_z[i, 2]
        along = n0 * z0 + n1 * z1 + n2 * z2
        q_now = qpos[i, q_tyre[c]]
        q = max(q_now - (gap + seat_depth) / along, hang_q[c])
        h = a_hub[c]
        rate = 0.0
        if q > hang_q[c]:
            rate = -(n0 * sens[i, h] + n1 * sens[i, h + 1] + n2 * sens[i, h + 2]) / along
        qpos[i, q_tyre[c]] = q
        qvel[i, v_tyre[c]] = rate
        sens[i, a_tpos[c]] = q
        dq = q - q_now
        if abs(dq) > settled:
            moved = True
        sens[i, a] += dq * z0
        sens[i, a + 1] += dq * z1
        sens[i, a + 2] += dq * z2
    return moved


@_jit
def update_patches(step, passes, qpos, qvel, sens, chassis_z, mocap_pos, mocap_quat, coefs,
                   grid_of, g, plan_pos, plan_quat, plan_normal, plan_offset, cst,
                   seat_depth, settled):  # fmt: skip
    """Every car's ground patches and treads for the coming step (plan step ``step``).

    A plan of ``plan_pos.shape[0]`` steps is made when ``step`` is 0; with ``passes`` > 1
    (the enveloping tyre, planned every step) a car whose treads were seated is planned
    and seated again, up to ``passes`` times, until none of its treads moves by more than
    ``settled`` (m).
    """
    for i in range(qpos.shape[0]):
        for n in range(passes):
            if step == 0 or n > 0:
                _plan_car(i, qpos, sens, coefs, grid_of, g, plan_pos, plan_quat,
                          plan_normal, plan_offset, cst)  # fmt: skip
            for c in range(4):
                for r in range(3):
                    mocap_pos[i, c, r] = plan_pos[step, i, c, r]
                for r in range(4):
                    mocap_quat[i, c, r] = plan_quat[step, i, c, r]
            if not _seat_car(i, step, qpos, qvel, sens, chassis_z, plan_normal, plan_offset,
                             cst, seat_depth, settled):  # fmt: skip
                break


# --- the control step: sensing, actuation, traction control, recording ---------------------


@_jit
def tyre_load_at(q, q_rate, c, cst):
    """Corner c's tyre load (N) at tyre joint position ``q`` (m) and rate ``q_rate`` (m/s).

    ``cst`` is :attr:`unsprung.car.vehicle.CarInfo.tyre_constants`: per corner f_z0, k_t,
    c_t, the rim's onset q and its spring's a, b, c, and the joint position at or below
    which the tread hangs (the hanging position plus a tolerance). The spring and damper
    force plus the weight below the spring, plus the rim's push past its onset, never
    negative; exactly 0 for a hanging tread.
    """
    if q <= cst[c, 7]:
        return 0.0
    x = max(q - cst[c, 3], 0.0)
    rim = x * (cst[c, 4] + x * (cst[c, 5] + x * cst[c, 6]))
    return max(((cst[c, 0] + cst[c, 1] * q) + cst[c, 2] * q_rate) + rim, 0.0)


@_jit
def tyre_loads(q, q_rate, cst, out):
    """:func:`tyre_load_at` of every row of ``q`` and ``q_rate`` (n, 4) into ``out``."""
    for i in range(q.shape[0]):
        for c in range(4):
            out[i, c] = tyre_load_at(q[i, c], q_rate[i, c], c, cst)


@_jit
def sense_corners(sens, columns, gravity, out):
    """The corner state (n_sim, 7, 4) from ``sens`` (sensordata): ``columns[j·4 + c]`` is
    signal j of corner c. Rows 1 and 3 (body and hub acceleration) less gravity (proper to
    world acceleration); rows 4–6 (stroke, its rate, tread travel) change sign (hub travel
    up is stroke down; tread travel up is tyre compression)."""
    for i in range(sens.shape[0]):
        for j in range(7):
            for c in range(4):
                v = sens[i, columns[j * 4 + c]]
                if j == 1 or j == 3:
                    v = v - gravity
                elif j >= 4:
                    v = -v
                out[i, j, c] = v


@_jit
def any_non_finite(f):
    """True if an entry of ``f`` (n, 4) is NaN or infinite."""
    for i in range(f.shape[0]):
        for c in range(f.shape[1]):
            if not math.isfinite(f[i, c]):
                return True
    return False


@_jit
def apply_forces(f, f_lo, f_hi, ctrl, columns):
    """``f`` (n, 4) clipped to each corner's [f_lo, f_hi], into ``f`` and ``ctrl[:, columns]``
    (the actuator saturates: the force recorded is the force applied)."""
    for i in range(f.shape[0]):
        for c in range(f.shape[1]):
            v = min(max(f[i, c], f_lo[c]), f_hi[c])
            f[i, c] = v
            ctrl[i, columns[c]] = v


@_jit
def track_liftoff(qpos, qvel, q_tyre, v_tyre, tyre_cst, threshold, dt, airborne, longest):
    """The lift-off clock, every control step: ``airborne[i, c]`` (s) grows by ``dt`` while
    corner c of car i carries less than ``threshold[c]`` (N) and is 0 once it carries
    that; ``longest`` keeps the largest value it reached (the check reads and resets it)."""
    for i in range(qpos.shape[0]):
        for c in range(4):
            f_z = tyre_load_at(qpos[i, q_tyre[c]], qvel[i, v_tyre[c]], c, tyre_cst)
            airborne[i, c] = airborne[i, c] + dt if f_z < threshold[c] else 0.0
            longest[i, c] = max(longest[i, c], airborne[i, c])


@_jit
def share_torque(qpos, qvel, sens, drive_torque, tyre_cst, cst, ctrl):
    """Each motor's torque (traction control, see ``FullCarPlant.share_torque``) into ctrl.

    ``cst``: the tyre joints' qpos and dof addresses, the wheel spins' dof addresses, the
    hubs' forward-speed sensor columns, the motors' ctrl columns (4 each), the slip loop's
    gain k_ω and the torque cap per corner (4 each), the spin probe's radius over the
    wheel's and the wheel radius.
    """
    q_tyre, v_tyre, v_spin, hub_vx, motor, k_spin, cap, spin_ratio, radius = cst
    f_z = np.empty(4)
    for i in range(qpos.shape[0]):
        total = 0.0
        for c in range(4):
            f_z[c] = tyre_load_at(qpos[i, q_tyre[c]], qvel[i, v_tyre[c]], c, tyre_cst)
            total += f_z[c]
        for c in range(4):
            share = drive_torque[i] * (f_z[c] / total) if total > 0.0 else drive_torque[i] * 0.0
            omega = qvel[i, v_spin[c]] * spin_ratio
            rolling = sens[i, hub_vx[c]] / radius
            torque = share - k_spin[c] * (omega - rolling)
            ctrl[i, motor[c]] = min(max(torque, -cap[c]), cap[c])


@_jit
def record_row(row, qpos, qvel, sens, ctrl, mode, f_est, vel_cols, sens_cols, ctrl_cols,
               out_qpos, out_x, out_qvel, out_sens, out_ctrl, out_mode, out_f_est):  # fmt: skip
    """Row ``row`` of a record (:class:`unsprung.car.recorder.Recorder`) from the state:
    every qpos, the forward position in double, the chosen qvel, sensordata and ctrl
    columns, each switching mode and estimated frequency."""
    for i in range(qpos.shape[0]):
        for j in range(qpos.shape[1]):
            out_qpos[i, row, j] = qpos[i, j]
        out_x[i, row] = qpos[i, 0]
        for j in range(vel_cols.shape[0]):
            out_qvel[i, row, j] = qvel[i, vel_cols[j]]
        for j in range(sens_cols.shape[0]):
            out_sens[i, row, j] = sens[i, sens_cols[j]]
        for j in range(ctrl_cols.shape[0]):
            out_ctrl[i, row, j] = ctrl[i, ctrl_cols[j]]
        for c in range(4):
            out_mode[i, row, c] = mode[i, c]
            out_f_est[i, row, c] = f_est[i, c]
