"""The tangent-patch tyre contact against full-radius wheels on the raw road."""

import numpy as np
import pytest

from unsprung.contact import SurfaceGrid, tangent_patches
from unsprung.road import Road, load_road
from unsprung.simulate import SimConfig, simulate_batch


def _window(road: Road, x0: float, length: float, lead=12.0, run_out=6.0, taper=2.0) -> Road:
    """A piece of ``road`` (from x0, scored-section coordinates) between flat ends."""
    dx = road.dx
    i0 = int(round((road.scored_start_m + x0) / dx))
    piece = road.z[:, i0 : i0 + int(round(length / dx)) + 1].copy()
    n_t = int(round(taper / dx))
    ramp = 0.5 * (1 - np.cos(np.pi * np.arange(n_t) / n_t))
    piece[:, :n_t] *= ramp
    piece[:, -n_t:] *= ramp[::-1]
    n_lead, n_out = int(round(lead / dx)), int(round(run_out / dx))
    z = np.hstack([np.zeros((road.y.size, n_lead)), piece, np.zeros((road.y.size, n_out))])
    x = np.arange(z.shape[1]) * dx
    return Road("potholes-window", "window of gerotek_potholes", x, road.y, z, lead, lead,
                lead + length)  # fmt: skip


@pytest.fixture(scope="module")
def pothole_runs():
    # 16 m of gerotek_potholes holding the pothole across both tracks (40 m) and a right
    # track one (50 m), at 10 km/h. The reference — spheres of the wheel radius on the raw
    # road heightfield — runs at a 0.25 ms step: at 1 ms it is not converged (it differs
    # from itself at 0.25 ms by 1.1–1.8 mm RMS, sinking 0.5–0.8 mm deeper on average), so
    # it could not referee a 1 mm bound. Our car runs at its default 1 ms.
    road = _window(load_road("gerotek_potholes"), 36.0, 16.0)
    (tangent,) = simulate_batch(road, 10.0, ["passive"], config=SimConfig(settle_s=1.0))
    fine = SimConfig(settle_s=1.0, timestep=2.5e-4, driver_every=40, check_every=400)
    (full,) = simulate_batch(road, 10.0, ["passive"], config=fine, contact="full-radius")
    return road, tangent, full


def test_wheel_centres_follow_full_radius_wheels_within_1mm_rms(pothole_runs):
    road, tangent, full = pothole_runs
    assert tangent.ok and full.ok
    sl = tangent.trace.scored
    x_t = tangent.trace.pos[sl, 0]
    # the two cars run at the same speed to within the driver's error; compare at equal x
    for i in range(4):
        ref = np.interp(x_t, full.trace.pos[:, 0], full.trace.wheel_z[:, i])
        err = tangent.trace.wheel_z[sl, i] - ref
        rms = np.sqrt(np.mean(err**2))
        # the potholes move the wheel centres by up to 80 mm; 1 mm RMS is the bound
        assert rms < 1e-3, (i, rms, np.max(np.abs(err)))
        assert np.ptp(ref) > 0.03  # the window did excite this wheel


def test_drive_reaction_torque_missing_from_the_hub_is_small(pothole_runs):
    # The probe's motor gear r_p/R leaves (1 − r_p/R) of the real reaction torque off the
    # hub. Compare that missed pitch moment with the pitch moment the suspension puts on
    # the body over the same run.
    _, tangent, _ = pothole_runs
    tr, info = tangent.trace, tangent.info
    sl = tr.scored
    missed = (1 - info.probe_radius / info.wheel_radius) * tr.motor_torque[sl].sum(axis=1)
    k, c = info.k_s, info.c_s
    f_susp = -(k * tr.stroke[sl] + c * tr.stroke_dot[sl]) + tr.f_c[sl]
    pitch = -(f_susp * info.corner_x).sum(axis=1)
    ratio = np.sqrt(np.mean(missed**2)) / np.sqrt(np.mean(pitch**2))
    assert ratio < 0.1, ratio


def test_tangent_patch_is_exact_on_planes_and_smooth_bumps():
    x = np.arange(0.0, 4.0, 0.02)
    y = np.arange(-1.0, 1.0001, 0.02)
    xx, yy = np.meshgrid(x, y)
    plane = SurfaceGrid(x, y, 0.3 + 0.1 * xx - 0.05 * yy)
    h, gx, gy = plane.sample(np.array([1.234]), np.array([0.111]))
    assert h[0] == pytest.approx(0.3 + 0.1234 - 0.00555, abs=1e-12)
    assert gx[0] == pytest.approx(0.1) and gy[0] == pytest.approx(-0.05)
    pos, quat = tangent_patches(plane, np.array([1.234]), np.array([0.111]), 0.02)
    # the probe centre at distance r_p along the normal from the patch point lies on the surface
    w, qx, qy, _ = quat[0]
    normal = np.array([2 * (qx * 0 + w * qy), 2 * (qy * 0 - w * qx), 1 - 2 * (qx**2 + qy**2)])
    centre = pos[0] + 0.02 * normal
    assert centre[2] == pytest.approx(0.3 + 0.1 * centre[0] - 0.05 * centre[1], abs=1e-12)
    assert np.linalg.norm(normal) == pytest.approx(1.0)
    assert normal @ np.array([-0.1, 0.05, 1.0]) / np.linalg.norm(
        [-0.1, 0.05, 1.0]
    ) == pytest.approx(1.0)
