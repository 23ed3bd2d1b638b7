"""The :class:`Road`: a height grid over a straight test road and what can be read off it.

Layout along x (m), from 0: a flat, level lead-in (``0 … lead_in_m``), a transition of
``taper_m`` over which random layers fade in (or a CRG surface is blended in), the scored
section (``scored_start_m … scored_end_m``, the road proper), the mirror-image transition,
and a flat run-out to ``length_m``. Across, ``y`` is centred on the road's centre line, left
positive. ``z[i, j]`` is the height at ``(x[j], y[i])``: row index along y, column index
along x, row 0 at y = −width/2 — the data layout of a MuJoCo heightfield.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from unsprung.road import cache

# by name: the package's own ``envelope`` is the function, not this module
from unsprung.road.envelope import cam_envelope, disc_envelope
from unsprung.road.envelope import envelope as sphere_envelope
from unsprung.road.iri import iri, iso8608_class
from unsprung.road.spec import ISO8608_PHI0_CPM
from unsprung.road.spectrum import (
    FIT_BAND_CPM,
    band_means,
    fit_power_law,
    track_coherence,
    track_psd,
)

#: Track of the bundled car, m: the separation of the coherence the CLI reports.
TRACK_WIDTH_M = 1.6
#: Bands (cycles/m) in which ``roads show`` reports the left/right coherence.
COHERENCE_BANDS_CPM = (0.1, 0.3, 1.0, 3.0, 10.0)


class Road:
    """Heights of a road on a regular grid, with its layout and the spec it came from.

    Parameters
    ----------
    name, description : str
        Name (the bundled file's stem, or the file's) and a one-line description.
    x : ndarray, shape (nx,)
        Grid along the road, m, starting at 0, uniform.
    y : ndarray, shape (ny,)
        Lateral grid, m, centred on 0, uniform, left positive.
    z : ndarray, shape (ny, nx)
        Heights, m.
    lead_in_m, scored_start_m, scored_end_m : float
        End of the flat lead-in and the x range of the scored section, m.
    A_spec, n_spec : float, optional
        Specified roughness coefficient (m³) and index of the random layer.
    band_cpm : tuple of float, optional
        Band of the random layer, cycles/m.
    iso8608_class : str, optional
        ISO 8608 class letter of the random layer.
    features : list of dict
        The features, as plain dicts (positions from the start of the scored section).
    source : Path, optional
        The TOML or CRG file.
    key : str, optional
        Content hash of the grid (cache key); envelopes are cached under it.
    from_cache : bool
        Whether the grid was read from the on-disk cache.
    """

    def __init__(
        self,
        name: str,
        description: str,
        x: np.ndarray,
        y: np.ndarray,
        z: np.ndarray,
        lead_in_m: float,
        scored_start_m: float,
        scored_end_m: float,
        *,
        A_spec: float | None = None,
        n_spec: float | None = None,
        band_cpm: tuple[float, float] | None = None,
        iso8608_class: str | None = None,
        features: list[dict] | tuple = (),
        source: Path | None = None,
        key: str | None = None,
        from_cache: bool = False,
    ):
        self.name = name
        self.description = description
        self.x = np.asarray(x, dtype=float)
        self.y = np.asarray(y, dtype=float)
        self.z = np.asarray(z, dtype=float)
        if self.z.shape != (self.y.size, self.x.size):
            raise ValueError(
                f"z has shape {self.z.shape}, expected (ny, nx) = ({self.y.size}, {self.x.size})"
            )
        self.lead_in_m = float(lead_in_m)
        self.scored_start_m = float(scored_start_m)
        self.scored_end_m = float(scored_end_m)
        self.A_spec = A_spec
        self.n_spec = n_spec
        self.band_cpm = tuple(band_cpm) if band_cpm is not None else None
        self.iso8608_class = iso8608_class
        self.features = [dict(f) for f in features]
        self.source = source
        self.key = key
        self.from_cache = from_cache
        self._envelopes: dict[tuple, np.ndarray] = {}
        self._meshes: dict[int, object] = {}  # trimesh.Trimesh by max_faces
        self._display: dict[int, tuple] = {}  # display_mesh arrays by max_faces

    def __repr__(self) -> str:
        return (
            f"Road({self.name!r}, {self.length_m:g} m × {self.width_m:g} m, scored"
            f" {self.scored_start_m:g}–{self.scored_end_m:g} m, grid {self.dx:g} × {self.dy:g} m)"
        )

    # --- geometry ---------------------------------------------------------------------

    @property
    def dx(self) -> float:
        """Grid spacing along x, m."""
        return float((self.x[-1] - self.x[0]) / (self.x.size - 1))

    @property
    def dy(self) -> float:
        """Grid spacing along y, m."""
        return float((self.y[-1] - self.y[0]) / (self.y.size - 1))

    @property
    def length_m(self) -> float:
        """Total length of the grid (lead-in to run-out), m."""
        return float(self.x[-1] - self.x[0])

    @property
    def width_m(self) -> float:
        """Width of the grid, m."""
        return float(self.y[-1] - self.y[0])

    @property
    def scored_length_m(self) -> float:
        """Length of the scored section, m."""
        return self.scored_end_m - self.scored_start_m

    @property
    def run_out_m(self) -> float:
        """Length of the flat run-out at the end, m."""
        return self.length_m - self.scored_end_m - (self.scored_start_m - self.lead_in_m)

    def height(self, x, y) -> np.ndarray:
        """Road height at ``(x, y)`` by bilinear interpolation, m (arrays broadcast).

        Points outside the grid take the height of the nearest edge.
        """
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        fx = np.clip((x - self.x[0]) / self.dx, 0.0, self.x.size - 1.0)
        fy = np.clip((y - self.y[0]) / self.dy, 0.0, self.y.size - 1.0)
        j = np.minimum(fx.astype(int), self.x.size - 2)
        i = np.minimum(fy.astype(int), self.y.size - 2)
        tx, ty = fx - j, fy - i
        z = self.z
        return (1 - ty) * ((1 - tx) * z[i, j] + tx * z[i, j + 1]) + ty * (
            (1 - tx) * z[i + 1, j] + tx * z[i + 1, j + 1]
        )

    def scored_columns(self) -> slice:
        """Column slice of the scored section (both ends included)."""
        j0 = int(round((self.scored_start_m - self.x[0]) / self.dx))
        j1 = int(round((self.scored_end_m - self.x[0]) / self.dx))
        return slice(j0, j1 + 1)

    def track(self, y: float) -> np.ndarray:
        """Heights of the scored section along the line at lateral position ``y``, m
        (linear between grid rows)."""
        cols = self.scored_columns()
        return self.height(self.x[cols], np.full(self.x[cols].size, float(y)))

    # --- spectra ----------------------------------------------------------------------

    def psd(self, y=0.0, band=None) -> tuple[np.ndarray, np.ndarray]:
        """One-sided Welch PSD of the track(s) at ``y`` over the scored section.

        Parameters
        ----------
        y : float or sequence of float
            Lateral position(s), m; several tracks' PSDs are averaged.
        band : tuple of float, optional
            Keep only frequencies within (lo, hi), cycles/m. The Welch segment is four
            wavelengths of ``lo`` (default 0.1 cycles/m), at most the scored length.

        Returns
        -------
        phi : ndarray
            Spatial frequency, cycles/m.
        G : ndarray
            PSD, m³ (m² per cycle/m).
        """
        ys = np.atleast_1d(np.asarray(y, dtype=float))
        lo = band[0] if band is not None else FIT_BAND_CPM[0]
        phi, G = track_psd(np.stack([self.track(v) for v in ys]), self.dx, lo)
        if band is not None:
            keep = (phi >= band[0]) & (phi <= band[1])
            phi, G = phi[keep], G[keep]
        return phi, G

    def fit_psd(self, y=0.0, band=FIT_BAND_CPM) -> tuple[float, float]:
        """Fit ``G = A·φ^-n`` to the Welch PSD of the track(s) at ``y``; returns (A m³, n)."""
        phi, G = self.psd(y, band)
        return fit_power_law(phi, G, band)

    def coherence(
        self, separation_m: float = TRACK_WIDTH_M, band_lo_cpm: float = FIT_BAND_CPM[0]
    ) -> tuple[np.ndarray, np.ndarray]:
        """Magnitude-squared coherence of the tracks at ``±separation_m/2`` (Welch).

        Returns
        -------
        phi : ndarray
            Spatial frequency, cycles/m.
        msc : ndarray
            Coherence γ² in [0, 1] (a Welch estimate: incoherent tracks read ≈ 1/segments).
        """
        half = separation_m / 2.0
        return track_coherence(self.track(half), self.track(-half), self.dx, band_lo_cpm)

    @property
    def rms_m(self) -> float:
        """RMS of the centre-line height over the scored section about its mean, m."""
        return float(np.std(self.track(0.0)))

    def summary(self, band=FIT_BAND_CPM) -> dict:
        """The ``roads show --json`` dict: scored length, grid, RMS, spec and fitted (A, n)."""
        try:
            A_fit, n_fit = self.fit_psd(0.0, band)
        except ValueError:
            A_fit = n_fit = None
        phi, msc = self.coherence(TRACK_WIDTH_M, band[0])
        bands = band_means(phi, msc, COHERENCE_BANDS_CPM)
        half = TRACK_WIDTH_M / 2
        # each wheel track's IRI, and the ISO 8608 class of the fitted G at φ0
        iri_m_per_km = {side: iri(self.track(y), self.dx) for side, y in (("left", half),
                        ("right", -half))}  # fmt: skip
        g0 = A_fit * ISO8608_PHI0_CPM**-n_fit if A_fit else None
        fitted_class = iso8608_class(g0) if g0 else None
        return {
            "name": self.name,
            "description": self.description,
            "length_m": self.scored_length_m,
            "width_m": self.width_m,
            "dx_m": self.dx,
            "dy_m": self.dy,
            "rms_m": self.rms_m,
            "A_spec": self.A_spec,
            "n_spec": self.n_spec,
            "A_fit": A_fit,
            "n_fit": n_fit,
            "band_cpm": list(band),
            "iso8608_class": self.iso8608_class,
            "iso8608_class_fit": fitted_class,
            "iri_m_per_km": iri_m_per_km,
            "total_length_m": self.length_m,
            "lead_in_m": self.lead_in_m,
            "scored_start_m": self.scored_start_m,
            "scored_end_m": self.scored_end_m,
            "coherence_1p6m": [
                {"band_cpm": [lo, hi], "msc": v}
                for lo, hi, v in zip(
                    COHERENCE_BANDS_CPM[:-1], COHERENCE_BANDS_CPM[1:], bands, strict=True
                )
            ],
            "features": self.features,
        }

    # --- tyre envelope ----------------------------------------------------------------

    def envelope(self, radius: float, width: float = 0.0, shape: str = "sphere") -> np.ndarray:
        """Height of the lowest point of a rigid wheel resting on the road, m, shape (ny, nx).

        Parameters
        ----------
        radius : float
            Wheel radius, m; the centre rests at ``envelope + radius``.
        width : float
            For a sphere: 0, or > 0 for a capsule (the sphere swept along y over ``width``
            m). For a disc: the tyre's width, m.
        shape : {"sphere", "disc"}
            A rigid sphere (or capsule) or a rigid disc of ``width`` (a cylinder, axis along
            y).

        Notes
        -----
        Exact grey-scale dilations (see :mod:`unsprung.road.envelope`); grid points outside
        the road do not support the wheel. Cached in memory and on disk.
        """
        radius, width = float(radius), float(width)
        if shape not in ("sphere", "disc"):
            raise ValueError(f"shape must be sphere or disc, got {shape!r}")
        # the sphere's key is as it always was, so existing cache entries stay valid
        parts = (f"{radius:.12g}", f"{width:.12g}") + (() if shape == "sphere" else (shape, "0"))
        if shape == "sphere":
            return self._cached(
                parts, lambda: sphere_envelope(self.z, self.dx, self.dy, radius, width)
            )
        return self._cached(parts, lambda: disc_envelope(self.z, self.dx, self.dy, radius, width))

    def cam_envelope(self, a_e: float, b_e: float, c_e: float, width: float) -> np.ndarray:
        """Lowest point of a tyre's elliptical cam resting on the road, m, shape (ny, nx).

        The cam of semi-axes ``a_e`` (along x), ``b_e`` (m) and exponent ``c_e``, averaged over
        the rows within ``width`` m (:func:`unsprung.road.envelope.cam_envelope`). Cached in
        memory and on disk.
        """
        parts = ("cam", *(f"{float(v):.12g}" for v in (a_e, b_e, c_e, width)))
        return self._cached(
            parts,
            lambda: cam_envelope(self.z, self.dx, self.dy, a_e, b_e, c_e, width),
        )

    def _cached(self, parts: tuple[str, ...], compute) -> np.ndarray:
        """An envelope from memory, the disk cache (under the grid's key) or ``compute()``."""
        if parts in self._envelopes:
            return self._envelopes[parts]
        key = cache.digest("envelope", self.key, *parts) if self.key else None
        env = cache.load(key, self.z.shape) if key else None
        if env is None:
            env = compute()
            if key:
                cache.store(key, env)
        env.flags.writeable = False
        self._envelopes[parts] = env
        return env

    # --- output -----------------------------------------------------------------------

    def window(
        self,
        start_m: float,
        length_m: float,
        lead_in_m: float = 12.0,
        run_out_m: float = 6.0,
        taper_m: float = 2.0,
    ) -> Road:
        """A piece of the scored section as a road of its own, between flat ends.

        Parameters
        ----------
        start_m, length_m : float
            Where the piece starts (from the start of the scored section) and its length, m.
        lead_in_m, run_out_m : float
            Flat road before and after it, m.
        taper_m : float
            Raised-cosine fade of the piece's ends to zero height, m (part of the piece).
        """
        i0 = int(round((self.scored_start_m + start_m) / self.dx))
        n = int(round(length_m / self.dx)) + 1
        if start_m < 0 or i0 + n > self.x.size or length_m <= 2 * taper_m:
            raise ValueError(f"window {start_m:g} + {length_m:g} m does not fit {self.name}")
        piece = self.z[:, i0 : i0 + n].copy()
        n_t = int(round(taper_m / self.dx))
        ramp = 0.5 * (1 - np.cos(np.pi * np.arange(n_t) / n_t))
        piece[:, :n_t] *= ramp
        piece[:, n - n_t :] *= ramp[::-1]
        n_lead, n_out = int(round(lead_in_m / self.dx)), int(round(run_out_m / self.dx))
        ny = self.y.size
        z = np.hstack([np.zeros((ny, n_lead)), piece, np.zeros((ny, n_out))])
        x = np.arange(z.shape[1]) * self.dx
        lead = n_lead * self.dx
        return Road(f"{self.name}[{start_m:g}+{length_m:g}]", f"window of {self.name}", x, self.y,
                    z, lead, lead, lead + (n - 1) * self.dx)  # fmt: skip

    def to_trimesh(self, max_faces: int = 400_000):
        """A :class:`trimesh.Trimesh` of the surface, regularly decimated to ≤ ``max_faces``.

        The mesh is built once per ``max_faces`` and shared (so are the normals trimesh
        caches on it): do not modify it.
        """
        from unsprung.road.mesh import road_mesh

        if max_faces not in self._meshes:
            self._meshes[max_faces] = road_mesh(self, max_faces)
        return self._meshes[max_faces]

    def display_mesh(self, max_faces: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertices (float32, m), faces (uint32) and vertex normals (float32) of the mesh of
        :meth:`to_trimesh`, for a viewer; built once per ``max_faces`` and shared.

        Kept instead of the mesh: a trimesh object caches the arrays behind its normals
        (triangles, face normals, angles), 12 MB for 50 000 faces against 1.2 MB here.
        """
        from unsprung.road.mesh import road_mesh

        if max_faces not in self._display:
            mesh = self._meshes.get(max_faces)
            mesh = road_mesh(self, max_faces) if mesh is None else mesh
            self._display[max_faces] = (
                mesh.vertices.astype(np.float32),
                mesh.faces.astype(np.uint32),
                mesh.vertex_normals.astype(np.float32),
            )
        return self._display[max_faces]

    def export(self, path, format: str | None = None, max_faces: int = 400_000) -> Path:
        """Write the road to ``path`` atomically; the format defaults to the file suffix.

        Formats: ``csv`` (``x_m, z_left_m, z_center_m, z_right_m``: tracks at y = +0.8, 0,
        −0.8 m), ``npz`` (``x``, ``y``, ``z``), ``stl``/``obj``/``ply``/``glb`` (decimated
        mesh), ``crg`` (OpenCRG, full grid).
        """
        from unsprung.road.mesh import export_road

        return export_road(self, path, format, max_faces)
