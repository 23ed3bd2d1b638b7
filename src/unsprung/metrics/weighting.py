"""Human-vibration frequency weightings (ISO 2631-1) and their application to records.

Six weightings, each a continuous transfer function ``W(s) = num(s) / den(s)`` in
descending powers of s (s in rad/s):

- ``wv``: Zuo & Nayfeh's 4th/5th-order fit of ISO 2631-1 Wk (vertical comfort), thesis
  eq. 2.13.
- ``wms``: Zuo & Nayfeh's fit of ISO 2631-1 Wf (motion sickness). The thesis transcription
  (eq. 2.14) drops the denominator's s³ term (19.06), which leaves two poles in the right
  half-plane; the published filter has it, and with it the fit is within 0.15 dB of Wf over
  0.1–0.5 Hz.
- ``wk``, ``wf``, ``wd`` and ``we``: the exact ISO 2631-1 (Annex A) / ISO 8041 weightings
  (vertical, motion sickness, horizontal, rotational), each the product of a
  band-limiting high-pass and low-pass (2nd-order Butterworth, Q = 1/√2), the
  acceleration–velocity transition ``(1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)`` and the upward
  step ``(s² + s ω5/Q5 + ω5²) / (s² + s ω6/Q6 + ω6²)``.

Reference: L. Zuo, S. A. Nayfeh, "Low order continuous-time filters for approximation of
the ISO 2631-1 human vibration sensitivity weightings", J. Sound Vib. 265 (2003) 459–465.

Discretisation
--------------
:func:`apply_weighting` filters a uniformly sampled record in the frequency domain: the
record is zero-padded by the time the slowest filter pole needs to decay by 10⁻⁷, its DFT
is multiplied by ``W(j 2π f_k)`` at every bin, and the first ``n`` samples of the inverse
DFT are kept. This is the continuous filter, started at rest, applied to the band-limited
interpolant of the samples. Its magnitude is exact at every frequency up to Nyquist (there
is no bilinear warping and no hold droop), so the method is accurate at any sample rate
that resolves the signal; at 100 Hz a steady sine up to fs/5 = 20 Hz is weighted within
0.1 % (the only error is the 10⁻⁷ time-aliasing of the impulse-response tail and the
leakage of the start-up edge). The price is that the output is not causal to within the
band-limited interpolant's ringing (a few samples around a discontinuity), which no dose
metric notices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from unsprung.errors import InputError

#: Lowest sample rate accepted for weighting, Hz: Wk reaches 0.13 at 80 Hz, so a record must
#: resolve at least the 0.5–30 Hz comfort band with margin.
MIN_SAMPLE_RATE_HZ = 100.0


@dataclass(frozen=True)
class Weighting:
    """A continuous frequency weighting ``W(s) = num(s) / den(s)``.

    Attributes
    ----------
    name : str
        Short name (``wv``, ``wms``, ``wk``, ``wf``).
    label : str
        Human-readable description.
    num, den : tuple of float
        Polynomial coefficients in descending powers of s, s in rad/s.
    """

    name: str
    label: str
    num: tuple[float, ...]
    den: tuple[float, ...]

    def response(self, f_hz: np.ndarray | float) -> np.ndarray:
        """Complex response ``W(j 2π f)`` at frequencies ``f_hz`` (Hz)."""
        s = 2j * np.pi * np.asarray(f_hz, dtype=float)
        return np.polyval(self.num, s) / np.polyval(self.den, s)

    def magnitude(self, f_hz: np.ndarray | float) -> np.ndarray:
        """``|W(j 2π f)|`` at frequencies ``f_hz`` (Hz)."""
        return np.abs(self.response(f_hz))

    def poles(self) -> np.ndarray:
        """Poles of W(s), rad/s."""
        return np.roots(self.den)

    def settling_time(self, decay: float = 1e-7) -> float:
        """Time for the slowest pole's envelope to fall by ``decay``, s."""
        slowest = float(np.max(self.poles().real))
        if slowest >= 0.0:
            raise ValueError(f"weighting {self.name} is unstable (pole real part {slowest})")
        return math.log(1.0 / decay) / -slowest


def _polymul(*polys: np.ndarray) -> tuple[float, ...]:
    out = np.array([1.0])
    for p in polys:
        out = np.polymul(out, p)
    return tuple(float(c) for c in out)


def iso_weighting(
    name: str,
    label: str,
    f1: float,
    f2: float,
    f3: float,
    f4: float,
    q4: float,
    f5: float | None = None,
    q5: float | None = None,
    f6: float | None = None,
    q6: float | None = None,
) -> Weighting:
    """Build an exact ISO 2631-1 weighting from its corner frequencies (Hz) and Q factors.

    ``f2 = inf`` drops the low-pass, ``f3 = inf`` makes the a-v transition a pure 2nd-order
    low-pass, ``f5 = None`` drops the upward step.
    """
    q1 = 1.0 / math.sqrt(2.0)
    w1 = 2 * math.pi * f1
    num = [np.array([1.0, 0.0, 0.0])]  # band-limiting high-pass s² / (s² + ω1 s/Q1 + ω1²)
    den = [np.array([1.0, w1 / q1, w1**2])]
    if math.isfinite(f2):
        w2 = 2 * math.pi * f2
        num.append(np.array([w2**2]))
        den.append(np.array([1.0, w2 / q1, w2**2]))
    # a-v transition (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²), scaled to monic denominator
    w4 = 2 * math.pi * f4
    if math.isfinite(f3):
        w3 = 2 * math.pi * f3
        num.append(np.array([w4**2 / w3, w4**2]))
    else:
        num.append(np.array([w4**2]))
    den.append(np.array([1.0, w4 / q4, w4**2]))
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        num.append(np.array([1.0, w5 / q5, w5**2]))
        den.append(np.array([1.0, w6 / q6, w6**2]))
    return Weighting(name, label, _polymul(*num), _polymul(*den))


WV = Weighting(
    "wv",
    "Zuo & Nayfeh fit of ISO 2631-1 Wk (vertical comfort), thesis eq. 2.13",
    (87.72, 1138.0, 11336.0, 5453.0, 5509.0),
    (1.0, 92.6854, 2549.83, 25969.0, 81057.0, 79783.0),
)
WMS = Weighting(
    "wms",
    "Zuo & Nayfeh fit of ISO 2631-1 Wf (motion sickness), published form with the s^3 term",
    (0.1457, 0.2331, 13.75, 1.705, 0.3596),
    (1.0, 7.757, 19.06, 28.37, 18.52, 7.23),
)
#: The thesis's eq. 2.14 as transcribed: unstable, kept only so a test can show why.
WMS_AS_TRANSCRIBED = Weighting(
    "wms-transcribed",
    "thesis eq. 2.14 as transcribed (missing s^3 term; unstable)",
    WMS.num,
    (1.0, 7.757, 0.0, 28.37, 18.52, 7.23),
)
WK = iso_weighting(
    "wk", "ISO 2631-1 Wk (vertical, seated)", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91
)
WF = iso_weighting(
    "wf",
    "ISO 2631-1 Wf (motion sickness)",
    0.08,
    0.63,
    math.inf,
    0.25,
    0.86,
    0.0625,
    0.80,
    0.10,
    0.80,
)

#: Horizontal (x, y) seated: the a-v transition at 2 Hz, no upward step.
WD = iso_weighting("wd", "ISO 2631-1 Wd (horizontal, seated)", 0.4, 100.0, 2.0, 2.0, 0.63)
#: Rotational (roll, pitch, yaw) seated: the transition at 1 Hz.
WE = iso_weighting("we", "ISO 2631-1 We (rotational, seated)", 0.4, 100.0, 1.0, 1.0, 0.63)

WEIGHTINGS = {w.name: w for w in (WV, WMS, WK, WF, WD, WE)}

#: Weighting families selectable by ``--weighting``: (comfort, motion sickness).
FAMILIES = {"zuo-nayfeh": (WV, WMS), "iso": (WK, WF)}


def get_weighting(name: str | Weighting) -> Weighting:
    """Look a weighting up by name (``wv``, ``wms``, ``wk``, ``wf``)."""
    if isinstance(name, Weighting):
        return name
    try:
        return WEIGHTINGS[name]
    except KeyError:
        raise InputError(
            f"unknown weighting {name!r}; choose one of {', '.join(WEIGHTINGS)}"
        ) from None


def apply_weighting(
    signal: np.ndarray, fs_hz: float, weighting: str | Weighting, axis: int = 0
) -> np.ndarray:
    """Apply a frequency weighting to a uniformly sampled record.

    Parameters
    ----------
    signal : array_like
        Acceleration samples, m/s², along ``axis``.
    fs_hz : float
        Sample rate, Hz; at least :data:`MIN_SAMPLE_RATE_HZ`.
    weighting : str or Weighting
        The weighting or its name.
    axis : int
        Time axis of ``signal``.

    Returns
    -------
    numpy.ndarray
        The weighted record, same shape as ``signal``, m/s².

    Notes
    -----
    Frequency-domain filtering with zero padding; see the module docstring for the method
    and its error.
    """
    w = get_weighting(weighting)
    x = np.asarray(signal, dtype=float)
    if not np.isfinite(fs_hz) or fs_hz < MIN_SAMPLE_RATE_HZ:
        raise InputError(
            f"sample rate {fs_hz:g} Hz is below the {MIN_SAMPLE_RATE_HZ:g} Hz that weighting needs"
        )
    n = x.shape[axis]
    if n == 0:
        return x.copy()
    import scipy.fft  # here: the weighting families import without scipy (the CLI's parser)

    pad = int(math.ceil(w.settling_time() * fs_hz))
    nfft = scipy.fft.next_fast_len(n + pad, real=True)
    spectrum = scipy.fft.rfft(x, n=nfft, axis=axis)
    f = scipy.fft.rfftfreq(nfft, d=1.0 / fs_hz)
    shape = [1] * x.ndim
    shape[axis] = f.size
    spectrum *= w.response(f).reshape(shape)
    y = scipy.fft.irfft(spectrum, n=nfft, axis=axis)
    return np.take(y, np.arange(n), axis=axis)
