"""Road files: the TOML schema, its validation, and the normalised :class:`RoadSpec`.

A road file describes a straight test road: its scored section (``length_m`` × ``width_m``)
between a flat lead-in and a flat run-out, the grid it is sampled on, and a surface made of
layers that add up — one random layer (``roughness`` or ``iso8608``), any number of typed
``features`` (corrugations, potholes, bumps), and optionally a measured ``crg`` surface.
``docs/roads.md`` documents every field. Positions of features are measured from the start
of the scored section (``s = x − scored_start_m``); ``y`` is lateral, left positive, 0 on the
centre line.

Every problem is an :class:`~unsprung.errors.InputError` whose one-line message names the
file, the field (dotted TOML path, e.g. ``surface.features[1].depth_m``) and the value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from unsprung import fileio
from unsprung.errors import InputError

#: ISO 8608 class means G(φ0) at φ0 = 0.1 cycles/m, m³ (ISO 8608:2016, Table 1).
ISO8608_G0_M3 = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}
#: Reference spatial frequency of ISO 8608, cycles/m.
ISO8608_PHI0_CPM = 0.1
#: The largest roughness coefficient a road may state, m³ (``_roughness``).
ROUGHNESS_MAX_M3 = 1.0
#: The least road index a road may state (``_roughness``). The lateral weights of the
#: synthesis take an incomplete beta function of n/2, which underflows once n/2 is
#: subnormal (a fuzzed n = 2.2e-308, the least normal double, gave NaN heights). Below
#: 1e-3 the spectrum φ^-n is flat to 1.1 % over five decades of φ, so no road shape is
#: lost (the bundled roads: 1.6–2.9).
ROUGHNESS_MIN_N = 1e-3
#: ISO 8608 waviness: G(φ) = G(φ0)·(φ/φ0)^-2.
ISO8608_N = 2.0

DEFAULT_DX_M = 0.02
DEFAULT_DY_M = 0.02
DEFAULT_LEAD_IN_M = 20.0
DEFAULT_RUN_OUT_M = 15.0
DEFAULT_TAPER_M = 5.0
#: Default band of a random layer, cycles/m: an octave beyond the 0.1–10 cycles/m fit band on
#: each side (so a Welch fit over 0.1–10 sees no band edge), wavelengths 5 cm to 20 m.
DEFAULT_BAND_CPM = (0.05, 20.0)

FEATURE_TYPES = ("corrugations", "potholes", "bump")
CORRUGATION_PROFILES = ("sine", "bump")
BUMP_PROFILES = ("cosine", "half_sine")
#: Largest crest-line angle of corrugations, deg; beyond it crests run nearly along the road.
MAX_CORRUGATION_ANGLE_DEG = 60.0
#: Largest height grid a road file may ask for (cells): 2e7 doubles are 160 MB, and the
#: envelope and the physics surface each need as much again.
MAX_GRID_CELLS = 20_000_000
#: Relative tolerance of "a multiple of the grid spacing".
_GRID_TOLERANCE = 1e-6


def iso8608_class_bounds(letter: str) -> tuple[float, float]:
    """Lower and upper G(φ0) of an ISO 8608 class, m³: geometric means with its neighbours.

    Neighbouring class means differ by a factor 4, so a class spans its mean ÷2 to ×2 (ISO
    writes class A from 0 and class H up to infinity; the factor-2 pattern is the stricter).
    """
    g0 = ISO8608_G0_M3[letter]
    return g0 / 2.0, g0 * 2.0


@dataclass(frozen=True)
class Roughness:
    """A random layer whose longitudinal tracks have the one-sided PSD ``A·φ^-n`` in a band.

    Attributes
    ----------
    A_m3 : float
        Roughness coefficient, G at φ = 1 cycle/m, m³ (m² per cycle/m).
    n : float
        Road index (waviness), the negative slope of log G against log φ.
    band_cpm : tuple of float
        Spatial-frequency band (lo, hi) of the layer, cycles/m; the PSD is zero outside.
    iso_class : str or None
        ISO 8608 class letter when the layer was given as ``iso8608``.
    fit_to : {"layer", "profile"}
        What ``A_m3`` and ``n`` describe: the random layer alone (default), or the whole
        scored profile along the wheel tracks, random layer plus features — then the layer's
        amplitude is scaled until the profile's fit returns ``A_m3`` (Table 2.3's numbers are
        fits of measured profiles, features and all).
    """

    A_m3: float
    n: float
    band_cpm: tuple[float, float]
    iso_class: str | None = None
    fit_to: str = "layer"


@dataclass(frozen=True)
class CrgSource:
    """A measured surface from an OpenCRG file, optionally cut to a window in u and v (m)."""

    path: Path
    u_window_m: tuple[float, float] | None = None
    v_window_m: tuple[float, float] | None = None


@dataclass(frozen=True)
class RoadSpec:
    """A validated road file. Lengths in m; ``length_m`` is the scored section.

    For a ``crg`` surface ``length_m``, ``width_m``, ``dx_m`` and ``dy_m`` are ``None`` here
    and come from the CRG file when the road is built.
    """

    name: str
    description: str
    length_m: float | None
    width_m: float | None
    dx_m: float
    dy_m: float
    seed: int
    lead_in_m: float = DEFAULT_LEAD_IN_M
    run_out_m: float = DEFAULT_RUN_OUT_M
    taper_m: float = DEFAULT_TAPER_M
    roughness: Roughness | None = None
    features: tuple[dict, ...] = ()
    crg: CrgSource | None = None
    source: Path | None = field(default=None, compare=False)

    def without_features(self) -> RoadSpec:
        """The same road with its features removed (roughness and CRG kept)."""
        return replace(self, features=())

    def normalised(self) -> dict:
        """A JSON-ready dict of everything that determines the grid (the cache key's input)."""
        rough = self.roughness
        return {
            "length_m": self.length_m,
            "width_m": self.width_m,
            "dx_m": self.dx_m,
            "dy_m": self.dy_m,
            "seed": self.seed,
            "lead_in_m": self.lead_in_m,
            "run_out_m": self.run_out_m,
            "taper_m": self.taper_m,
            "roughness": None
            if rough is None
            else {
                "A_m3": rough.A_m3,
                "n": rough.n,
                "band_cpm": list(rough.band_cpm),
                # only where set, so the cache keys of the other roads stay as they were
                **({"fit_to": rough.fit_to} if rough.fit_to != "layer" else {}),
            },
            "features": [dict(f) for f in self.features],
            "crg": None
            if self.crg is None
            else {
                "path": str(self.crg.path),
                "u_window_m": self.crg.u_window_m,
                "v_window_m": self.crg.v_window_m,
            },
        }


# --------------------------------------------------------------------------- field reading


def _type_name(value: Any) -> str:
    return type(value).__name__


class _Table:
    """Typed access to one TOML table; every error names the file and the dotted field."""

    def __init__(self, path: Path | str, data: dict, prefix: str = ""):
        self.path = path
        self.data = data
        self.prefix = prefix
        self.used: set[str] = set()

    def name(self, key: str) -> str:
        return f"{self.prefix}{key}"

    def fail(self, key: str, message: str) -> InputError:
        return InputError(f"{self.path}: field {self.name(key)!r}: {message}")

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, required: bool = True, default: Any = None) -> Any:
        self.used.add(key)
        if key not in self.data:
            if required:
                raise InputError(f"{self.path}: missing field {self.name(key)!r}")
            return default
        return self.data[key]

    def number(
        self,
        key: str,
        default: float | None = None,
        *,
        required: bool = True,
        minimum: float | None = None,
        positive: bool = False,
        maximum: float | None = None,
    ) -> float | None:
        value = self.raw(key, required=required and default is None, default=default)
        if value is None:
            return None
        return self.check_number(key, value, minimum=minimum, positive=positive, maximum=maximum)

    def check_number(
        self,
        key: str,
        value: Any,
        *,
        minimum: float | None = None,
        positive: bool = False,
        maximum: float | None = None,
    ) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"expected a number, got {value!r} ({_type_name(value)})")
        value = float(value)
        if not math.isfinite(value):
            raise self.fail(key, f"must be finite, got {value!r}")
        if positive and value <= 0:
            raise self.fail(key, f"must be > 0, got {value:g}")
        if minimum is not None and value < minimum:
            raise self.fail(key, f"must be ≥ {minimum:g}, got {value:g}")
        if maximum is not None and value > maximum:
            raise self.fail(key, f"must be ≤ {maximum:g}, got {value:g}")
        return value

    def integer(self, key: str, default: int | None = None) -> int:
        value = self.raw(key, required=default is None, default=default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key, f"expected an integer, got {value!r} ({_type_name(value)})")
        if value < 0:
            raise self.fail(key, f"must be ≥ 0, got {value}")
        return value

    def string(self, key: str, default: str | None = None, choices: tuple | None = None) -> str:
        value = self.raw(key, required=default is None, default=default)
        if not isinstance(value, str):
            raise self.fail(key, f"expected a string, got {value!r} ({_type_name(value)})")
        if choices is not None and value not in choices:
            raise self.fail(key, f"got {value!r}; expected one of {', '.join(choices)}")
        return value

    def numbers(self, key: str, *, required: bool = True, default: Any = None) -> list[float]:
        """A number or a non-empty array of numbers, as a list."""
        value = self.raw(key, required=required, default=default)
        if value is None:
            return []
        items = value if isinstance(value, list) else [value]
        if not items:
            raise self.fail(key, "expected a number or a non-empty array of numbers, got []")
        return [self.check_number(f"{key}[{i}]", v) for i, v in enumerate(items)]

    def pair(self, key: str, default: Any = None, *, required: bool = True) -> tuple | None:
        value = self.raw(key, required=required and default is None, default=default)
        if value is None:
            return None
        if not isinstance(value, list | tuple) or len(value) != 2:
            raise self.fail(key, f"expected [low, high], got {value!r}")
        lo, hi = (self.check_number(key, v) for v in value)
        if not lo < hi:
            raise self.fail(key, f"expected low < high, got [{lo:g}, {hi:g}]")
        return lo, hi

    def table(self, key: str, required: bool = False) -> _Table | None:
        value = self.raw(key, required=required)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a table, got {value!r} ({_type_name(value)})")
        return _Table(self.path, value, f"{self.prefix}{key}.")

    def finish(self) -> None:
        """Reject keys nobody read (typos), naming the first."""
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise InputError(
                f"{self.path}: unknown field {self.name(unknown[0])!r}"
                f" (known here: {', '.join(sorted(self.used))})"
            )


# --------------------------------------------------------------------------- layers


def _roughness(t: _Table, nyquist_cpm: float) -> Roughness:
    # at most 1 m³: 1500 × the top of ISO 8608's class H (6.6e-4 m³ at n = 2), and far
    # below where the synthesised heights would overflow (a fuzzed 9e74 gave inf)
    A = t.number("A_m3", positive=True, maximum=ROUGHNESS_MAX_M3)
    n = t.number("n", minimum=ROUGHNESS_MIN_N, maximum=6.0)
    band = _band(t, nyquist_cpm)
    fit_to = t.string("fit_to", "layer", choices=("layer", "profile"))
    t.finish()
    return Roughness(A_m3=A, n=n, band_cpm=band, fit_to=fit_to)


def _iso8608(t: _Table, nyquist_cpm: float) -> Roughness:
    letter = t.string("class", choices=tuple(ISO8608_G0_M3))
    band = _band(t, nyquist_cpm)
    t.finish()
    g0 = ISO8608_G0_M3[letter]
    # G(φ) = G(φ0)·(φ/φ0)^-2 = A·φ^-2 with A = G(φ0)·φ0²
    return Roughness(
        A_m3=g0 * ISO8608_PHI0_CPM**ISO8608_N, n=ISO8608_N, band_cpm=band, iso_class=letter
    )


def _band(t: _Table, nyquist_cpm: float) -> tuple[float, float]:
    lo, hi = t.pair("band_cpm", DEFAULT_BAND_CPM)
    if lo <= 0:
        raise t.fail("band_cpm", f"lower edge must be > 0 cycles/m, got {lo:g}")
    if hi > nyquist_cpm * (1 + 1e-9):
        raise t.fail(
            "band_cpm",
            f"upper edge {hi:g} cycles/m is above the grid's Nyquist frequency"
            f" {nyquist_cpm:g} cycles/m (1 / (2·dx_m))",
        )
    return lo, hi


def _crg(t: _Table, toml_path: Path | None) -> CrgSource:
    rel = t.string("path")
    base = toml_path.parent if toml_path is not None else Path.cwd()
    path = (base / rel).resolve() if not Path(rel).is_absolute() else Path(rel)
    if not path.is_file():
        raise t.fail("path", f"no such file: {rel!r} (resolved to {path})")
    u = t.pair("u_window_m", required=False)
    v = t.pair("v_window_m", required=False)
    t.finish()
    return CrgSource(path=path, u_window_m=u, v_window_m=v)


# --------------------------------------------------------------------------- features


def _inside(t: _Table, key: str, lo: float, hi: float, extent: tuple[float, float], what: str):
    """Raise unless [lo, hi] lies within ``extent`` (the scored length, or the width)."""
    a, b = extent
    tol = 1e-9 * max(1.0, abs(a), abs(b))
    region = "the scored section" if a == 0 else "the road's width"
    if lo < a - tol or hi > b + tol:
        raise t.fail(key, f"{what} spans {lo:g}…{hi:g} m, outside {region} ({a:g}…{b:g} m)")


def _corrugations(t: _Table, length: float, width: float) -> dict:
    start = t.number("start_m", minimum=0.0)
    end = t.number("end_m", positive=True)
    if end <= start:
        raise t.fail("end_m", f"must be > start_m ({start:g}), got {end:g}")
    _inside(t, "end_m", start, end, (0.0, length), "the corrugated stretch")
    height = t.number("height_m", positive=True)
    spacing = t.number("spacing_m", positive=True)
    profile = t.string("profile", "sine", CORRUGATION_PROFILES)
    bump_length = None
    if profile == "bump":
        bump_length = t.number("bump_length_m", positive=True)
        if bump_length > spacing:
            raise t.fail("bump_length_m", f"must be ≤ spacing_m ({spacing:g}), got {bump_length:g}")
    angles = t.numbers("angle_deg", required=False, default=0.0)
    for i, a in enumerate(angles):
        if abs(a) > MAX_CORRUGATION_ANGLE_DEG:
            raise t.fail(
                f"angle_deg[{i}]" if len(angles) > 1 else "angle_deg",
                f"must be within ±{MAX_CORRUGATION_ANGLE_DEG:g}°, got {a:g}",
            )
    ramp = t.number("ramp_m", spacing, minimum=0.0)
    if 2 * ramp > end - start:
        raise t.fail("ramp_m", f"two ramps ({2 * ramp:g} m) exceed the stretch ({end - start:g} m)")
    t.finish()
    return {
        "type": "corrugations",
        "start_m": start,
        "end_m": end,
        "height_m": height,
        "spacing_m": spacing,
        "profile": profile,
        "bump_length_m": bump_length,
        "angle_deg": angles,
        "ramp_m": ramp,
    }


def _potholes(t: _Table, length: float, width: float) -> dict:
    xs = t.numbers("x_m")
    ys = t.numbers("y_m")
    if len(ys) == 1:
        ys = ys * len(xs)
    if len(ys) != len(xs):
        raise t.fail("y_m", f"expected 1 or {len(xs)} values (one per x_m), got {len(ys)}")
    depth = t.number("depth_m", positive=True)
    plen = t.number("length_m", positive=True)
    pwid = t.number("width_m", positive=True)
    edge = t.number("edge_m", positive=True)
    if 2 * edge > min(plen, pwid):
        raise t.fail("edge_m", f"must be ≤ half the smaller of length_m and width_m, got {edge:g}")
    for i, (x, y) in enumerate(zip(xs, ys, strict=True)):
        _inside(t, f"x_m[{i}]", x - plen / 2, x + plen / 2, (0.0, length), f"pothole {i}")
        _inside(t, f"y_m[{i}]", y - pwid / 2, y + pwid / 2, (-width / 2, width / 2), f"pothole {i}")
    t.finish()
    return {
        "type": "potholes",
        "x_m": xs,
        "y_m": ys,
        "depth_m": depth,
        "length_m": plen,
        "width_m": pwid,
        "edge_m": edge,
    }


def _bump(t: _Table, length: float, width: float) -> dict:
    x = t.number("x_m")
    height = t.number("height_m", positive=True)
    blen = t.number("length_m", positive=True)
    profile = t.string("profile", "cosine", BUMP_PROFILES)
    bwid = t.number("width_m", required=False, positive=True)
    y = t.number("y_m", 0.0)
    edge = t.number("edge_m", required=False, positive=True)
    if bwid is None and edge is not None:
        raise t.fail("edge_m", "needs width_m (a full-width bump has no lateral edge)")
    if bwid is not None:
        if edge is None:
            raise InputError(f"{t.path}: missing field {t.name('edge_m')!r} (needed with width_m)")
        if 2 * edge > bwid:
            raise t.fail("edge_m", f"must be ≤ width_m / 2 ({bwid / 2:g}), got {edge:g}")
        _inside(t, "y_m", y - bwid / 2, y + bwid / 2, (-width / 2, width / 2), "the bump")
    _inside(t, "x_m", x - blen / 2, x + blen / 2, (0.0, length), "the bump")
    t.finish()
    return {
        "type": "bump",
        "x_m": x,
        "height_m": height,
        "length_m": blen,
        "profile": profile,
        "width_m": bwid,
        "y_m": y,
        "edge_m": edge,
    }


_FEATURE_READERS = {"corrugations": _corrugations, "potholes": _potholes, "bump": _bump}


def _features(path, items: Any, length: float, width: float) -> tuple[dict, ...]:
    if not isinstance(items, list):
        raise InputError(
            f"{path}: field 'surface.features': expected an array of tables ([[surface.features]]),"
            f" got {items!r}"
        )
    out = []
    for i, item in enumerate(items):
        prefix = f"surface.features[{i}]."
        if not isinstance(item, dict):
            raise InputError(f"{path}: field {prefix[:-1]!r}: expected a table, got {item!r}")
        t = _Table(path, item, prefix)
        kind = t.raw("type")
        if kind not in _FEATURE_READERS:
            raise t.fail(
                "type", f"unknown feature type {kind!r}; expected one of {', '.join(FEATURE_TYPES)}"
            )
        out.append(_FEATURE_READERS[kind](t, length, width))
    return tuple(out)


# --------------------------------------------------------------------------- the file


def _multiple_of(t: _Table, key: str, value: float, step: float, step_key: str) -> None:
    k = value / step
    if abs(k - round(k)) > _GRID_TOLERANCE * max(1.0, k):
        raise t.fail(key, f"must be a multiple of {step_key} ({step:g} m), got {value:g}")


def parse_spec(data: dict, path: Path | str = "<road>", toml_path: Path | None = None) -> RoadSpec:
    """Validate a parsed road table (as :func:`tomllib.loads` returns it).

    Parameters
    ----------
    data : dict
        The TOML document.
    path : Path or str
        Name used in error messages.
    toml_path : Path, optional
        The file, to resolve a relative ``surface.crg.path``.
    """
    t = _Table(path, data)
    name = t.string("name")
    if not name.strip():
        raise t.fail("name", "must not be empty")
    description = t.string("description")
    surface = t.table("surface", required=True)
    crg_table = surface.table("crg")
    crg = _crg(crg_table, toml_path) if crg_table is not None else None
    if crg is not None:
        for key in ("length_m", "width_m"):
            if t.has(key):
                raise t.fail(
                    key, "not allowed with surface.crg: the CRG file (and its window) sets it"
                )
        length = width = None
    else:
        length = t.number("length_m", positive=True)
        width = t.number("width_m", positive=True)
    dx = t.number("dx_m", DEFAULT_DX_M, positive=True)
    dy = t.number("dy_m", DEFAULT_DY_M, positive=True)
    lead_in = t.number("lead_in_m", DEFAULT_LEAD_IN_M, minimum=0.0)
    run_out = t.number("run_out_m", DEFAULT_RUN_OUT_M, minimum=0.0)
    taper = t.number("taper_m", DEFAULT_TAPER_M, positive=True)
    nyquist = 0.5 / dx
    rough_t, iso_t = surface.table("roughness"), surface.table("iso8608")
    if rough_t is not None and iso_t is not None:
        raise surface.fail("iso8608", "give either surface.roughness or surface.iso8608, not both")
    roughness = None
    if rough_t is not None:
        roughness = _roughness(rough_t, nyquist)
    elif iso_t is not None:
        roughness = _iso8608(iso_t, nyquist)
    seed = t.integer("seed") if roughness is not None else t.integer("seed", 0)
    features: tuple[dict, ...] = ()
    if surface.has("features"):
        if crg is not None:
            raise surface.fail("features", "features on a CRG surface are not supported")
        features = _features(path, surface.raw("features"), length, width)
    surface.finish()
    if crg is None:
        for key, value in (("length_m", length), ("lead_in_m", lead_in), ("run_out_m", run_out)):
            _multiple_of(t, key, value, dx, "dx_m")
        _multiple_of(t, "taper_m", taper, dx, "dx_m")
        _multiple_of(t, "width_m", width, dy, "dy_m")
        cells = ((length + lead_in + run_out + 2 * taper) / dx + 1) * (width / dy + 1)
        if cells > MAX_GRID_CELLS:
            raise t.fail(
                "length_m",
                f"the grid of length_m {length:g} × width_m {width:g} at dx_m {dx:g}, dy_m {dy:g}"
                f" has {cells:.3g} cells, more than the {MAX_GRID_CELLS:.3g} allowed",
            )
    t.finish()
    return RoadSpec(
        name=name,
        description=description,
        length_m=length,
        width_m=width,
        dx_m=dx,
        dy_m=dy,
        seed=seed,
        lead_in_m=lead_in,
        run_out_m=run_out,
        taper_m=taper,
        roughness=roughness,
        features=features,
        crg=crg,
        source=toml_path,
    )


def read_spec(path: str | Path) -> RoadSpec:
    """Read and validate a road TOML file.

    Raises
    ------
    InputError
        Unreadable or non-UTF-8 file, invalid TOML, or a field that is missing, of the wrong
        type, out of range or unknown; the message names the file, the field and the value.
    """
    path = Path(path)
    data = fileio.read_toml(path, "road file")
    return parse_spec(data, path, toml_path=path.resolve())
