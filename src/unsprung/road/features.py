"""Discrete road features: corrugations, potholes and single bumps.

Each feature is a plain dict as :mod:`unsprung.road.spec` validates it and is evaluated on
the scored section's coordinates: ``s`` along the road from the start of the scored section
(m) and ``y`` lateral, left positive (m). Every shape is continuous with a continuous slope
except where noted (a half-sine bump has a kink at its ends), so no feature has a vertical
wall: pothole edges are raised-cosine ramps of a stated length.
"""

from __future__ import annotations

import numpy as np

from unsprung.road.synth import cosine_taper


def plateau(u: np.ndarray, half_m: float, edge_m: float) -> np.ndarray:
    """1 for |u| ≤ half − edge, 0 for |u| ≥ half, a raised-cosine shoulder between."""
    a = np.abs(np.asarray(u, dtype=float))
    return 1.0 - cosine_taper(a - (half_m - edge_m), edge_m) if edge_m > 0 else (a <= half_m) * 1.0


def crest_angle_rad(s: np.ndarray, feature: dict) -> np.ndarray:
    """Crest-line angle θ(s) of corrugations, rad: the ``angle_deg`` list spread evenly over
    the stretch and interpolated linearly (one value: constant)."""
    angles = np.radians(feature["angle_deg"])
    if angles.size == 1:
        return np.full_like(np.asarray(s, dtype=float), angles[0])
    nodes = np.linspace(feature["start_m"], feature["end_m"], angles.size)
    return np.interp(s, nodes, angles)


def corrugations(s: np.ndarray, y: np.ndarray, feature: dict) -> np.ndarray:
    """Heights of a corrugated stretch, m, on the grid ``s`` (nx,) × ``y`` (ny,).

    The corrugation phase is ``ψ = (s − start − y·tan θ(s)) / spacing``: crests are lines at
    angle θ to the lateral axis (θ > 0: the left end of a crest lies further along the road,
    so the right wheel meets it first), θ = 0 gives parallel corrugations. Profiles, with h
    the crest-to-trough height:

    - ``sine``: ``h·(1 − cos 2πψ)/2`` (troughs on the road surface, crests h above it);
    - ``bump``: raised-cosine bumps of base ``bump_length_m`` starting every ``spacing_m``,
      flat between.

    The stretch fades in and out over ``ramp_m`` at each end (raised cosine), so the
    corrugations start without a step even where a crest line meets the start obliquely.
    """
    s = np.asarray(s, dtype=float)
    y = np.asarray(y, dtype=float)
    start, end = feature["start_m"], feature["end_m"]
    inside = (s >= start) & (s <= end)
    out = np.zeros((y.size, s.size))
    if not inside.any():
        return out
    si = s[inside]
    theta = crest_angle_rad(si, feature)
    psi = (si[None, :] - start - y[:, None] * np.tan(theta)[None, :]) / feature["spacing_m"]
    h = feature["height_m"]
    if feature["profile"] == "sine":
        shape = 0.5 * h * (1.0 - np.cos(2 * np.pi * psi))
    else:
        u = (psi - np.floor(psi)) * feature["spacing_m"]
        b = feature["bump_length_m"]
        shape = np.where(u < b, 0.5 * h * (1.0 - np.cos(2 * np.pi * np.minimum(u, b) / b)), 0.0)
    ramp = feature["ramp_m"]
    if ramp > 0:
        fade = cosine_taper(si - start, ramp) * cosine_taper(end - si, ramp)
        shape = shape * fade[None, :]
    out[:, inside] = shape
    return out


def potholes(s: np.ndarray, y: np.ndarray, feature: dict) -> np.ndarray:
    """Heights of a set of potholes (≤ 0), m, on the grid ``s`` × ``y``.

    Each pothole is ``−depth·P(s − x)·P(y − y0)`` with ``P`` a plateau of half-length
    ``length_m/2`` (``width_m/2`` across) whose shoulders are raised-cosine ramps of
    ``edge_m``: a flat bottom and rounded edges, steepest slope ``π·depth/(2·edge)``.
    Overlapping potholes take the deeper value, they do not add.
    """
    s = np.asarray(s, dtype=float)
    y = np.asarray(y, dtype=float)
    out = np.zeros((y.size, s.size))
    half_l, half_w = feature["length_m"] / 2.0, feature["width_m"] / 2.0
    edge = feature["edge_m"]
    for x0, y0 in zip(feature["x_m"], feature["y_m"], strict=True):
        cols = np.flatnonzero(np.abs(s - x0) < half_l)
        rows = np.flatnonzero(np.abs(y - y0) < half_w)
        if cols.size == 0 or rows.size == 0:
            continue
        hole = -feature["depth_m"] * np.outer(
            plateau(y[rows] - y0, half_w, edge), plateau(s[cols] - x0, half_l, edge)
        )
        block = out[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
        np.minimum(block, hole, out=block)
    return out


def bump(s: np.ndarray, y: np.ndarray, feature: dict) -> np.ndarray:
    """Heights of one bump, m, on the grid ``s`` × ``y``, centred at ``x_m``.

    Profiles along the road over the base ``length_m`` (u from 0 to 1 across it):
    ``cosine`` is ``h·(1 − cos 2πu)/2`` (a haversine: zero slope at both ends), ``half_sine``
    is ``h·sin πu`` (a kink at the ends). Without ``width_m`` the bump spans the whole road;
    with it, it is shaped across by a plateau with ``edge_m`` raised-cosine shoulders.
    """
    s = np.asarray(s, dtype=float)
    y = np.asarray(y, dtype=float)
    length = feature["length_m"]
    u = np.clip((s - feature["x_m"]) / length + 0.5, 0.0, 1.0)
    h = feature["height_m"]
    if feature["profile"] == "cosine":
        along = 0.5 * h * (1.0 - np.cos(2 * np.pi * u))
    else:
        along = h * np.sin(np.pi * u)
    if feature["width_m"] is None:
        across = np.ones(y.size)
    else:
        across = plateau(y - feature["y_m"], feature["width_m"] / 2.0, feature["edge_m"])
    return np.outer(across, along)


FEATURES = {"corrugations": corrugations, "potholes": potholes, "bump": bump}


def feature_heights(s: np.ndarray, y: np.ndarray, features: tuple[dict, ...] | list) -> np.ndarray:
    """Sum of the heights of all ``features`` on the grid ``s`` (nx,) × ``y`` (ny,), m."""
    out = np.zeros((np.size(y), np.size(s)))
    for feature in features:
        out += FEATURES[feature["type"]](s, y, feature)
    return out
