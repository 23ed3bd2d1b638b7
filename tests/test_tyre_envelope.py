"""The rigid and the enveloping tyre's wheel-centre surfaces (unsprung.car.tyre).

The enveloping tyre is MF-Swift's tandem elliptical cam. The cam's numbers are written out
here from the documented property file (a 205/60 R15's ELLIPS_* and Q_RA* values, semi-axes
as multiples of the radius), not read from the module, so a changed constant fails; the
model is held to its own closed forms and to a brute-force evaluation written out here.
"""

import numpy as np
import pytest

from unsprung.car.config import SimConfig
from unsprung.car.simulate import simulate_batch
from unsprung.car.tyre import tandem_half_base, wheel_centre_surface
from unsprung.road import Road, load_road

R = 0.31
DX = 0.02
A_E, B_E, C_E = 1.471 * R, 0.9622 * R, 1.5174  # ELLIPS_LENGTH, _HEIGHT (× R), _ORDER
P_LS, Q_RA1, Q_RA2 = 0.8335, 0.671, 0.733  # ELLIPS_SHIFT, contact length coefficients
HALF_WIDTH_ROWS = 5  # a 0.2 m tyre on a 2 cm grid: 11 rows


def _rise(u, a_e=A_E):
    """The cam's contour above its lowest point (superellipse), m; inf beyond a_e."""
    r = np.abs(u) / a_e
    return np.where(r <= 1, B_E - B_E * np.clip(1 - r**C_E, 0, None) ** (1 / C_E), np.inf)


def _half_base(deflection):
    a = R * (Q_RA2 * deflection / R + Q_RA1 * np.sqrt(deflection / R))
    return P_LS * a


def _road(profile_of_x, length=12.0):
    x = np.arange(0.0, length + DX / 2, DX)
    y = np.arange(-1.0, 1.0 + DX / 2, DX)
    z = np.broadcast_to(profile_of_x(x), (y.size, x.size)).copy()
    return Road("test", "test", x, y, z, 1.0, 1.0, length - 1.0)


def _cam(road):
    """The single cam's lowest point along the centre row, m."""
    surface = wheel_centre_surface(road, R, "enveloping") - R
    return surface[surface.shape[0] // 2]


def _tandem(x, cam_row, deflection):
    """w(x) = ½ [e(x − l_s/2) + e(x + l_s/2)] at the base the deflection gives."""
    h = _half_base(deflection)
    return 0.5 * (np.interp(x - h, X_GRID, cam_row) + np.interp(x + h, X_GRID, cam_row))


X_GRID = np.arange(0.0, 12.0 + DX / 2, DX)
STATIC_FRONT = 0.016285  # the front tyre's static deflection, m (models/iwm_car.xml)


def test_the_half_base_is_the_documented_share_of_the_contact_length():
    # by hand at the front's static deflection: ρ/R = 0.05253, 2a = 2 · 0.31 · (0.733 · 0.05253
    # + 0.671 · 0.22920) = 0.11923 m, l_s = 0.8335 · 2a = 0.09938 m
    assert 2 * tandem_half_base(STATIC_FRONT, R) == pytest.approx(0.09938, abs=1e-5)
    rho = np.array([0.0, 1e-3, 0.01, 0.03])
    np.testing.assert_allclose(tandem_half_base(rho, R), _half_base(rho), rtol=1e-12)


def test_a_long_wave_passes():
    wavelength, amp = 5.0, 0.01
    road = _road(lambda x: amp * np.sin(2 * np.pi * x / wavelength))
    e = _cam(road)
    inner = slice(100, -100)
    # the cam's pointed bottom (c_e < 2) follows a 5 m wave exactly: its contour rises
    # faster than the wave's trough (b_e/c_e (u/a_e)^c_e against A k² u²/2)
    np.testing.assert_allclose(e[inner], road.z[0, inner], atol=1e-12)
    # the tandem then passes it with gain cos(π l_s / λ) = 0.998: within 1 %
    w = _tandem(X_GRID[inner], e, STATIC_FRONT)
    assert np.ptp(w) / (2 * amp) == pytest.approx(1.0, abs=0.01)
    gain = np.cos(np.pi * 2 * _half_base(STATIC_FRONT) / wavelength)
    assert np.ptp(w) / (2 * amp) == pytest.approx(gain, abs=2e-4)  # the grid's sampling


def test_a_step_rises_over_the_base_and_the_cams_reach():
    height, x0 = 0.02, 6.0
    road = _road(lambda x: np.where(x >= x0 - 1e-9, height, 0.0))
    e = _cam(road)
    # one cam: lifted from d_h = a_e (1 − (1 − h/b_e)^c_e)^(1/c_e) = 0.101 m before the edge
    d_h = A_E * (1 - (1 - height / B_E) ** C_E) ** (1 / C_E)
    before = (X_GRID > x0 - d_h + DX) & (X_GRID < x0)
    np.testing.assert_allclose(e[before], height - _rise(x0 - X_GRID[before]), atol=1e-12)
    assert np.all(e[X_GRID < x0 - d_h - DX] == 0.0)
    # the tandem: monotonic, over l_s + d_h = 0.20 m (the contact length is 0.12 m)
    x = np.linspace(5.5, 6.5, 2001)
    w = _tandem(x, e, STATIC_FRONT)
    assert np.all(np.diff(w) >= -1e-12)
    rising = x[(w > 1e-6) & (w < height - 1e-6)]
    span = 2 * _half_base(STATIC_FRONT) + d_h
    assert rising[-1] - rising[0] == pytest.approx(span, abs=2 * DX)


def test_a_cleat_is_swallowed_as_the_tandem_gives():
    # 40 mm × 10 mm cleat (3 grid columns, x0 − dx … x0 + dx): a cam at distance d from
    # its nearest column rests at h − rise(d); the tandem's two cams at ±l_s/2
    w_c, height, x0 = 0.04, 0.01, 6.0
    road = _road(lambda x: np.where(np.abs(x - x0) <= w_c / 2 + 1e-9, height, 0.0))
    e = _cam(road)
    d = np.maximum(np.abs(X_GRID - x0) - DX, 0.0)
    np.testing.assert_allclose(e, np.maximum(height - _rise(d), 0.0), atol=1e-12)
    x = np.linspace(5.5, 6.5, 5001)
    w = _tandem(x, e, STATIC_FRONT)
    # centred, both cams stand l_s/2 = 49.7 mm from the cleat's centre, where the cam's
    # surface is interpolated between its nodes at 40 and 60 mm (8.3 and 5.1 mm high):
    # 6.7 mm of the cleat's 10, the tandem's highest (the contour's rise is convex)
    h = _half_base(STATIC_FRONT)
    nodes = np.arange(0.0, 0.2, DX)
    peak = np.interp(h, nodes, np.maximum(height - _rise(np.maximum(nodes - DX, 0.0)), 0.0))
    assert w[np.argmin(np.abs(x - x0))] == pytest.approx(peak, abs=1e-9)
    assert w.max() == pytest.approx(peak, abs=1e-9)
    assert 0.0066 < peak < 0.0068
    # and felt over the cleat, the two cams' reach and the base: 0.04 + 2·0.064 + 0.10 m
    d_h = A_E * (1 - (1 - height / B_E) ** C_E) ** (1 / C_E)
    felt = x[w > 1e-6]
    assert felt[-1] - felt[0] == pytest.approx(w_c + 2 * d_h + 2 * h, abs=2 * DX)


def _brute_force_cam(road, j0, i0, a_e=A_E):
    """The single cam's lowest point at grid node (j0, i0), written out: per row within the
    tyre's width the highest reach of the contour over the road (every node within the
    cam's half-length, its drop below the cam's bottom subtracted), then the rows' mean."""
    nb = int(np.floor(a_e / DX))
    offsets = np.arange(-nb, nb + 1)
    inside = (j0 + offsets >= 0) & (j0 + offsets < road.x.size)
    rise = _rise(offsets[inside] * DX, a_e)
    rows = []
    for i in range(i0 - HALF_WIDTH_ROWS, i0 + HALF_WIDTH_ROWS + 1):
        ii = min(max(i, 0), road.y.size - 1)
        rows.append(float(np.max(road.z[ii, j0 + offsets[inside]] - rise)))
    return float(np.mean(rows))


def test_the_surface_is_the_brute_force_model_at_grid_nodes():
    road = load_road("gerotek_potholes").window(36.0, 8.0)
    surface = wheel_centre_surface(road, R, "enveloping") - R
    rng = np.random.default_rng(5)
    cols = rng.integers(40, road.x.size - 40, 40)
    rows = rng.integers(20, road.y.size - 20, 40)
    for j, i in zip(cols, rows, strict=True):
        assert surface[i, j] == pytest.approx(_brute_force_cam(road, j, i), abs=1e-9)


@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_wheel_centres_ride_the_tandem_over_a_pothole(scale):
    """The car at 10 km/h over the pothole across both tracks: each loaded wheel's centre
    against the brute-force tandem at its position and its recorded deflection (bilinear
    between grid nodes), within 0.3 mm RMS — the contact's own penetration under load
    (≤ 0.1 mm) and the bilinear interpolation of a surface with 2 cm nodes. With the
    enveloping length doubled (``envelope_scale``), the cam is twice as long and the tandem
    base twice as wide, both written out here."""
    road = load_road("gerotek_potholes").window(36.0, 10.0)
    cfg = SimConfig(settle_s=1.0, envelope_scale=scale)
    (run,) = simulate_batch(road, 10.0, ["passive"], config=cfg)
    tr, info = run.trace, run.info

    def bilinear(x, y):
        fx, fy = (x - road.x[0]) / DX, (y - road.y[0]) / DX
        j, i = int(fx), int(fy)
        tx, ty = fx - j, fy - i
        n = [
            [_brute_force_cam(road, jj, ii, scale * A_E) for jj in (j, j + 1)] for ii in (i, i + 1)
        ]
        return (1 - ty) * ((1 - tx) * n[0][0] + tx * n[0][1]) + ty * (
            (1 - tx) * n[1][0] + tx * n[1][1]
        )

    errors = []
    for k in np.arange(tr.scored.start, tr.scored.stop, 25):
        for c in range(4):
            if tr.f_z[k, c] < 0.2 * info.f_z0[c]:
                continue
            x = tr.wheel_x[k, c]
            y = tr.wheel_y[k, c]
            h = scale * _half_base(tr.deflection[k, c])
            ref = 0.5 * (bilinear(x - h, y) + bilinear(x + h, y)) + R
            errors.append(tr.wheel_z[k, c] - ref)
    errors = np.array(errors)
    assert errors.size > 100
    assert np.sqrt(np.mean(errors**2)) < 3e-4
    assert np.ptp(tr.wheel_z[tr.scored, 0]) > 0.03  # the pothole moved the wheel


def test_the_rigid_disc_climbs_a_step_on_its_arc_across_its_width():
    # the rigid disc climbs onto the edge along its arc, from sqrt(2RH − H²) before it; a
    # step that covers only the rows within the tyre's width beside the centre row lifts it
    # as much (a disc of 0.2 m width rests on the highest point across it)
    height, x0 = 0.02, 6.0
    road = _road(lambda x: np.where(x >= x0 - 1e-9, height, 0.0))
    centre = road.z.shape[0] // 2
    road.z[: centre + HALF_WIDTH_ROWS] = 0.0  # the step only on the outermost row within
    road.z[centre + HALF_WIDTH_ROWS + 1 :] = 0.0
    rigid = (wheel_centre_surface(road, R, "rigid") - R)[centre]
    reach = np.sqrt(2 * R * height - height**2)
    before = (X_GRID > x0 - reach) & (X_GRID < x0)
    arc = height - R + np.sqrt(R**2 - (x0 - X_GRID[before]) ** 2)
    np.testing.assert_allclose(rigid[before], arc, atol=1e-9)
    assert rigid[X_GRID >= x0].min() == pytest.approx(height, abs=1e-12)
