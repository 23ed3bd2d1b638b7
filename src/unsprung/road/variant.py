"""A road file with changes: another random-layer seed, an amplitude scale, another reading of
its PSD, or any field of its TOML set to another value — what a sweep varies.

:class:`RoadVariant` is small and picklable (a name and the changes), so a sweep sends it to
its workers instead of a height grid; each worker builds the road from it and the road
cache. Every change is validated by the road file's own parser (:func:`parse_spec`) before
any grid is built, so a bad value gets the road file's usual one-line error.

PSD conventions (``psd_convention``): the road files read Table 2.3 as a one-sided PSD in
m³ per cycle/m (``one-sided-cpm``, the default). ``two-sided-cpm`` reads the printed A as a
two-sided PSD, so the one-sided coefficient is 2·A. ``one-sided-radpm`` reads it per rad/m,
G_Ω(Ω) = A·Ω^-n; since G_φ(φ) = 2π·G_Ω(2πφ), the coefficient per cycle/m is A·(2π)^(1-n).

A calibration can also scale the random layer's A (``a_scale``) and tilt its slope
(``n_offset``: n + Δn): G(φ) = a_scale·A·φ^-(n + Δn), so the tilt pivots at 1 cycle/m,
where Table 2.3's A is the PSD itself (a wavelength the wheels see at 2.8–17 Hz between 10
and 60 km/h).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass
from pathlib import Path

from unsprung import fileio
from unsprung.errors import InputError
from unsprung.road import cache
from unsprung.road.build import build_road, crg_spec, resolve_road
from unsprung.road.spec import RoadSpec, parse_spec
from unsprung.road.surface import Road

#: Factor on Table 2.3's A for each reading of its PSD (see the module docstring), given n.
PSD_CONVENTIONS = {
    "one-sided-cpm": lambda n: 1.0,
    "two-sided-cpm": lambda n: 2.0,
    "one-sided-radpm": lambda n: (2 * math.pi) ** (1.0 - n),
}


@dataclass(frozen=True)
class RoadVariant:
    """A road (bundled name, TOML or CRG path) with changes.

    Parameters
    ----------
    road : str
        What :func:`unsprung.road.load_road` accepts.
    seed : int, optional
        The random layer's seed (default: the file's).
    scale : float
        Factor on every height of the built road (random layer and features), -.
    psd_convention : str
        How Table 2.3's A is read: one of :data:`PSD_CONVENTIONS`.
    overrides : tuple of (str, value)
        Dotted TOML paths and their values, e.g. ``("surface.roughness.band_cpm", [0.05,
        20])``, ``("surface.roughness.band_cpm.1", 10.0)`` (one entry of a list) or
        ``("surface.features.*.spacing_m", 1.5)``; ``*`` is every list entry that has the
        key, an integer an entry by position.
    a_scale : float
        Factor on the random layer's A after ``psd_convention``, in (0, 100], -.
    n_offset : float
        Added to the random layer's slope n, in [-2, 2], -.
    """

    road: str
    seed: int | None = None
    scale: float = 1.0
    psd_convention: str = "one-sided-cpm"
    overrides: tuple = ()
    a_scale: float = 1.0
    n_offset: float = 0.0

    def is_plain(self) -> bool:
        return (
            self.seed is None
            and self.scale == 1.0
            and self.psd_convention == "one-sided-cpm"
            and not self.overrides
            and not self._tilted()
        )

    def _tilted(self) -> bool:
        """Is the random layer's PSD scaled or tilted?"""
        return self.a_scale != 1.0 or self.n_offset != 0.0

    def spec(self) -> RoadSpec:
        """The validated spec with every change applied (no grid is built).

        Raises
        ------
        InputError
            A bad value, named with the file and the field.
        """
        if not (isinstance(self.scale, int | float) and math.isfinite(self.scale)) or not (
            0.0 < self.scale <= 10.0
        ):
            raise InputError(f"road {self.road}: scale must be in (0, 10], got {self.scale!r}")
        if self.psd_convention not in PSD_CONVENTIONS:
            raise InputError(
                f"road {self.road}: psd_convention must be one of {', '.join(PSD_CONVENTIONS)},"
                f" got {self.psd_convention!r}"
            )
        check_tilt(self.road, self.a_scale, self.n_offset)
        path = resolve_road(self.road)
        if path.suffix.lower() == ".crg":
            changed = self.seed is not None or self.overrides or self._tilted()
            if changed or self.psd_convention != "one-sided-cpm":
                raise InputError(
                    f"{path}: a CRG road has no random layer or TOML fields to change"
                    " (only its scale)"
                )
            return crg_spec(path)
        data = fileio.read_toml(path, "road file")
        data = self._changed(data, path)
        return parse_spec(data, path, toml_path=path.resolve())

    def _changed(self, data: dict, path: Path) -> dict:
        data = copy.deepcopy(data)
        for key, value in self.overrides:
            _set_path(data, key, value, path)
        rough = data.get("surface", {}).get("roughness")
        if self.seed is not None:
            if rough is None and "iso8608" not in data.get("surface", {}):
                raise InputError(f"{path}: seed: the road has no random layer to seed")
            data["seed"] = self.seed
        factor = PSD_CONVENTIONS[self.psd_convention]
        changes = [f"psd_convention {self.psd_convention}"] * (
            self.psd_convention != "one-sided-cpm"
        ) + ["a_scale or n_offset"] * self._tilted()
        if changes:
            if not isinstance(rough, dict) or "A_m3" not in rough or "n" not in rough:
                raise InputError(f"{path}: {changes[0]}: needs surface.roughness with A_m3 and n")
            rough["A_m3"] = rough["A_m3"] * factor(rough["n"]) * self.a_scale
            rough["n"] = rough["n"] + self.n_offset
        return data

    def load(self, *, use_cache: bool = True) -> Road:
        """Build the road (from the cache where it is there)."""
        road = build_road(self.spec(), use_cache=use_cache)
        return road if self.scale == 1.0 else scaled(road, self.scale)

    def label(self) -> str:
        """The road's name in tables: the file's name (the changes are columns of their own)."""
        return self.spec().name


#: Roads a process keeps built (17 MB of heights each, 1.2 MB of viewer mesh once a
#: recording is written): a batch of the default comparison has 2 road realisations. A
#: road built again comes from the cache in 0.05 s, its mesh in 0.09 s; with 4 kept, a
#: worker's next batch on two other roads ran with the first two still held.
BUILT_ROADS = 2


@functools.lru_cache(maxsize=BUILT_ROADS)
def built(variant: RoadVariant) -> Road:
    """``variant.load()``, kept for the process's next batches on the same road."""
    return variant.load()


def applicable(road: str, overrides) -> tuple:
    """The ``(path, value)`` overrides whose field the road file has (a corrugation spacing
    applies to a corrugation road, not to one without features); CRG roads have none."""
    path = resolve_road(road)
    if path.suffix.lower() == ".crg":
        return ()
    data = fileio.read_toml(path, "road file")
    out = []
    for key, value in overrides:
        try:
            _set_path(copy.deepcopy(data), key, value, path)
        except InputError:
            continue
        out.append((key, tuple(value) if isinstance(value, list) else value))
    return tuple(out)


def scaled(road: Road, factor: float) -> Road:
    """The same road with every height times ``factor`` (its cache key says so)."""
    return Road(
        name=road.name,
        description=road.description,
        x=road.x,
        y=road.y,
        z=road.z * factor,
        lead_in_m=road.lead_in_m,
        scored_start_m=road.scored_start_m,
        scored_end_m=road.scored_end_m,
        A_spec=road.A_spec * factor**2 if road.A_spec is not None else None,
        n_spec=road.n_spec,
        band_cpm=road.band_cpm,
        iso8608_class=road.iso8608_class,
        features=road.features,
        source=road.source,
        key=cache.digest("scaled", road.key, f"{factor:.12g}") if road.key else None,
        from_cache=road.from_cache,
    )


def check_tilt(road: str, a_scale, n_offset) -> None:
    """``a_scale`` in (0, 100] and ``n_offset`` in [-2, 2], finite numbers."""
    for name, value, ok in (
        ("a_scale", a_scale, lambda v: 0.0 < v <= 100.0),
        ("n_offset", n_offset, lambda v: -2.0 <= v <= 2.0),
    ):
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not (number and math.isfinite(value) and ok(value)):
            bound = "(0, 100]" if name == "a_scale" else "[-2, 2]"
            raise InputError(f"road {road}: {name} must be in {bound}, got {value!r}")


def _set_path(data: dict, key: str, value, path: Path) -> None:
    """Set ``data[a][b]…`` from the dotted ``key``; lists take an index or ``*`` (the last
    part too: ``band_cpm.1`` is the list's second entry)."""
    parts = key.split(".")
    targets = [data]
    for depth, part in enumerate(parts[:-1]):
        nxt = []
        for t in targets:
            if isinstance(t, list):
                nxt += _list_items(t, part, key, path)
            elif isinstance(t, dict) and part in t:
                nxt.append(t[part])
            else:
                where = ".".join(parts[: depth + 1])
                raise InputError(f"{path}: {key}: the road file has no {where}")
        targets = nxt
    last = parts[-1]
    hit = False
    for t in targets:
        if isinstance(t, list) and last.isdigit():
            (entry,) = _list_items(t, last, key, path)  # the entry must be there
            t[int(last)] = replace_value(entry, value)
            hit = True
            continue
        if isinstance(t, list):
            raise InputError(f"{path}: {key}: names an entry of a list, not a field")
        if isinstance(t, dict):
            if last not in t:
                continue
            t[last] = replace_value(t[last], value)
            hit = True
    if not hit:
        raise InputError(f"{path}: {key}: the road file has no such field")


def _list_items(items: list, part: str, key: str, path: Path) -> list:
    if part == "*":
        return list(items)
    try:
        return [items[int(part)]]
    except (ValueError, IndexError):
        raise InputError(f"{path}: {key}: {part!r} is not an entry of the list") from None


def replace_value(old, new):
    """``new``, as a float where the file had a float and ``new`` is a whole number."""
    if isinstance(old, float) and isinstance(new, int) and not isinstance(new, bool):
        return float(new)
    return list(new) if isinstance(new, tuple) else new  # TOML arrays parse as lists
