"""ISO 2631-1 at a seat: every axis weighted and scored, their totals, the method that applies.

For a seated person on the seat surface (ISO 2631-1:1997, §6–§8):

- translations x, y weighted by Wd, z by Wk; rotations roll (x), pitch (y), yaw (z) by We;
- per axis: the weighted RMS ``aw``, the dose ``VDV = (∫ a_w⁴ dt)^¼``, the maximum transient
  vibration value ``MTVV`` (the largest 1 s running RMS, linear integration, eq. 5) and the
  crest factor ``max|a_w| / aw``;
- the point vibration total value ``a_v = (Σ k² aw²)^½`` (eq. 10) with the comfort factors
  k of §8.2.2–8.2.3 — 1 for each translation, 0.63, 0.4 and 0.2 m/rad for roll, pitch and
  yaw — and the total dose ``(Σ (k VDV)⁴)^¼``; for health (§7.2.3) the translations only,
  k = 1.4, 1.4, 1, the axis with the largest ``k aw`` deciding;
- the method: the basic (RMS) evaluation serves while every axis's crest factor is at most 9
  and ``MTVV/aw ≤ 1.5`` and ``VDV/(aw T^¼) ≤ 1.75`` (§6.3.3); past any of these the RMS
  underrates the shocks and the running RMS and VDV are to be reported as well. Only the
  axes that matter decide: ``k·aw`` at least :data:`DECIDING_SHARE` of the largest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from unsprung.errors import InputError
from unsprung.metrics.weighting import WD, WE, WK, Weighting, apply_weighting

#: The standard's limits for the basic method (§6.2.1, §6.3.3).
CREST_FACTOR_LIMIT = 9.0
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75
#: The running RMS's integration time, s (§6.3.1: "1 s is recommended").
MTVV_WINDOW_S = 1.0
#: The axes whose shocks decide the method: those with ``k·aw`` at least this share of the
#: largest (our choice, not the standard's: an axis under a quarter of the dominant one adds
#: under 3 % to a_v, √(1 + 0.25²) = 1.03, and its bursts do not make the RMS of the seat
#: misleading).
DECIDING_SHARE = 0.25


@dataclass(frozen=True)
class Axis:
    """An axis of the seat surface: its weighting and multiplying factors.

    ``k_comfort`` (§8.2) and ``k_health`` (§7.2.3, translations only) in (m/s²)/(unit of the
    signal): 1 for accelerations, m/rad for angular accelerations.
    """

    name: str
    weighting: Weighting
    k_comfort: float
    k_health: float | None
    unit: str


AXES = {
    "x": Axis("x", WD, 1.0, 1.4, "m/s²"),
    "y": Axis("y", WD, 1.0, 1.4, "m/s²"),
    "z": Axis("z", WK, 1.0, 1.0, "m/s²"),
    "roll": Axis("roll", WE, 0.63, None, "rad/s²"),
    "pitch": Axis("pitch", WE, 0.40, None, "rad/s²"),
    "yaw": Axis("yaw", WE, 0.20, None, "rad/s²"),
}


@dataclass(frozen=True)
class AxisVibration:
    """One axis's weighted values (in its signal's unit: m/s², or rad/s² for rotations).

    Attributes
    ----------
    aw : float
        Weighted RMS.
    vdv : float
        ``(∫ a_w⁴ dt)^¼`` (unit · s^¼).
    mtvv : float
        Largest 1 s running RMS.
    crest_factor : float
        ``max|a_w| / aw`` (–).
    """

    axis: str
    aw: float
    vdv: float
    mtvv: float
    crest_factor: float


@dataclass(frozen=True)
class SeatVibration:
    """ISO 2631-1 evaluation of a seat over a record of ``duration_s``.

    Attributes
    ----------
    axes : dict
        Axis name → :class:`AxisVibration`.
    total_aw : float
        Point vibration total value ``a_v``, comfort factors, m/s².
    total_vdv : float
        ``(Σ (k VDV)⁴)^¼`` with the comfort factors, m/s^1.75.
    health_aw : float or None
        The largest ``k aw`` of the translations with the health factors, m/s² (None
        without a translation).
    basic_method_enough : bool
        Whether the RMS alone evaluates the record (crest factors and ratios within limits).
    reasons : tuple of str
        Which limits were passed (empty when the basic method serves).
    """

    duration_s: float
    axes: dict = field(default_factory=dict)
    total_aw: float = math.nan
    total_vdv: float = math.nan
    health_aw: float | None = None
    basic_method_enough: bool = True
    reasons: tuple[str, ...] = ()

    @property
    def method(self) -> str:
        """The method the standard asks for, in words."""
        if self.basic_method_enough:
            return "basic (weighted RMS)"
        return "running RMS (MTVV) and VDV besides the RMS: " + "; ".join(self.reasons)

    def as_dict(self) -> dict:
        """Flat keys (``x_aw``, ``z_vdv``, ``total_aw`` …) for JSON and tables."""
        out: dict = {}
        for name, a in self.axes.items():
            out.update({f"{name}_aw": a.aw, f"{name}_vdv": a.vdv, f"{name}_mtvv": a.mtvv,
                        f"{name}_crest_factor": a.crest_factor})  # fmt: skip
        out.update(total_aw=self.total_aw, total_vdv=self.total_vdv, health_aw=self.health_aw,
                   basic_method_enough=self.basic_method_enough, method=self.method)  # fmt: skip
        return out


def running_rms_max(a_w: np.ndarray, fs_hz: float, window_s: float = MTVV_WINDOW_S) -> float:
    """The largest running RMS over ``window_s`` (linear integration; the whole record's
    RMS if it is shorter)."""
    n = max(1, min(a_w.size, int(round(window_s * fs_hz))))
    energy = np.concatenate(([0.0], np.cumsum(a_w.astype(float) ** 2)))
    return float(np.sqrt(np.max(energy[n:] - energy[:-n]) / n))


def axis_vibration(name: str, a_w: np.ndarray, fs_hz: float) -> AxisVibration:
    """The values of one weighted signal ``a_w``."""
    aw = float(np.sqrt(np.mean(a_w**2)))
    vdv = float((np.sum(a_w**4) / fs_hz) ** 0.25)
    crest = float(np.max(np.abs(a_w)) / aw) if aw > 0 else math.nan
    return AxisVibration(name, aw, vdv, running_rms_max(a_w, fs_hz), crest)


def axes_length(signals: Mapping[str, np.ndarray], known, what: str) -> int:
    """The common number of samples of ``signals`` (axis name → samples), every name one of
    ``known``.

    Raises
    ------
    InputError
        ``what``: an axis not in ``known``, signals of different lengths, or none.
    """
    unknown = [a for a in signals if a not in known]
    if unknown:
        raise InputError(f"{what}: unknown axis {unknown[0]!r} (known: {', '.join(known)})")
    lengths = {np.asarray(v).size for v in signals.values()}
    if len(lengths) != 1 or 0 in lengths:
        raise InputError(f"{what}: every axis needs the same number of samples, at least one")
    return lengths.pop()


def seat_vibration(
    signals: Mapping[str, np.ndarray], fs_hz: float, scored: slice | None = None
) -> SeatVibration:
    """Evaluate unweighted seat signals, axis name (of :data:`AXES`) → samples at ``fs_hz``.

    The weightings run over the whole records, started at rest at their first sample, and
    the values cover the rows ``scored`` (default all), so that the scoring's start is not
    read as a jump from zero (:func:`unsprung.metrics.kpi.ride_comfort`).

    Raises
    ------
    InputError
        An axis the standard does not name, signals of different lengths, or none.
    """
    rows = scored or slice(None)
    n_scored = len(range(axes_length(signals, AXES, "seat axes"))[rows])
    if n_scored == 0:
        raise InputError("seat axes: the scored rows are empty")
    duration = n_scored / fs_hz
    axes = {}
    for name, values in signals.items():
        weighted = apply_weighting(np.asarray(values, dtype=float), fs_hz, AXES[name].weighting)
        axes[name] = axis_vibration(name, weighted[rows], fs_hz)
    k = {n: AXES[n].k_comfort for n in axes}
    total_aw = math.sqrt(sum((k[n] * a.aw) ** 2 for n, a in axes.items()))
    total_vdv = sum((k[n] * a.vdv) ** 4 for n, a in axes.items()) ** 0.25
    health = [AXES[n].k_health * a.aw for n, a in axes.items() if AXES[n].k_health]
    reasons = []
    largest = max(k[n] * a.aw for n, a in axes.items())
    for n, a in axes.items():
        if not a.aw > 0 or k[n] * a.aw < DECIDING_SHARE * largest:
            continue  # an axis this far under the dominant one does not decide the method
        if a.crest_factor > CREST_FACTOR_LIMIT:
            reasons.append(f"{n} crest factor {a.crest_factor:.1f} > {CREST_FACTOR_LIMIT:g}")
        if a.mtvv / a.aw > MTVV_RATIO_LIMIT:
            reasons.append(f"{n} MTVV/aw {a.mtvv / a.aw:.2f} > {MTVV_RATIO_LIMIT:g}")
        ratio = a.vdv / (a.aw * duration**0.25)
        if ratio > VDV_RATIO_LIMIT:
            reasons.append(f"{n} VDV/(aw T^¼) {ratio:.2f} > {VDV_RATIO_LIMIT:g}")
    return SeatVibration(
        duration, axes, total_aw, total_vdv, max(health) if health else None, not reasons,
        tuple(reasons),
    )  # fmt: skip
