"""OpenCRG import and export through ``pycrg`` (bindings of the ASAM OpenCRG C library).

Reading: the file is loaded as the OpenCRG tools load it (its modifiers, or OpenCRG's
defaults, applied) and the elevation at the grid nodes is taken from ``pycrg``
(``z + ref_z + bank·v``, what ``uv_to_z`` returns there); between nodes both interpolate
bilinearly, so heights agree everywhere. The reference line is straightened: the road is
``x`` along u and ``y`` along v (heading and curvature dropped — a ride study, not a
handling one). A grid finer than the requested spacing is kept as it is; a coarser one is
refined by an integer factor (``du/k`` ≤ dx), which reproduces the bilinear surface exactly.

Writing: the whole road grid (lead-in and run-out included) as a straight reference line
with an empty ``$ROAD_CRG_MODS`` section (so readers keep the data where it is), single
precision binary (KRBI), and the road's layout in ``unsprung-meta`` comment lines so that
:func:`unsprung.road.load_road` restores it without adding another lead-in.

A damaged file is rejected with a message naming it: one that OpenCRG refuses, and one it
accepts but whose binary block is the wrong size or holds absurd values (a line-ending
conversion of a KRBI file does exactly that, and ``pycrg`` 2.2 still loads it).
"""

from __future__ import annotations

import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pycrg

from unsprung.errors import InputError
from unsprung.fileio import write_bytes

#: Largest |elevation| accepted from a CRG file, m: a road surface, not a mountain.
MAX_ABS_ELEVATION_M = 1.0e4
#: Largest height step between neighbouring grid points a road may have, m (a choice:
#: twice a tall kerb; a scan at 1–2 cm spacing has steps of millimetres).
MAX_STEP_M = 0.5
META_PREFIX = "unsprung-meta "
_META_CHUNK = 56
_HEADER_END = b"$" * 72
_BINARY_BYTES = {"KRBI": 4, "KDBI": 8}


@dataclass(frozen=True)
class CrgSurface:
    """Elevations of a CRG file on a regular grid.

    Attributes
    ----------
    path : Path
        The file.
    u : ndarray, shape (nu,)
        Positions along the reference line, m (the file's own u).
    v : ndarray, shape (nv,)
        Lateral positions, m, left positive.
    z : ndarray, shape (nv, nu)
        Elevation, m; row index along v, column index along u.
    du, dv : float
        Grid spacing along u and v, m (the file's increments, or a fraction of them).
    meta : dict or None
        The ``unsprung-meta`` block of a file written by :func:`write_crg`.
    """

    path: Path
    u: np.ndarray
    v: np.ndarray
    z: np.ndarray
    du: float
    dv: float
    meta: dict | None = None


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


class _Messages:
    """Collect OpenCRG messages instead of letting them reach stderr."""

    def __init__(self):
        self.lines: list[str] = []

    def __enter__(self):
        pycrg.set_message_callback(lambda level, text: self.lines.append(_one_line(text)))
        return self

    def __exit__(self, *exc):
        pycrg.clear_message_callback()


def _check_binary_size(path: Path) -> None:
    """Reject a binary CRG whose data block is not the size its header declares."""
    try:
        header = pycrg.read_header(path)
        raw = path.read_bytes()
    except Exception:  # the loader reports unreadable files itself
        return
    size = _BINARY_BYTES.get(str(header.data_format).upper())
    road = header.road or {}
    if size is None or "reference_line_increment" not in road:
        return
    start, end = road.get("reference_line_start_u"), road.get("reference_line_end_u")
    inc = road["reference_line_increment"]
    if start is None or end is None or not inc:
        return
    nu = int(round((end - start) / inc)) + 1
    columns = sum(1 for c in header.channels if c.kind == "D")
    block = -(-nu * columns * size // 80) * 80
    at = raw.find(_HEADER_END)
    if at < 0:
        return
    data = raw[at + len(_HEADER_END) :].lstrip(b"\r\n")
    if len(data) != block:
        raise InputError(
            f"{path}: damaged OpenCRG file: its {header.data_format} data block is {len(data)}"
            f" bytes, the header declares {nu} × {columns} values = {block} bytes (a text-mode"
            " copy or line-ending conversion of a binary file does this)"
        )


def _read_meta(path: Path) -> dict | None:
    try:
        comment = pycrg.read_header(path).comment or ""
    except Exception:
        return None
    chunks = [ln[len(META_PREFIX) :] for ln in comment.splitlines() if ln.startswith(META_PREFIX)]
    if not chunks:
        return None
    try:
        meta = json.loads("".join(chunks))
    except ValueError:
        return None
    return meta if isinstance(meta, dict) else None


def _window(axis: np.ndarray, window: tuple[float, float] | None, where: str, path: Path):
    """Index slice of the nodes of ``axis`` inside ``window`` (both ends inclusive)."""
    if window is None:
        return slice(None)
    lo, hi = window
    step = axis[1] - axis[0]
    tol = 1e-6 * step
    if lo < axis[0] - tol or hi > axis[-1] + tol:
        raise InputError(
            f"{where}: window [{lo:g}, {hi:g}] m is outside {path.name}'s"
            f" {axis[0]:g}…{axis[-1]:g} m"
        )
    i0 = int(np.ceil((lo - axis[0]) / step - 1e-6))
    i1 = int(np.floor((hi - axis[0]) / step + 1e-6))
    if i1 - i0 < 1:
        raise InputError(f"{where}: window [{lo:g}, {hi:g}] m holds fewer than 2 grid nodes")
    return slice(i0, i1 + 1)


def _interp_axis(new: np.ndarray, old: np.ndarray, values: np.ndarray, axis: int) -> np.ndarray:
    """Linear interpolation of ``values`` from ``old`` to ``new`` positions along ``axis``."""
    moved = np.moveaxis(values, axis, -1)
    flat = moved.reshape(-1, old.size)
    out = np.stack([np.interp(new, old, row) for row in flat])
    return np.moveaxis(out.reshape(*moved.shape[:-1], new.size), -1, axis)


def _refine(axis: np.ndarray, step: float, values: np.ndarray, max_step: float, index: int):
    """Refine a regular axis by the smallest integer factor k giving ``step/k ≤ max_step``."""
    k = max(1, math.ceil(step / max_step - 1e-9))
    if k == 1:
        return axis, step, values
    fine = axis[0] + np.arange((axis.size - 1) * k + 1) * (step / k)
    fine[-1] = axis[-1]
    return fine, step / k, _interp_axis(fine, axis, values, index)


def _regular_v(v: np.ndarray, dv: float, z: np.ndarray, max_step: float):
    """Put explicitly positioned long sections (``dv`` = 0) on a regular grid in v.

    If every position is a whole number of the smallest gap from the first, that gap is the
    grid (the file's nodes are grid nodes and the surface is reproduced exactly); otherwise
    the sections are resampled linearly at ``max_step`` (not exact between them).
    """
    if dv > 0:
        return v, dv, z
    base = float(np.diff(v).min())
    k = (v - v[0]) / base
    if np.allclose(k, np.round(k), atol=1e-6):
        n = int(round(k[-1])) + 1
    else:
        base = min(max_step, base)
        n = math.ceil((v[-1] - v[0]) / base - 1e-9) + 1
    reg = np.linspace(v[0], v[-1], n)
    return reg, float((v[-1] - v[0]) / (n - 1)), _interp_axis(reg, v, z, 0)


def read_crg(
    path: str | Path,
    u_window_m: tuple[float, float] | None = None,
    v_window_m: tuple[float, float] | None = None,
    max_du_m: float = 0.02,
    max_dv_m: float = 0.02,
    source: str | None = None,
) -> CrgSurface:
    """Read an OpenCRG file's elevation grid.

    Parameters
    ----------
    path : str or Path
        The ``.crg`` file.
    u_window_m, v_window_m : tuple of float, optional
        Cut to the nodes within [lo, hi] of u (the file's own u) and of v, m.
    max_du_m, max_dv_m : float
        Largest grid spacing, m: a coarser file grid is refined by an integer factor.
    source : str, optional
        The road file naming the window, for error messages (default: the CRG file).

    Raises
    ------
    InputError
        Missing, unreadable, damaged or implausible file, or a window outside it.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    _check_binary_size(path)
    with _Messages() as messages:
        try:
            with pycrg.DataSet.open(path) as dataset:
                grid = dataset.grid()
                du, dv = dataset.increments()
        except (pycrg.OpenCRGError, OSError, ValueError) as exc:
            reason = _one_line(exc) or "; ".join(messages.lines) or type(exc).__name__
            raise InputError(f"{path}: not a readable OpenCRG file: {reason}") from None
    u, v, z = grid.u, grid.v, grid.elevation
    if not np.all(np.isfinite(z)):
        iu, iv = np.argwhere(~np.isfinite(z))[0]
        raise InputError(
            f"{path}: OpenCRG elevation is not finite at u = {u[iu]:g} m, v = {v[iv]:g} m"
        )
    worst = float(np.max(np.abs(z)))
    if worst > MAX_ABS_ELEVATION_M:
        raise InputError(
            f"{path}: damaged OpenCRG file: elevations reach {worst:.3g} m"
            f" (more than {MAX_ABS_ELEVATION_M:g} m)"
        )
    _check_steps(path, u, v, z)
    z = z.T  # (nv, nu)
    v, dv, z = _regular_v(v, dv, z, max_dv_m)
    prefix = f"{source}: field 'surface.crg." if source else f"{path}: field '"
    cu = _window(u, u_window_m, prefix + "u_window_m'", path)
    cv = _window(v, v_window_m, prefix + "v_window_m'", path)
    u, v, z = u[cu], v[cv], z[cv, cu]
    u, du, z = _refine(u, du, z, max_du_m, 1)
    v, dv, z = _refine(v, dv, z, max_dv_m, 0)
    meta = _read_meta(path) if u_window_m is None and v_window_m is None else None
    return CrgSurface(path=path, u=u, v=v, z=np.ascontiguousarray(z), du=du, dv=dv, meta=meta)


def _check_steps(path: Path, u: np.ndarray, v: np.ndarray, z: np.ndarray) -> None:
    """Reject a height step between neighbouring points that no road has (a damaged value).

    ``z`` is (nu, nv). A kerb is ~0.2 m; a single flipped bit in a binary value makes
    steps of metres to 1e38 m. Steps up to :data:`MAX_STEP_M` pass.
    """
    for axis, name in ((0, "u"), (1, "v")):
        if z.shape[axis] < 2:
            continue
        step = np.abs(np.diff(z, axis=axis))
        worst = np.unravel_index(int(np.argmax(step)), step.shape)
        if step[worst] > MAX_STEP_M:
            iu, iv = worst
            raise InputError(
                f"{path}: damaged OpenCRG file: the elevation jumps {step[worst]:.3g} m between"
                f" neighbouring points along {name} at u = {u[iu]:g} m, v = {v[iv]:g} m (more"
                f" than {MAX_STEP_M:g} m)"
            )


def crg_meta(road) -> dict:
    """The layout and spec values of ``road`` that a CRG file cannot hold itself."""
    return {
        "name": road.name,
        "description": road.description,
        "lead_in_m": road.lead_in_m,
        "scored_start_m": road.scored_start_m,
        "scored_end_m": road.scored_end_m,
        "A_spec": road.A_spec,
        "n_spec": road.n_spec,
        "band_cpm": road.band_cpm,
        "iso8608_class": road.iso8608_class,
        "features": road.features,
    }


def write_crg(road, path: str | Path) -> None:
    """Write ``road`` as an OpenCRG file (KRBI), atomically.

    The elevation is stored in single precision (OpenCRG keeps it so whatever the format):
    heights round-trip within 1e-7 m for |z| < 1 m.
    """
    path = Path(path)
    text = json.dumps(crg_meta(road), separators=(",", ":"))
    comment = [f"unsprung road {road.name!r}", _one_line(road.description)[:70]]
    comment += [META_PREFIX + text[i : i + _META_CHUNK] for i in range(0, len(text), _META_CHUNK)]
    comment = [line[:72] if not line.startswith(META_PREFIX) else line for line in comment]
    with tempfile.TemporaryDirectory() as tmp:
        staged = Path(tmp) / "road.crg"
        pycrg.write(
            staged,
            road.z.T,
            du=road.dx,
            v=road.y,
            u0=float(road.x[0]),
            fmt="KRBI",
            comment=[c.lstrip("$") for c in comment],
            mods={},
        )
        write_bytes(path, staged.read_bytes())
