"""Laws that know the road ahead: the H2 law with optimal preview, and a simple rival.

Both read the road from :class:`~unsprung.control.road_ahead.RoadAhead` (its ``source``:
``wheelbase``, ``sensor`` or ``ideal``), which the closed loop attaches once it knows the
cars' speeds (:meth:`attach_road`, from the plant's road view).

- :class:`H2Preview` (``h2-preview``): the H2 law of :mod:`unsprung.control.h2` with the
  optimal feedforward on ``preview_m`` of road (:mod:`unsprung.control.preview`). Each
  corner of each car is designed for its own preview time ``τ = n Δ`` (``n`` periods of the
  chain at its speed), under the same constraints as ``h2`` — tyre-deflection power at
  ``holding_ratio`` × passive's and RMS force at ``force_ratio`` × UNS's, now *with* the
  feedforward — so the preview buys comfort at the same road holding and effort. A corner
  with no preview (``preview_m`` 0, or a front corner with ``wheelbase``) is ``h2``'s law
  exactly.
- :class:`SkyhookPreview` (``sh-preview``): active skyhook ``−c_a ż_s`` plus, where the
  corner has preview, a feedforward that cancels what the passive suspension passes from
  a road its wheel follows, read ``lead_s`` ahead (against the hub's and the actuator's
  lag, and against the lag of its own low-pass): ``−g (c_s ż_r + k_s z_r,hp)``, the height
  high-passed at :data:`SH_PREVIEW_HIGHPASS_HZ` (a hill is not cancelled), the road
  velocity the slope of the chain's last :data:`SH_PREVIEW_SLOPE_PERIODS` periods, the
  force low-passed (first order at ``cutoff_hz``: above wheel hop the wheel does not follow
  the road, and cancelling a road it does not follow shakes the car). Not optimal: a
  practical rival.
"""

from __future__ import annotations

import math

import numpy as np

from unsprung.control.controllers import H2, Controller
from unsprung.control.h2 import design_for_constraints, design_h2, preview_weights
from unsprung.control.road_ahead import SOURCES, PreviewSensor, RoadAhead, RoadView, chain_lengths

#: The corner of ``sh-preview``'s high-pass on the previewed height, Hz.
SH_PREVIEW_HIGHPASS_HZ = 0.5
#: The periods ``sh-preview`` takes the previewed road's slope over.
SH_PREVIEW_SLOPE_PERIODS = 4


def _non_negative(law: Controller, name: str, unit: str) -> float:
    value = law.params[name]
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value < math.inf:
        who = law.name or type(law).__name__
        raise ValueError(f"{who}: {name} must be a number ≥ 0 {unit}, got {value!r}")
    return float(value)


def _sensor(law: Controller) -> PreviewSensor:
    """The law's source and look-ahead sensor from its parameters, checked (a bad one is a
    ValueError naming itself, raised when the law is built, before any run)."""
    who = law.name or type(law).__name__
    source = law.params["source"]
    if source not in SOURCES:
        raise ValueError(f"{who}: source must be one of {', '.join(SOURCES)}, got {source!r}")
    fields = ("noise_m", "resolution_m", "latency_s", "range_m")
    values = {f: _non_negative(law, f"sensor_{f}", "") for f in fields}
    sensor = PreviewSensor(**values, seed=int(law.params["sensor_seed"]))
    try:
        sensor.check()
    except ValueError as exc:
        raise ValueError(f"{who}: {exc}") from None
    return sensor


def _road_ahead(law: Controller, view: RoadView, preview_m) -> RoadAhead:
    """The law's road source for ``view``'s cars, ``preview_m`` (m, per car or one for all)
    ahead, from its parameters (its sensor checked when it was built)."""
    source, sensor = law.params["source"], law.preview_sensor
    lengths = chain_lengths(source, preview_m, view.target_speed, law.dt_control)
    try:
        return RoadAhead(source, view, lengths, law.dt_control, sensor)
    except ValueError as exc:
        raise ValueError(f"{law.name}: {exc}") from None


class H2Preview(H2):
    """``h2`` with road preview (module docstring)."""

    mode_names = ("H2-preview",)
    needs_road = True

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        self.preview_sensor = _sensor(self)
        _non_negative(self, "preview_m", "m")
        self._road: RoadAhead | None = None

    def _design(self, corner: int, preview_s: float):
        p, qc = self.params, self.corners[corner]
        weighting, q_c, r_f = p["weighting"], float(p["q_c"]), float(p["r_F"])
        if p["q_rh"] is not None:  # fixed weights: h2's feedback, the feedforward added
            return design_h2(qc, weighting, q_c, p["q_rh"], r_f)
        force = None if p["force_ratio"] is None else float(p["force_ratio"])
        holding = float(p["holding_ratio"])
        return design_for_constraints(qc, weighting, q_c, holding, force, r_f, preview_s)

    def attach_road(self, view: RoadView) -> None:
        """Design every car's corners for the preview their speed gives, and read the road
        from ``view`` (called by the closed loop after :meth:`reset`)."""
        road = _road_ahead(self, view, _non_negative(self, "preview_m", "m"))
        n_car, dt = len(road.speed), self.dt_control
        n_w = self._k_filter.shape[1]
        self._k_sim = np.empty((n_car, self.n_corner, 4))
        self._k_w_sim = np.empty((n_car, self.n_corner, n_w))
        self._weights = np.zeros((n_car, self.n_corner, road.n_max + 1))
        used = {}
        for i in range(n_car):
            for c in range(self.n_corner):
                n = int(road.lengths[i, c])
                design = self._design(c, n * dt) if n else self.designs[c]
                used[id(design)] = design
                self._k_sim[i, c], self._k_w_sim[i, c] = design.k[:4], design.k[4:]
                if n:
                    self._weights[i, c, : n + 1] = preview_weights(design, dt, n)
        self._used = list(used.values())  # what the sampled-loop check must see
        self._road = road if road.n_max else None  # no preview anywhere: h2 exactly

    def _sampled_designs(self):
        return getattr(self, "_used", self.designs)

    def force(self, s):
        if self._road is None:
            if not hasattr(self, "_weights"):
                raise ValueError(f"{self.name}: no road attached (the law runs on the full car)")
            return super().force(s)
        f = self._feedback(s, self._k_sim, self._k_w_sim, "scw,scw->sc")
        self._road.update(s)
        return f + self._road.dot(self._weights)


class SkyhookPreview(Controller):
    """``sh-preview`` (module docstring)."""

    mode_names = ("SH-preview",)
    needs_road = True

    def __init__(self, corners, **params):
        super().__init__(corners, **params)
        self.preview_sensor = _sensor(self)
        _non_negative(self, "lead_s", "s")
        _non_negative(self, "cutoff_hz", "Hz")
        self.k_s = np.array([c.k_s for c in corners])
        self._road: RoadAhead | None = None

    def reset(self, n_sim, dt_control, mode=None, f_est=None):
        super().reset(n_sim, dt_control, mode, f_est)
        self._slow = self._feed = None

    def attach_road(self, view: RoadView) -> None:
        """Read the road from ``view`` (called by the closed loop after :meth:`reset`)."""
        lead = _non_negative(self, "lead_s", "s")
        road = _road_ahead(self, view, lead * np.asarray(view.target_speed, dtype=float))
        self._has = road.lengths > 0  # the corners with a feedforward
        # the road lead_s ahead and its slope over the periods before: weights on the chain
        self._probes = np.zeros((2, *road.lengths.shape, road.n_max + 1))
        end = road.lengths
        back = np.maximum(end - SH_PREVIEW_SLOPE_PERIODS, 0)
        periods = np.maximum(end - back, 1) * self.dt_control
        np.put_along_axis(self._probes[0], end[..., None], 1.0, axis=-1)
        np.put_along_axis(self._probes[1], end[..., None], 1.0 / periods[..., None], axis=-1)
        np.put_along_axis(self._probes[1], back[..., None], -1.0 / periods[..., None], axis=-1)
        self._probes[1][~self._has] = 0.0
        self._road = road
        self._leak = math.exp(-2 * math.pi * SH_PREVIEW_HIGHPASS_HZ * self.dt_control)
        cutoff = _non_negative(self, "cutoff_hz", "Hz")
        self._smooth = -math.expm1(-2 * math.pi * cutoff * self.dt_control)

    def force(self, s):
        f = -self.c_a * s.zs_dot
        if self._road is None:
            raise ValueError(f"{self.name}: no road attached (the law runs on the full car)")
        self._road.update(s)
        end, velocity = self._road.dot(self._probes)
        if self._slow is None:
            self._slow = end.copy()
        self._slow += (1.0 - self._leak) * (end - self._slow)  # first-order low-pass
        gain = float(self.params["gain"])
        feed = -gain * (self.c_s * velocity + self.k_s * (end - self._slow))
        if self._feed is None:
            self._feed = np.zeros_like(feed)
        self._feed += self._smooth * (feed - self._feed)  # low-passed below wheel hop
        return f + np.where(self._has, self._feed, 0.0)
