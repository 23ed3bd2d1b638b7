"""Sweep specs: a base case and its axes, read from TOML, checked, and expanded into runs.

A spec (``unsprung sweep SPEC.toml``)::

    [sweep]                 # optional
    name = "gain-tradeoff"
    batch_size = 20         # cars per task (one MuJoCo batch; default 20)

    [base]                  # every field left out takes the default of `unsprung run`
    road = "gerotek_fatigue"
    speed_kmh = 60

    [axes]                  # lists: the runs are their full factorial
    controller = ["passive", "sh", "uns"]
    seed = [1, 2, 3]
    c_a = [400, 800]

    # or several blocks, [[axes]] … [[axes]]: the runs are the union of their factorials
    # (one unknown at a time, say); a field a block leaves out keeps the base's value

    [sample]                # optional: a Latin hypercube over ranges, crossed with [axes]
    samples = 16
    seed = 0
    k_s = [20000, 40000]

The fields are :data:`FIELDS`, the vehicle parameters of
:data:`unsprung.car.vehicle.VEHICLE_PARAMS` (``k_s``, ``m_u_rear`` …), ``road.<dotted TOML
path>`` for any field of the road file (:class:`unsprung.road.variant.RoadVariant`), and
``param.<name>`` for a law's registry parameter. A controller parameter (``c_a``,
``param.*``) applies where the controller has it: passive runs are not repeated per c_a.

:func:`read_sweep` checks everything — every field, every road variant's file and values,
every controller and vehicle — before any run, and raises :class:`InputError` naming the
file and field. :func:`plan_batches` groups the runs into tasks of cars that share a model
and a speed.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path

from unsprung import fileio
from unsprung.car.config import DEFAULT_TIMESTEP_S
from unsprung.errors import InputError

#: A base field without a default.
REQUIRED = "required"
#: The base fields of a run and their defaults.
FIELDS = {
    "road": REQUIRED,
    "speed_kmh": REQUIRED,
    "controller": "passive",
    "vehicle": "iwm",
    "tyre": "enveloping",
    "timestep": DEFAULT_TIMESTEP_S,
    "sensing": "ideal",  # unsprung.car.sensing: what the laws read
    "actuator_lag_s": 0.0,  # the suspension actuator's first-order lag, s
    "control_rate_hz": None,  # the laws' update rate, Hz; None: every control step (1 ms)
    "seed": None,  # the road file's seed
    "road_scale": 1.0,
    "psd_convention": "one-sided-cpm",
    "psd_a_scale": 1.0,  # factor on the random layer's A (unsprung.road.variant)
    "psd_n_offset": 0.0,  # added to the random layer's slope n, pivoting at 1 cycle/m
    "envelope_scale": 1.0,  # factor on the enveloping tyre's cam length and tandem base
    "c_a": None,  # the controllers' default, 800 N·s/m (Table 3.2)
}
#: Laws without an active gain c_a.
NO_C_A = frozenset({"passive", "lqr", "h2"})
#: Fields that set the model and the SimConfig: every car of a task shares them.
MODEL_FIELDS = (
    "vehicle", "tyre", "timestep", "sensing", "actuator_lag_s", "control_rate_hz",
    "envelope_scale",
)  # fmt: skip
DEFAULT_BATCH_SIZE = 20
MAX_RUNS = 100_000


@dataclass(frozen=True)
class Sweep:
    """A checked sweep: its name, axes (in spec order) and the runs (dicts of field → value)."""

    name: str
    path: Path
    axes: tuple[str, ...]
    runs: tuple[dict, ...]
    batch_size: int
    digest: str


def run_id(run: dict) -> str:
    """A stable 16-hex-digit id of a run: the hash of its values (the table's key)."""
    text = json.dumps(run, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def read_sweep(path: str | Path) -> Sweep:
    """Read, check and expand a sweep spec (see the module docstring).

    Raises
    ------
    InputError
        Unreadable file, invalid TOML, an unknown table or field, a bad value: one line
        naming the file and the field.
    """
    path = Path(path)
    return parse_sweep(fileio.read_toml(path, "sweep spec"), path)


def parse_sweep(data: dict, path: Path) -> Sweep:
    """Check and expand a parsed spec; see :func:`read_sweep`."""
    unknown = set(data) - {"sweep", "base", "axes", "sample"}
    if unknown:
        raise InputError(
            f"{path}: unknown table [{sorted(unknown)[0]}] (sweep, base, axes, sample)"
        )
    head = _table(data, "sweep", path)
    name, batch_size = _head(head, path)
    base = _table(data, "base", path)
    blocks = data.get("axes", {})
    blocks = blocks if isinstance(blocks, list) else [blocks]
    sample = _table(data, "sample", path)
    for key in base:
        check_field(path, f"base.{key}", key)
    grids = [_axes(_table({"axes": b}, "axes", path), path) for b in blocks]
    sampled = _samples(sample, path)
    for grid in grids:
        missing = [k for k, v in FIELDS.items() if v is REQUIRED and k not in base]
        missing = [k for k in missing if k not in grid and k not in sampled[0]]
        if missing:
            raise InputError(f"{path}: base.{missing[0]} is required (or an axis of it)")
    axis_names = tuple(dict.fromkeys([k for g in grids for k in g] + list(sampled[0])))
    runs = _expand(base, grids, sampled, path)
    _check_params(base, grids, sampled[0], runs, path)
    _check_runs(runs, path, _origins(base, grids, sampled[0]))
    digest = run_id({"runs": [run_id(r) for r in runs]})
    return Sweep(name or path.stem, path, axis_names, tuple(runs), batch_size, digest)


def _table(data: dict, key: str, path: Path) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise InputError(f"{path}: {key} must be a table [{key}]")
    return value


def _head(head: dict, path: Path) -> tuple[str | None, int]:
    unknown = set(head) - {"name", "description", "batch_size"}
    if unknown:
        raise InputError(f"{path}: unknown field sweep.{sorted(unknown)[0]}")
    name = head.get("name")
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise InputError(f"{path}: sweep.name must be a non-empty string, got {name!r}")
    size = head.get("batch_size", DEFAULT_BATCH_SIZE)
    if isinstance(size, bool) or not isinstance(size, int) or not 1 <= size <= 200:
        raise InputError(
            f"{path}: sweep.batch_size must be a whole number in [1, 200], got {size!r}"
        )
    return name, size


def check_field(path: Path, where: str, key: str) -> None:
    """Is ``key`` a field a run has? (base field, vehicle parameter, road.*, param.*)"""
    from unsprung.car.vehicle import VEHICLE_PARAMS

    if key in FIELDS or (key.startswith(("road.", "param.")) and key.split(".", 1)[1]):
        return
    base = key.removesuffix("_front").removesuffix("_rear")
    if base in VEHICLE_PARAMS:
        return
    known = ", ".join([*FIELDS, *VEHICLE_PARAMS])
    raise InputError(
        f"{path}: unknown field {where} (fields: {known}, road.<toml path>, param.<name>)"
    )


def _axes(axes: dict, path: Path) -> dict[str, list]:
    out = {}
    for key, values in axes.items():
        check_field(path, f"axes.{key}", key)
        if not isinstance(values, list) or not values:
            raise InputError(f"{path}: axes.{key} must be a non-empty list, got {values!r}")
        out[key] = values
    return out


def _samples(sample: dict, path: Path) -> tuple[dict[str, tuple[float, float]], int, int]:
    """``({field: (low, high)}, samples, seed)`` of the [sample] table."""
    if not sample:
        return {}, 0, 0
    n = sample.get("samples")
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_RUNS:
        raise InputError(
            f"{path}: sample.samples must be a whole number in [1, {MAX_RUNS}], got {n!r}"
        )
    seed = sample.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"{path}: sample.seed must be a whole number ≥ 0, got {seed!r}")
    ranges = {}
    for key, value in sample.items():
        if key in ("samples", "seed"):
            continue
        check_field(path, f"sample.{key}", key)
        ok = (
            isinstance(value, list)
            and len(value) == 2
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
            and value[0] < value[1]
        )
        if not ok:
            raise InputError(
                f"{path}: sample.{key} must be a range [low, high] with low < high, got {value!r}"
            )
        ranges[key] = (float(value[0]), float(value[1]))
    if not ranges:
        raise InputError(f"{path}: [sample] needs at least one range, e.g. k_s = [20000, 40000]")
    return ranges, n, seed


def _lhs(ranges: dict[str, tuple[float, float]], n: int, seed: int) -> list[dict]:
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=len(ranges), seed=seed).random(n)
    lows = [lo for lo, _ in ranges.values()]
    highs = [hi for _, hi in ranges.values()]
    points = qmc.scale(unit, lows, highs)
    return [
        {k: (round(float(v)) if k == "seed" else float(v)) for k, v in zip(ranges, p, strict=True)}
        for p in points
    ]


def _expand(base: dict, grids: list[dict], sampled, path: Path) -> list[dict]:
    """The union of each axes block's factorial (× the samples), without repeats."""
    ranges, n, seed = sampled
    samples = _lhs(ranges, n, seed) if ranges else [{}]
    total = sum(math.prod(len(v) for v in g.values()) for g in grids) * len(samples)
    if total > MAX_RUNS:
        raise InputError(f"{path}: {total} runs, more than the {MAX_RUNS} a sweep allows")
    # every run has every field: what a block leaves out is the base's or unchanged (None)
    extra = [k for k in (*base, *(k for g in grids for k in g), *ranges) if k not in FIELDS]
    start = {**FIELDS, **dict.fromkeys(extra), **base}
    runs, seen = [], set()
    combos = ((g, combo) for g in grids for combo in itertools.product(*g.values()))
    for grid, combo in combos:
        for s in samples:
            run = dict(start)
            run.update(zip(grid, combo, strict=True))
            run.update(s)
            run = _applicable(run)
            key = run_id(run)
            if key not in seen:  # passive does not repeat per c_a
                seen.add(key)
                runs.append(run)
    return runs


def _applicable(run: dict) -> dict:
    """The run without controller parameters its controller does not have, nor road
    fields its road file does not have (a corrugation spacing on the fatigue road)."""
    from unsprung.control.registry import LAWS

    law = LAWS.get(run["controller"])
    if law is None:
        return run  # reported by _check_runs
    out = dict(run)
    given = tuple((k[5:], v) for k, v in run.items() if k.startswith("road.") and v is not None)
    if given and isinstance(run["road"], str):
        kept = _road_fields(run["road"], tuple(k for k, _ in given))
        for key, _ in given:
            if key not in kept:
                out[f"road.{key}"] = None
    if run["controller"] in NO_C_A:
        out["c_a"] = None
    for key in run:
        if key.startswith("param.") and key[6:] not in law.params:
            out[key] = None
    return out


@functools.lru_cache(maxsize=256)
def _road_fields(road: str, keys: tuple[str, ...]) -> frozenset[str]:
    """Which of the dotted ``keys`` the road file has (all of them where the road cannot be
    read: :func:`_check_runs` names that error)."""
    from unsprung.road.variant import applicable

    try:
        return frozenset(k for k, _ in applicable(road, tuple((k, 0.0) for k in keys)))
    except InputError:
        return frozenset(keys)


def _check_params(base: dict, grids: list[dict], ranges: dict, runs: list[dict], path) -> None:
    """A ``param.NAME`` (or ``c_a``) that no controller of the sweep has, or a ``road.*``
    field that no road of the sweep has, is a typo, not a field to drop silently."""
    from unsprung.control.registry import LAWS

    names = {r["controller"] for r in runs}
    given = {k for k in (*base, *(k for g in grids for k in g), *ranges)}
    for key in sorted(k for k in given if k.startswith("road.")):
        if all(r.get(key) is None for r in runs):
            roads = ", ".join(sorted({str(r["road"]) for r in runs}))
            raise InputError(f"{path}: {key}: no road of the sweep ({roads}) has the field")
    for key in sorted(k for k in given if k.startswith("param.")):
        if not any(key[6:] in LAWS[c].params for c in names if c in LAWS):
            raise InputError(
                f"{path}: {key}: no controller of the sweep ({', '.join(sorted(names))}) has a"
                f" parameter {key[6:]!r}"
            )
    if "c_a" in given and names <= NO_C_A:
        raise InputError(f"{path}: c_a: no controller of the sweep has an active gain")


def _origins(base: dict, grids: list[dict], sampled: dict) -> dict[str, str]:
    """Where each field of the runs is set in the spec, as an error names it: ``axes.m_u``,
    ``sample.k_s`` or ``base.speed_kmh`` (the axes first: they override the base)."""
    out = {k: f"base.{k}" for k in base}
    out.update({k: f"sample.{k}" for k in sampled})
    out.update({k: f"axes.{k}" for g in grids for k in g})
    return out


def _check_runs(runs: list[dict], path: Path, origins: dict[str, str] | None = None) -> None:
    """Every distinct value checked once: controllers, speeds, vehicles, roads. An error names
    the field where the spec sets it (``origins``, e.g. ``axes.m_u``)."""
    from unsprung.car.config import SimConfig, check_speed
    from unsprung.car.tyre import TYRES
    from unsprung.car.vehicle import car_spec
    from unsprung.control.registry import get_law
    from unsprung.road.variant import check_tilt

    origins = origins or {}

    def fail(field, value, exc):
        where = origins.get(field, field)
        raise InputError(f"{path}: {where} = {value!r}: {exc}") from None

    seen: dict[str, set] = {}

    def first(field, value) -> bool:
        key = json.dumps(value, sort_keys=True, default=str)
        bucket = seen.setdefault(field, set())
        if key in bucket:
            return False
        bucket.add(key)
        return True

    for run in runs:
        for field in ("controller", "speed_kmh", "tyre", "timestep", "sensing",
                      "actuator_lag_s", "control_rate_hz", "c_a", "envelope_scale",
                      "psd_a_scale", "psd_n_offset"):  # fmt: skip
            value = run[field]
            if not first(field, value):
                continue
            try:
                if field == "controller":
                    if not isinstance(value, str):
                        raise InputError("must be a registry name")
                    get_law(value)
                elif field == "speed_kmh":
                    check_speed(value)
                elif field == "tyre" and value not in TYRES:
                    raise InputError(f"must be one of {', '.join(TYRES)}")
                elif field == "timestep":
                    SimConfig(timestep=value)
                elif field == "sensing":
                    SimConfig(sensing=value)
                elif field == "actuator_lag_s":
                    SimConfig(actuator_lag_s=value)
                elif field == "envelope_scale":
                    SimConfig(envelope_scale=value)
                elif field == "psd_a_scale":
                    check_tilt(str(run["road"]), value, 0.0)
                elif field == "psd_n_offset":
                    check_tilt(str(run["road"]), 1.0, value)
                elif field == "control_rate_hz" and value is not None:
                    replace(SimConfig().at_timestep(run["timestep"]), control_rate_hz=value)
                elif field == "c_a" and value is not None:
                    if (
                        isinstance(value, bool)
                        or not isinstance(value, int | float)
                        or not 0 < value <= 1e5
                    ):
                        raise InputError("must be a number in (0, 1e5] N·s/m")
            except InputError as exc:
                fail(field, value, exc)
        params = vehicle_params(run)
        if first("vehicle", [run["vehicle"], params]):
            try:
                car_spec(run["vehicle"], params)
            except InputError as exc:
                # name the parameter that fails on its own, where the spec sets it
                for key, value in params.items():
                    try:
                        car_spec(run["vehicle"], {key: value})
                    except InputError as alone:
                        fail(key, value, alone)
                fail("vehicle", run["vehicle"], exc)
        variant = road_variant(run, path)
        if first("road", repr(variant)):
            try:
                variant.spec()
            except InputError as exc:
                fail("road", run["road"], exc)


def vehicle_params(run: dict) -> dict:
    """The run's vehicle parameters (those it sets)."""
    from unsprung.car.vehicle import VEHICLE_PARAMS

    return {
        k: v
        for k, v in run.items()
        if v is not None and k.removesuffix("_front").removesuffix("_rear") in VEHICLE_PARAMS
    }


def road_variant(run: dict, spec_path: Path | None = None):
    """The run's road as a :class:`~unsprung.road.variant.RoadVariant`.

    A relative road path is taken from the spec's directory when the file is there.
    """
    from unsprung.road.variant import RoadVariant

    road = run["road"]
    if not isinstance(road, str):
        raise InputError(f"{spec_path}: road must be a name or a path, got {road!r}")
    if spec_path is not None and road.endswith((".toml", ".crg")):
        local = spec_path.parent / road
        if not Path(road).is_absolute() and local.exists():
            road = str(local.resolve())
    overrides = tuple(
        (k[5:], tuple(v) if isinstance(v, list) else v)
        for k, v in sorted(run.items())
        if k.startswith("road.") and v is not None
    )
    seed = run["seed"]
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise InputError(f"{spec_path}: seed must be a whole number ≥ 0, got {seed!r}")
    return RoadVariant(
        road, seed, float(run["road_scale"]), run["psd_convention"], overrides,
        float(run["psd_a_scale"]), float(run["psd_n_offset"]),
    )  # fmt: skip


def controller_params(run: dict) -> tuple[str, dict]:
    """``(name, overrides)`` of the run's controller (``c_a`` among them when set)."""
    params = {k[6:]: v for k, v in run.items() if k.startswith("param.") and v is not None}
    if run["c_a"] is not None:
        params["c_a"] = float(run["c_a"])
    return run["controller"], params


@dataclass(frozen=True)
class Batch:
    """A task of the sweep: runs that share a model and a speed, with a relative cost."""

    runs: tuple[dict, ...]
    cost: float


def plan_batches(runs: list[dict], batch_size: int, road_length_m=None) -> list[Batch]:
    """Group the runs into batches of at most ``batch_size`` cars sharing model and speed.

    Within a group the runs are ordered by road, so the cars of a batch share roads; the
    plan depends only on the runs (not on the cluster), so every cluster runs the same
    batches and gives bit-identical KPIs. Longest batches first.
    """
    groups: dict[str, list[dict]] = {}
    for run in runs:
        key = json.dumps(
            [run[f] for f in MODEL_FIELDS] + [vehicle_params(run), run["speed_kmh"]],
            sort_keys=True,
        )
        groups.setdefault(key, []).append(run)
    batches = []
    for members in groups.values():
        members = sorted(members, key=lambda r: json.dumps(_road_key(r), default=str))
        for i in range(0, len(members), batch_size):
            chunk = tuple(members[i : i + batch_size])
            length = road_length_m(chunk[0]) if road_length_m else 200.0
            cost = len(chunk) * length / float(chunk[0]["speed_kmh"])
            batches.append(Batch(chunk, cost))
    return sorted(batches, key=lambda b: -b.cost)


def _road_key(run: dict) -> list:
    fields = ("road", "seed", "road_scale", "psd_convention", "psd_a_scale", "psd_n_offset")
    return [run[f] for f in fields] + sorted(
        (k, repr(v)) for k, v in run.items() if k.startswith("road.")
    )
