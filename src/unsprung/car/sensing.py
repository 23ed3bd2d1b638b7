"""Realistic sensing and actuation: what a suspension ECU measures, and a lagging actuator.

With ``SimConfig(sensing="ideal")`` (the default) every law reads the exact corner state
(:mod:`unsprung.car.plant`). With ``"realistic"`` it reads what an ECU with one vertical
accelerometer on the body above each corner, one on each hub and a stroke sensor per
corner would have:

- accelerations ``z̈_s``, ``z̈_u``: the true ones (one physics step old, as the ideal sensing has
  them) plus a constant bias per sensor (normal, :attr:`SensorSpec.bias_g` 1σ) and white
  noise of :attr:`SensorSpec.noise_density_g_rthz` over the Nyquist band of the control
  rate (σ = density·√(f_control / 2));
- velocities ``ż_s``, ``ż_u``: not from the state but integrated from those accelerations:
  each acceleration high-passed (first order at :attr:`SensorSpec.highpass_hz`, which takes
  out the bias), then integrated by a leaky integrator ``v_k = λ v_(k−1) + Δt a_k``,
  ``λ = exp(−2π f_hp Δt)`` (which keeps the integral from drifting): the estimate is the
  true velocity through ``s² / (s + ω_hp)²``, 0.92 in gain and 33° ahead in phase at 1 Hz,
  0.99 and 11° at 3 Hz — the common practice of semi-active ECUs, and what their laws face;
- stroke: the true one plus white noise (:attr:`SensorSpec.stroke_noise_m`), its rate the
  difference of the two velocity estimates; the tyre deflection, which no production
  sensor measures, stays exact (only LQR reads it).

Figures (assumed, not one part's data sheet): MEMS accelerometers of the kind used for
body and wheel motion list noise densities of 100–300 µg/√Hz and zero-g offsets of tens of
mg; we take 300 µg/√Hz (the z axis is usually the noisiest) and 20 mg 1σ after mounting.

The actuator (``SimConfig.actuator_lag_s`` τ > 0) follows its command with a first-order
lag, exact for a command held over each control period: ``F ← F + (1 − e^(−Δt/τ))·(F_cmd −
F)``, then its force limit.

The noise is drawn from one generator per batch seeded by ``SimConfig.sensor_seed``: a
car's noise depends on its place in the batch (ideal sensing keeps every car's bits
independent of the batch around it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Standard gravity, m/s² (the g of the sensor figures).
G = 9.80665
#: The sensing models ``SimConfig.sensing`` selects, the default first.
SENSING = ("ideal", "realistic")


@dataclass(frozen=True)
class SensorSpec:
    """The realistic sensors' figures (module docstring)."""

    noise_density_g_rthz: float = 300e-6  # accelerometer noise density, g/√Hz
    bias_g: float = 0.02  # accelerometer bias, 1σ per sensor, g
    highpass_hz: float = 0.3  # corner of the velocity estimate's high-pass, Hz
    stroke_noise_m: float = 2e-4  # stroke sensor noise, 1σ, m


REALISTIC = SensorSpec()


class RealisticSensing:
    """The measured corner state of ``n_sim`` cars sampled every ``dt`` s (module docstring)."""

    def __init__(self, n_sim: int, dt: float, spec: SensorSpec = REALISTIC, seed: int = 0):
        self.spec, self.dt = spec, dt
        self._rng = np.random.default_rng(seed)
        shape = (2, n_sim, 4)  # body, hub × cars × corners
        self.bias = self._rng.normal(0.0, spec.bias_g * G, shape)
        self.sigma = spec.noise_density_g_rthz * G * math.sqrt(0.5 / dt)
        self.leak = math.exp(-2.0 * math.pi * spec.highpass_hz * dt)
        self.velocity = np.zeros(shape)  # the estimates; the cars start at rest vertically
        self._acc_hp = np.zeros(shape)  # the high-passed accelerations
        self._acc_last = None  # the last measured accelerations

    def apply(self, state) -> None:
        """Replace the ideal readings of ``state`` (a CornerState) by the measured ones."""
        n = state.zs_ddot.shape
        noise = self._rng.standard_normal((2, *n))
        acc = np.stack((state.zs_ddot, state.zu_ddot)) + self.bias + self.sigma * noise
        if self._acc_last is None:  # the filter starts settled on the first sample
            self._acc_last = acc.copy()
        # first-order high-pass of the acceleration: y_k = λ (y_(k−1) + a_k − a_(k−1))
        self._acc_hp += acc - self._acc_last
        self._acc_hp *= self.leak
        self._acc_last = acc
        self.velocity *= self.leak
        self.velocity += self.dt * self._acc_hp
        state.zs_ddot[...], state.zu_ddot[...] = acc
        state.zs_dot[...], state.zu_dot[...] = self.velocity
        state.stroke[...] += self.spec.stroke_noise_m * self._rng.standard_normal(n)
        np.subtract(self.velocity[0], self.velocity[1], out=state.stroke_dot)


class ActuatorLag:
    """A first-order lag of time constant ``tau`` (s) on the commanded force, per corner."""

    def __init__(self, n_sim: int, dt: float, tau: float):
        self.alpha = -math.expm1(-dt / tau)  # 1 − e^(−Δt/τ), exact for a held command
        self.force = np.zeros((n_sim, 4))

    def __call__(self, command: np.ndarray) -> np.ndarray:
        """The force the actuator gives this period for ``command`` (N, in place ok)."""
        self.force += self.alpha * (command - self.force)
        return self.force
