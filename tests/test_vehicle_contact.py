"""The tangent-patch tyre contact against full-radius wheels on the raw road."""

from pathlib import Path

import numpy as np
import pytest

from unsprung.car.contact import SurfaceGrid, patch_normal, write_patches
from unsprung.car.simulate import SimConfig, simulate_batch
from unsprung.road import load_road

REFERENCE = Path(__file__).parent / "data" / "full_radius_potholes.npz"


@pytest.fixture(scope="module")
def pothole_runs():
    # 16 m of gerotek_potholes holding the pothole across both tracks (40 m) and a right
    # track one (50 m), at 10 km/h. The reference — spheres of the wheel radius on the raw
    # road heightfield, MuJoCo's own collision — runs at a 0.25 ms step (at 1 ms it is not
    # converged, so it could not referee a 1 mm bound) and costs about 160 s, so it is read
    # from tests/data, written by scripts/make_contact_reference.py (its docstring: when to
    # write it again). Our car runs here, at its default 0.5 ms step.
    with np.load(REFERENCE) as ref:  # the run's settings are the reference's own
        full = {k: ref[k].astype(float) for k in ("x", "wheel_z", "window", "speed_kmh")}
        settle_s = float(ref["settle_s"])
    road = load_road("gerotek_potholes").window(*full["window"])
    # the sphere tyre: the same rigid sphere as the reference wheels
    sphere = SimConfig(settle_s=settle_s, tyre="sphere")
    (tangent,) = simulate_batch(road, float(full["speed_kmh"]), ["passive"], config=sphere)
    return road, tangent, full


def test_wheel_centres_follow_full_radius_wheels_within_1mm_rms(pothole_runs):
    road, tangent, full = pothole_runs
    assert tangent.ok
    sl = tangent.trace.scored
    x_t = tangent.trace.pos[sl, 0]
    assert full["x"][0] < x_t[0] and x_t[-1] < full["x"][-1]  # the reference spans the run
    # the two cars run at the same speed to within the driver's error; compare at equal x
    # (the reference every 2.8 mm of travel: its linear interpolation is good to 3 µm)
    for i in range(4):
        ref = np.interp(x_t, full["x"], full["wheel_z"][:, i])
        err = tangent.trace.wheel_z[sl, i] - ref
        rms = np.sqrt(np.mean(err**2))
        # the potholes move the wheel centres by up to 130 mm; 1 mm RMS is held (measured
        # 0.41–0.49 mm, as the README quotes)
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


def test_patch_puts_the_probe_centre_on_the_surface():
    x = np.arange(0.0, 4.0, 0.02)
    y = np.arange(-1.0, 1.0001, 0.02)
    xx, yy = np.meshgrid(x, y)
    # on a plane the bilinear interpolant and the secant are exact but for the grid's single
    # precision coefficients of h − offset (here within 0.4 m: 2⁻²⁴·0.4 = 2.4e-8 m each, a
    # few of them summed), so heights hold to 1e-7 m; a grid in half precision or one that
    # ignored its offset would be off by 1e-4 or at the 1e-12 of a double again
    grid = SurfaceGrid(x, y, 0.3 + 0.1 * xx - 0.05 * yy, offset=0.3)
    h, gx, gy = grid.sample(np.array([1.234]), np.array([0.111]))
    assert h[0] == pytest.approx(0.3 + 0.1234 - 0.00555, abs=1e-7)
    assert gx[0] == pytest.approx(0.1, rel=1e-5) and gy[0] == pytest.approx(-0.05, rel=1e-5)
    pos, quat = np.zeros((1, 1, 3)), np.zeros((1, 1, 4))
    write_patches(
        grid, np.array([[1.234]]), np.array([[0.111]]), np.array([[0.0167]]), 0.02, pos, quat
    )
    normal = patch_normal(quat)[0, 0]
    # the secant's slope is a height difference over one step's 16.7 mm: the heights'
    # float32 steps (2.4e-8 m) make it good to 3e-6, a tilt no contact force notices
    np.testing.assert_allclose(
        normal, np.array([-0.1, 0.05, 1.0]) / np.linalg.norm([-0.1, 0.05, 1]), rtol=1e-5
    )
    # a probe resting on the plane at any (x, y) has its centre on the surface
    for px, py in ((1.2, 0.1), (1.3, -0.2)):
        plane_z = (
            pos[0, 0, 2]
            - (normal[0] * (px - pos[0, 0, 0]) + normal[1] * (py - pos[0, 0, 1])) / normal[2]
        )
        centre_z = plane_z + 0.02 / normal[2]
        assert centre_z == pytest.approx(0.3 + 0.1 * px - 0.05 * py, abs=1e-7)
    # over a crest of radius R, a probe on the secant plane sits mid-step at most κ·d²/8 under
    # the surface (plus the bilinear grid's own error, ≤ κ·dx²/8 = 0.16 mm at 2 cm)
    radius, d = 0.31, 0.0167
    dome = SurfaceGrid(x, y, np.sqrt(np.maximum(radius**2 - (xx - 2.0) ** 2, 0.0)))
    write_patches(
        dome, np.array([[2.0 - d / 2]]), np.array([[0.0]]), np.array([[d]]), 0.02, pos, quat
    )
    normal = patch_normal(quat)[0, 0]
    centre_mid = pos[0, 0, 2] + 0.02 / normal[2]  # probe centre above the patch point (x = 2)
    assert 0.0 <= radius - centre_mid < d**2 / (8 * radius) + 0.02**2 / (8 * radius) + 1e-9


def test_patch_normals_and_a_plan_at_one_lateral_position():
    # the plan of several steps passes y once per probe (n_sim, n_probe), not per step: the
    # patches must be those of y repeated for every step, bit for bit; the unit normals
    # written beside them must be the planes' own (patch_normal of the quaternion MuJoCo
    # is given), to rounding: a sign or component swapped in either is off by O(slope)
    rng = np.random.default_rng(3)
    x, y = np.arange(0.0, 3.0, 0.02), np.arange(-1.0, 1.0001, 0.02)
    xx, yy = np.meshgrid(x, y)
    grid = SurfaceGrid(x, y, 0.3 + 0.05 * np.sin(3 * xx) * np.cos(2 * yy), offset=0.3)
    px = rng.uniform(0.5, 2.5, (5, 2, 4))  # (K steps, n_sim, n_probe)
    py = rng.uniform(-0.8, 0.8, (2, 4))
    travel = np.full((2, 4), 0.0167)
    pos, quat, normal = np.zeros((5, 2, 4, 3)), np.zeros((5, 2, 4, 4)), np.zeros((5, 2, 4, 3))
    write_patches(grid, px, py, travel, 0.02, pos, quat, normal)
    pos_b, quat_b = np.zeros_like(pos), np.zeros_like(quat)
    write_patches(grid, px, np.broadcast_to(py, px.shape), travel, 0.02, pos_b, quat_b)
    np.testing.assert_array_equal(pos, pos_b)
    np.testing.assert_array_equal(quat, quat_b)
    assert np.abs(quat[..., 1:3]).max() > 0.01  # the planes are tilted both ways
    np.testing.assert_allclose(normal, patch_normal(quat), rtol=0, atol=1e-15)


def test_surface_grid_holds_heights_to_single_precision_of_their_offset():
    # the coefficients are float32 of h − offset: c0 = h − offset rounds by at most half a
    # float32 step, 2⁻²⁴·|h − offset|, and the cell differences c1…c3 by 2⁻²⁴ of theirs, so
    # on a smooth surface 0.35 m up (a wheel centre over a road) with the offset at the wheel
    # radius the heights match a double evaluation to 2⁻²⁴·(0.07 + 3 × 0.008) = 5.6e-9 m.
    # Without the offset c0 would round at 0.35 m: errors up to 2e-8 m, which fail this.
    rng = np.random.default_rng(5)
    x, y = np.arange(0.0, 2.0, 0.02), np.arange(-0.5, 0.5001, 0.02)
    xx, yy = np.meshgrid(x, y)
    h = 0.35 + 0.03 * np.sin(2 * np.pi * xx / 0.5) * np.cos(2 * np.pi * yy / 0.7)
    grid = SurfaceGrid(x, y, h, offset=0.31)
    px, py = rng.uniform(0.0, 1.98, 2000), rng.uniform(-0.5, 0.48, 2000)
    got, _, _ = grid.sample(px, py)
    ix, iy = (px / 0.02).astype(int), ((py + 0.5) / 0.02).astype(int)
    fx, fy = px / 0.02 - ix, (py + 0.5) / 0.02 - iy
    exact = (h[iy, ix] * (1 - fx) * (1 - fy) + h[iy, ix + 1] * fx * (1 - fy)
             + h[iy + 1, ix] * (1 - fx) * fy + h[iy + 1, ix + 1] * fx * fy)  # fmt: skip
    step = max(np.abs(np.diff(h, axis=0)).max(), np.abs(np.diff(h, axis=1)).max())
    bound = 2.0**-24 * (np.max(np.abs(h - 0.31)) + 3 * step)
    assert bound < 6e-9
    assert np.max(np.abs(got - exact)) < bound
