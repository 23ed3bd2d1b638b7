"""Where a previewing law's road comes from: a delay chain of heights ahead of each wheel.

A law with road preview (:class:`~unsprung.control.controllers.H2Preview`) reads, at every
update, the road heights ``z_r(t + jΔ)``, j = 0 … n, that each corner's wheel will meet over
the coming ``n`` periods ``Δ`` (the chain of :mod:`unsprung.control.preview`). The car is
taken to hold its speed over the preview (the driver holds the 1 s average within 1 %: at
1 % a 2 m preview's far end is 2 cm out). Three sources (``SOURCES``):

- ``ideal``: the true effective road (the wheel-centre surface the tyre model meets, less
  the wheel radius) at each wheel's own track, as the bound;
- ``sensor``: a look-ahead sensor of the road ahead of the car (a stereo camera's kind):
  it reads the effective road on cells of :attr:`PreviewSensor.resolution_m` along each
  wheel track, the law interpolating linearly between cell centres, each cell with its own
  height error (normal, :attr:`PreviewSensor.noise_m` 1σ, the same for both wheels of a
  side, which run on one track), delivered :attr:`PreviewSensor.latency_s` after it was
  taken; the sensor therefore looks ``L + v·latency`` ahead, at most
  :attr:`PreviewSensor.range_m`;
- ``wheelbase``: no sensor at all — each rear corner uses the road its front corner met,
  estimated from the front corner's own signals as ``z_u − (z_u − z_r)``: the hub height
  a leaky integral of the sensed hub velocity (high-passed at :data:`HUB_HIGHPASS_HZ`, so
  that it does not drift; a constant offset the chain is blind to, but the high-pass also
  leaves an error of about HUB_HIGHPASS_HZ / f of the road's change at f Hz: 10 % at 1 Hz,
  1 % at 10 Hz), less the sensed tyre deflection. The rear wheel meets that road when the car
  has travelled one wheelbase, so the delay is the gap between the front and rear wheels now
  over the distance the fronts covered per period over the last 1.2 wheelbases (the speed
  actually driven, from their positions); the preview is at most the wheelbase, and the
  front corners have none.

Figures of the sensor (assumed, not one product's data sheet): stereo cameras that preview
the road for active suspensions resolve its height to millimetres over 5–15 m ahead, at a
camera's frame rate; we take 3 mm 1σ per 5 cm cell, 50 ms from exposure to the law, 15 m
range. On a car that holds its speed the latency costs next to nothing (the sensor looks
that much farther ahead); it costs where the speed departs from the one the chain assumes,
by that departure times the chain's age, latency included. The cells' errors come from a
table of 65 536 deviates indexed by a hash of the cell and the side: they repeat after
3.3 km, longer than any road here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

#: The preview sources, the default first.
SOURCES = ("wheelbase", "sensor", "ideal")
#: Corner of the high-pass in the front corners' hub height estimate, Hz.
HUB_HIGHPASS_HZ = 0.1
#: Normal deviates the sensor's cell errors are drawn from, indexed by a hash of the cell.
_NOISE_TABLE = 1 << 16


@dataclass(frozen=True)
class PreviewSensor:
    """A look-ahead road sensor (module docstring)."""

    noise_m: float = 0.003  # height error per cell, 1σ, m
    resolution_m: float = 0.05  # cell length along the track, m
    latency_s: float = 0.05  # from exposure to the law, s
    range_m: float = 15.0  # farthest point it reads ahead of a wheel, m
    seed: int = 0  # of the cells' errors

    def check(self) -> None:
        for name in ("noise_m", "resolution_m", "latency_s", "range_m"):
            value = getattr(self, name)
            positive = name in ("resolution_m", "range_m")
            if not (np.isfinite(value) and (value > 0 if positive else value >= 0)):
                bound = "> 0" if positive else "≥ 0"
                raise ValueError(
                    f"preview sensor: {name} must be a finite number {bound}, got {value!r}"
                )


class RoadView(Protocol):
    """What a plant lets a previewing law know of its road and motion (n cars × 4 corners,
    ``fl, fr, rl, rr``)."""

    target_speed: np.ndarray  # (n,) m/s
    wheelbase_m: float

    def wheel_x(self) -> np.ndarray:
        """(n, 4) each wheel centre's x now, m."""

    def heights(self, x: np.ndarray) -> np.ndarray:
        """(n, 4) the effective road at ``x`` (n, 4) on each wheel's track, m."""


def chain_lengths(source: str, preview_m, speed: np.ndarray, dt: float) -> np.ndarray:
    """Periods ``n`` of each car's and corner's chain, (n_car, 4): ``preview_m`` (m, one or
    per car) over the distance a period covers at the car's ``speed``, rounded; 0 on the
    front corners with ``wheelbase``."""
    n = np.rint(np.asarray(preview_m, float) / (np.asarray(speed, float) * dt)).astype(int)
    n = np.broadcast_to(n, np.shape(speed))
    lengths = np.repeat(n[:, None], 4, axis=1)
    if source == "wheelbase":
        lengths[:, :2] = 0
    return lengths


class RoadAhead:
    """The chain of each car's corners from one source, ``(n, 4, n_max + 1)`` heights.

    ``lengths`` (n, 4) are the chains' periods (:func:`chain_lengths`); entries past a
    corner's length are left as they fall (its feedforward weights there are 0).
    """

    def __init__(
        self,
        source: str,
        view: RoadView,
        lengths: np.ndarray,
        dt: float,
        sensor: PreviewSensor | None = None,
    ):
        if source not in SOURCES:
            raise ValueError(f"preview source must be one of {', '.join(SOURCES)}, got {source!r}")
        self.source, self.view, self.dt = source, view, dt
        self.lengths = np.asarray(lengths, dtype=int)
        self.n_max = int(self.lengths.max(initial=0))
        self.sensor = sensor or PreviewSensor()
        self.speed = np.asarray(view.target_speed, dtype=float)
        n_car = len(self.speed)
        self._started = False
        self._aligned: dict[int, tuple] = {}
        if source == "sensor":
            self.sensor.check()
            self._lag = int(round(self.sensor.latency_s / dt))
            reach = self.lengths * (self.speed[:, None] * dt) + self.speed[:, None] * self._lag * dt
            if reach.max(initial=0.0) > self.sensor.range_m:
                raise ValueError(
                    f"preview sensor: {reach.max():.2f} m ahead (the preview and"
                    f" {self.sensor.latency_s:g} s of latency) is past its range of"
                    f" {self.sensor.range_m:g} m"
                )
            rng = np.random.default_rng(self.sensor.seed)
            self._noise = self.sensor.noise_m * rng.standard_normal(_NOISE_TABLE)
        if source == "wheelbase":
            step = self.speed * dt
            reach = (self.lengths * step[:, None]).max(initial=0.0)
            if reach > view.wheelbase_m + 0.5 * step.max(initial=0.0):  # half a period: rounding
                raise ValueError(
                    f"wheelbase preview: at most the wheelbase ({view.wheelbase_m:.3f} m) ahead"
                )
            self._leak = math.exp(-2 * math.pi * HUB_HIGHPASS_HZ * dt)
            self._hub = np.zeros((n_car, 2))
            self._hub_velocity = None

    # --- ideal and sensor: a ring of the farthest point, pushed every period ---------------

    def _ring_setup(self) -> None:
        lag = self._lag if self.source == "sensor" else 0
        self._ages = self.lengths + lag  # the age of the entry the chain's far end reads
        self._width = int(self._ages.max(initial=0)) + 1
        shape = (*self.lengths.shape, 2 * self._width)  # doubled: every window contiguous
        self._ring = np.zeros(shape)
        self._head = self._width - 1
        x_now = self.view.wheel_x()
        step = self.speed[:, None] * self.dt
        for age in range(self._width - 1, 0, -1):  # as if the car had always driven so
            self._push(x_now - age * step + (self._ages * step))  # (age 0: the first call's)
        # chain entry j of a corner is the ring's entry of age (length − j) + lag
        j = np.arange(self.n_max + 1)
        age = self.lengths[..., None] - j + lag
        self._take = np.clip(self._width - 1 - age, 0, self._width - 1)

    def _measure(self, x: np.ndarray) -> np.ndarray:
        if self.source == "ideal":
            return self.view.heights(x)
        # the sensor: cell centres on each side of x, each with its error, interpolated
        res = self.sensor.resolution_m
        u = x / res - 0.5
        cell = np.floor(u)
        frac = u - cell
        side = np.array([0, 1, 0, 1])  # fl, rl share the left track; fr, rr the right
        out = np.zeros_like(x)
        for k, weight in ((0, 1.0 - frac), (1, frac)):
            centre = (cell + k + 0.5) * res
            key = ((cell + k).astype(np.int64) * 2654435761 + side * 97) % _NOISE_TABLE
            out += weight * (self.view.heights(centre) + self._noise[key])
        return out

    def _push(self, x_far: np.ndarray) -> None:
        self._head = (self._head + 1) % self._width
        value = self._measure(x_far)
        self._ring[..., self._head] = value
        self._ring[..., self._head + self._width] = value

    def _ring_update(self) -> None:
        step = self.speed[:, None] * self.dt
        self._push(self.view.wheel_x() + self._ages * step)

    def _window(self) -> np.ndarray:
        start = self._head + 1  # the oldest entry's place in the doubled ring
        return self._ring[..., start : start + self._width]

    def _ring_weights(self, weights: np.ndarray) -> np.ndarray:
        """``weights`` on the chain (…, n, 4, n_max + 1) laid on the ring's window (each
        chain entry's place there), once per weights array."""
        kept = self._aligned.get(id(weights))
        if kept is None or kept[0] is not weights:
            used = np.arange(self.n_max + 1) <= self.lengths[..., None]
            where = np.broadcast_to(self._take, weights.shape)
            out = np.zeros((*weights.shape[:-1], self._width))
            # entries past a corner's length weigh 0 and are clipped onto one place: add
            lead = tuple(i[..., None] for i in np.indices(weights.shape[:-1]))
            np.add.at(out, (*lead, where), np.where(used, weights, 0.0))
            kept = self._aligned[id(weights)] = (weights, out)
        return kept[1]

    # --- wheelbase: the front corners' road, delayed by one wheelbase -----------------------

    def _wheelbase_setup(self) -> None:
        wheelbase = self.view.wheelbase_m
        longest = wheelbase / (self.speed.min() * self.dt)
        self._width = int(math.ceil(1.2 * longest)) + 2  # speed may dip below its target
        shape = (len(self.speed), 2, 2 * self._width)  # doubled: every window contiguous
        self._road = np.zeros(shape)  # the fronts' road estimates
        self._xf = np.zeros(shape)  # and where the fronts were
        self._head = self._width - 1
        x_now = self.view.wheel_x()[:, :2]
        step = (self.speed * self.dt)[:, None]
        for age in range(self._width - 1, 0, -1):  # as if the car had always driven so
            self._head = (self._head + 1) % self._width
            for ring, value in ((self._xf, x_now - age * step), (self._road, 0.0)):
                ring[..., self._head] = ring[..., self._head + self._width] = value

    def _wheelbase_update(self, state) -> None:
        # the front hubs' heights (a leaky trapezoidal integral) less their tyre deflection
        velocity = state.zu_dot[:, :2]
        if self._hub_velocity is None:
            self._hub_velocity = velocity.copy()
        self._hub *= self._leak
        self._hub += 0.5 * self.dt * (velocity + self._hub_velocity)
        self._hub_velocity[...] = velocity
        self._head = (self._head + 1) % self._width
        h, w = self._head, self._width
        self._road[..., h] = self._road[..., h + w] = self._hub - state.tyre_defl[:, :2]
        self._xf[..., h] = self._xf[..., h + w] = self.view.wheel_x()[:, :2]

    def _wheelbase_rear(self) -> np.ndarray:
        """The rear corners' chains (n, 2, n_max + 1): the rear wheel at t + jΔ is where the
        front was when the car had driven one wheelbase less — an age of the fronts' ring
        from their positions, at the mean speed they drove over it — interpolated."""
        start, w = self._head + 1, self._width
        xf = self._xf[..., start : start + w]  # oldest first, the newest at w − 1
        road = self._road[..., start : start + w]
        per_period = (xf[..., -1] - xf[..., 0]) / (w - 1)  # the speed driven, × Δ
        gap = xf[..., -1] - self.view.wheel_x()[:, 2:]  # front now − rear now
        j = np.arange(self.n_max + 1)
        age = (gap[..., None] - j * (self.speed[:, None, None] * self.dt)) / per_period[..., None]
        age = np.clip(age, 0.0, w - 1 - 1e-9)
        older = np.floor(age).astype(np.intp)
        frac = age - older
        newer_value = np.take_along_axis(road, w - 1 - older, axis=-1)
        older_value = np.take_along_axis(road, w - 2 - older, axis=-1)
        return newer_value + frac * (older_value - newer_value)

    def update(self, state) -> None:
        """Advance one period: take this period's reading (``state``, the sensed corner
        state, is read by ``wheelbase`` only)."""
        if not self._started:
            self._started = True
            if self.source == "wheelbase":
                self._wheelbase_setup()
            else:
                self._ring_setup()
        if self.source == "wheelbase":
            self._wheelbase_update(state)
        else:
            self._ring_update()

    def chain(self) -> np.ndarray:
        """The chains now, (n, 4, n_max + 1) heights (m); entries past a corner's length as
        they fall."""
        if self.source == "wheelbase":
            out = np.zeros((len(self.speed), 4, self.n_max + 1))
            out[:, 2:] = self._wheelbase_rear()
            return out
        return np.take_along_axis(self._window(), self._take, axis=-1)

    def dot(self, weights: np.ndarray) -> np.ndarray:
        """``Σ_j w_j z_j`` per car and corner, (…, n, 4), for ``weights`` (…, n, 4, n_max + 1)
        on the chain (a corner's entries past its length must weigh 0; kept ``weights`` are
        laid on the ring once)."""
        if self.source == "wheelbase":
            out = np.zeros(weights.shape[:-1])
            out[..., 2:] = np.einsum(
                "...scj,scj->...sc", weights[..., 2:, :], self._wheelbase_rear()
            )
            return out
        window = self._window()
        return np.einsum("...scj,scj->...sc", self._ring_weights(weights), window)

    def __call__(self, state) -> np.ndarray:
        """:meth:`update` then :meth:`chain`."""
        self.update(state)
        return self.chain()
