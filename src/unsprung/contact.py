"""Ground patches: the tangent planes the wheel probes ride on (the default tyre contact).

Each wheel's probe sphere (radius ``r_p``, centred on the axle) touches only its own plane.
Before every physics step the plane is put tangent to the *wheel-centre surface*
``C(x, y) = Road.envelope(R)(x, y) + R`` — where the centre of a rigid wheel of radius R
resting on the raw road is — at the probe's position half a step ahead, and lowered by
``r_p`` along the normal. A sphere on a plane has its centre on the plane's r_p-offset, so
the wheel centre rides on C's tangent plane: exact to first order, with a height error of
``κ (v dt / 2)² / 2`` within a step (κ the curvature of C, at least 1/R at convex crests:
≤ 0.1 mm at 60 km/h, 3 µm at 10 km/h). C is interpolated bilinearly between grid points.
"""

from __future__ import annotations

import numpy as np


class SurfaceGrid:
    """A height grid ``h[iy, ix]`` over uniform axes, with bilinear height and slope."""

    def __init__(self, x: np.ndarray, y: np.ndarray, h: np.ndarray):
        self.x0, self.y0 = float(x[0]), float(y[0])
        self.dx, self.dy = float(x[1] - x[0]), float(y[1] - y[0])
        self.nx, self.ny = x.size, y.size
        self.h = np.ascontiguousarray(h, dtype=float)
        self._flat = self.h.ravel()

    def sample(self, x: np.ndarray, y: np.ndarray):
        """Height and slopes ``(h, ∂h/∂x, ∂h/∂y)`` of the bilinear interpolant at ``(x, y)``.

        Points outside the grid take the nearest edge cell's values.
        """
        u = np.minimum(np.maximum((x - self.x0) / self.dx, 0.0), self.nx - 1.0)
        v = np.minimum(np.maximum((y - self.y0) / self.dy, 0.0), self.ny - 1.0)
        ix = np.minimum(u.astype(np.intp), self.nx - 2)  # u ≥ 0: truncation is floor
        iy = np.minimum(v.astype(np.intp), self.ny - 2)
        fx = u - ix
        fy = v - iy
        k = iy * self.nx + ix
        flat = self._flat
        z00 = flat[k]
        z10 = flat[k + 1]
        z01 = flat[k + self.nx]
        z11 = flat[k + (self.nx + 1)]
        d0 = z10 - z00
        d1 = z11 - z01
        a = z00 + d0 * fx
        b = z01 + d1 * fx
        h = a + (b - a) * fy
        slope_x = (d0 + (d1 - d0) * fy) / self.dx
        slope_y = (b - a) / self.dy
        return h, slope_x, slope_y


def tangent_patches(grid: SurfaceGrid, x, y, probe_radius: float, out=None, step_x=None):
    """Plane poses ``(pos (..., 3), quat (..., 4) w-x-y-z)`` for probes centred over (x, y).

    The plane follows the wheel-centre surface at (x, y), moved down by the probe radius
    along its normal, so a probe resting on it has its centre on the surface. Its slope
    along x is the tangent's, or with ``step_x`` (the probe's travel over the coming step,
    m) the secant's over that travel centred on x: at a kink of the surface (a wheel
    starting to pivot on a pothole's edge) the secant carries the new slope half a step
    earlier. ``out`` may be a pair of preallocated arrays to fill.
    """
    h, gx, gy = grid.sample(x, y)
    if step_x is not None:
        ahead, _, _ = grid.sample(x + 0.5 * step_x, y)
        behind, _, _ = grid.sample(x - 0.5 * step_x, y)
        moving = np.abs(step_x) > 1e-9
        gx = np.where(moving, (ahead - behind) / np.where(moving, step_x, 1.0), gx)
    shape = np.shape(h)
    pos, quat = out if out is not None else (np.empty((*shape, 3)), np.empty((*shape, 4)))
    nz = 1.0 / np.sqrt(1.0 + gx * gx + gy * gy)
    nx = -gx * nz
    ny = -gy * nz
    pos[..., 0] = x - probe_radius * nx
    pos[..., 1] = y - probe_radius * ny
    pos[..., 2] = h - probe_radius * nz
    # the rotation taking z to n: axis z × n = (−n_y, n_x, 0), half-angle form
    w = 1.0 + nz
    inv = 1.0 / np.sqrt(w * w + nx * nx + ny * ny)
    quat[..., 0] = w * inv
    quat[..., 1] = -ny * inv
    quat[..., 2] = nx * inv
    quat[..., 3] = 0.0
    return pos, quat
