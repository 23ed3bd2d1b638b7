"""Ground patches: the planes the wheel probes ride on (the default tyre contact).

Each wheel's probe sphere (radius ``r_p``, centred on the axle) touches only its own plane.
Before every physics step the plane is put on the *wheel-centre surface* ``C(x, y)`` — where
the tyre's wheel centre rides (:mod:`unsprung.car.tyre`: a rigid disc's, or a deformable
tyre's effective road) — lowered by ``r_p`` along its normal: a sphere on a plane has its
centre on the plane's r_p-offset, so the wheel centre rides on the plane through C.

The plane is C's *secant* along the probe's travel over the coming step (from its position
x to x + v·dt), tangent across the road: it passes through C at both ends of the step, so
the wheel centre is exact at every step boundary, within ``κ (v dt)² / 8`` between them
(κ the curvature of C, at most 1/R at a convex crest: 0.1 mm at 60 km/h, 3 µm at 10 km/h),
and where C has a kink — a wheel starting to pivot on a pothole's edge — the secant takes
the new slope during the step in which the kink lies, not a step late. C is interpolated
bilinearly between its grid points.

This runs every physics step, compiled (:mod:`unsprung.car.kernels`): the bilinear
coefficients of every cell are precomputed (``c0 + c1·fx + c2·fy + c3·fx·fy``), and the
plane's orientation is written as the unnormalised quaternion ``(|N| + 1, g_y, −g_x, 0)`` of
the normal ``N = (−g_x, −g_y, 1)`` (MuJoCo normalises mocap quaternions where it uses them).
"""

from __future__ import annotations

import numpy as np

from unsprung.car import kernels

#: Shortest travel the secant is taken over, m (below it, the tangent to 1e-4 m).
MIN_SECANT_M = 1e-4


class SurfaceGrid:
    """A height grid ``h[iy, ix]`` over uniform axes, with bilinear height and slope.

    The per-cell coefficients are single precision, of the heights less ``offset`` (m,
    double): the wheel-centre surface less the wheel radius is within ±0.5 m, where a float32
    resolves 3e-8 m; the KPIs of the default comparison move by up to 7e-5 of their value
    against double-precision grids (docs/performance.md), and half the memory lets a
    batch's grids be mapped from the road cache.
    """

    def __init__(self, x: np.ndarray, y: np.ndarray, h: np.ndarray, offset: float = 0.0):
        h = np.asarray(h, dtype=float) - offset
        z00, z10 = h[:-1, :-1], h[:-1, 1:]
        z01, z11 = h[1:, :-1], h[1:, 1:]
        coef = np.empty((*z00.shape, 4), dtype=np.float32)  # per cell: c0, c1 (x), c2 (y), c3 (xy)
        coef[..., 0] = z00
        coef[..., 1] = z10 - z00
        coef[..., 2] = z01 - z00
        coef[..., 3] = (z11 - z10) - (z01 - z00)
        self._set(x, y, coef.reshape(-1, 4), offset)

    @classmethod
    def from_coef(cls, x: np.ndarray, y: np.ndarray, coef: np.ndarray, offset: float):
        """A grid of coefficients made before (:attr:`coef`, e.g. mapped from the cache)."""
        if coef.shape != ((x.size - 1) * (y.size - 1), 4):
            raise ValueError(f"coefficients of shape {coef.shape} do not fit the axes")
        grid = cls.__new__(cls)
        grid._set(x, y, coef, offset)
        return grid

    def _set(self, x, y, coef, offset) -> None:
        self.coef = coef
        self.offset = float(offset)
        self.x0, self.y0 = float(x[0]), float(y[0])
        self.dx, self.dy = float(x[1] - x[0]), float(y[1] - y[0])
        self.nx, self.ny = x.size, y.size
        # largest in-grid coordinates, just inside the last cell so truncation stays in it
        self._u_max = self.nx - 1 - 1e-9
        self._v_max = self.ny - 1 - 1e-9

    def constants(self) -> tuple[float, ...]:
        """What the kernels read of the grid beside its coefficients: x0, y0 (m), 1/dx,
        1/dy (1/m), dy (m), offset (m), the largest in-grid u and v, cells per row."""
        return (
            self.x0, self.y0, 1.0 / self.dx, 1.0 / self.dy, self.dy, self.offset,
            self._u_max, self._v_max, float(self.nx - 1),
        )  # fmt: skip

    def _cells(self, x, y):
        u = np.minimum(np.maximum((x - self.x0) * (1.0 / self.dx), 0.0), self._u_max)
        v = np.minimum(np.maximum((y - self.y0) * (1.0 / self.dy), 0.0), self._v_max)
        ix = u.astype(np.intp)  # u ≥ 0: truncation is floor
        iy = v.astype(np.intp)
        c = self.coef[iy * (self.nx - 1) + ix]
        return c, u - ix, v - iy

    def sample(self, x, y):
        """Height and slopes ``(h, ∂h/∂x, ∂h/∂y)`` of the bilinear interpolant at ``(x, y)``.

        Points outside the grid take the nearest edge cell's values.
        """
        c, fx, fy = self._cells(np.asarray(x, float), np.asarray(y, float))
        c0, c1, c2, c3 = (c[..., k].astype(float) for k in range(4))
        slope_x = c1 + c3 * fy
        h = c0 + c2 * fy + slope_x * fx + self.offset
        return h, slope_x / self.dx, (c2 + c3 * fx) / self.dy


class MultiSurfaceGrid:
    """Several :class:`SurfaceGrid` s, one per simulation of a batch, as the kernels read them.

    ``sim_grid[i]`` is the grid of simulation i. The grids' coefficients stay where they
    are (mapped from the cache, shared between processes), gathered in :attr:`coefs` (a
    tuple of read-only views: numba indexes a tuple of arrays of one type at run time,
    where a typed list would have its own methods compiled in every process);
    :attr:`grid_of` (n_sim,) indexes it per simulation and :attr:`constants` (n_sim, 9)
    holds each simulation's :meth:`SurfaceGrid.constants`.
    """

    def __init__(self, grids: list[SurfaceGrid], sim_grid):
        self.grids = list(grids)
        self.grid_of = np.asarray(sim_grid, dtype=np.intp)
        self.coefs = tuple(_read_only(grid.coef) for grid in self.grids)
        self.constants = np.array([self.grids[j].constants() for j in self.grid_of])


def _read_only(coef: np.ndarray) -> np.ndarray:
    """A read-only plain-ndarray view (one numba type for mapped and in-memory grids)."""
    view = np.asarray(coef, dtype=np.float32).view(np.ndarray)
    view.flags.writeable = False
    return view


def write_patches(
    grid: SurfaceGrid, x, y, travel, probe_radius: float, pos, quat, normal=None, half_base=None
) -> None:
    """Put each probe's plane on the secant of C over its coming step (module docstring).

    The plant's kernel (:func:`unsprung.car.kernels.patch_plane`) over arrays of points on
    one grid.

    Parameters
    ----------
    grid : SurfaceGrid
        The wheel-centre surface.
    x : ndarray, shape (..., n_probe)
        Probe centres' x now, m.
    y, travel : ndarray, broadcastable to x
        Probe centres' y, m, and their travel along x over the coming step, m (v·dt).
    pos, quat : ndarray, shapes (*x.shape, 3) and (*x.shape, 4)
        Mocap position and orientation to write (w, x, y, z).
    normal : ndarray, shape (*x.shape, 3), optional
        Where to write the planes' unit normals (world frame), as :func:`patch_normal`
        gives them from ``quat`` (to rounding).
    half_base : ndarray, broadcastable to x, optional
        Half the tandem base of an enveloping tyre, m (:func:`unsprung.car.tyre.tandem_half_base`):
        the surface is read as the mean of ``C(x ± half_base)``. None: C itself.
    """
    x = np.asarray(x, dtype=float)
    flat = [
        np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), x.shape)).ravel()
        for a in (x, y, travel, -1.0 if half_base is None else half_base)
    ]
    multi = MultiSurfaceGrid([grid], np.zeros(x.size, dtype=np.intp))
    out = np.empty((x.size, 9))
    kernels.patch_planes(
        multi.coefs, multi.grid_of, multi.constants, *flat, float(probe_radius),
        MIN_SECANT_M, out,
    )  # fmt: skip
    out = out.reshape(*x.shape, 9)
    pos[...] = out[..., 0:3]
    quat[..., 0:3] = out[..., 3:6]
    quat[..., 3] = 0.0
    if normal is not None:
        normal[...] = out[..., 6:9]


def patch_normal(quat: np.ndarray) -> np.ndarray:
    """Unit normal (world frame) of a plane with orientation ``quat`` (w, x, y, z)."""
    q = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack((2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)), axis=-1)
