"""What the report plots of a run besides its KPIs: time histories and spectra.

:func:`run_signals` condenses a run's trace (1 kHz, every channel) into what the report's
``fig_<road>_<speed>_signals.png`` shows — small enough to travel back from a worker with
the KPI rows:

- over the scored section, at the resolution the figure draws them with
  (:data:`PLOT_COLUMNS` columns, :func:`pixel_columns`: each column's least and greatest
  value, so the peaks are kept): the CoG vertical acceleration, raw and Wv-weighted
  (m/s²);
- the one-sided PSDs (Welch, 2 s Hann windows, 0.5 Hz bins — one window of the whole
  section if it is shorter —, up to 50 Hz) of the CoG
  acceleration and of the unsprung acceleration (mean over the four corners),
  (m/s²)²/Hz;
- the car's body and wheel-hop frequencies (the corners' uncoupled quarter-car resonances,
  thesis eq. 3.1: least and greatest over the corners), Hz, which the spectra mark.
"""

from __future__ import annotations

import numpy as np

#: Columns of the time histories the report draws: about the pixels of a panel of the
#: signals figure (12 in at 150 dpi, two panels across).
PLOT_COLUMNS = 700
#: Welch window, s (0.5 Hz resolution), and the highest frequency kept, Hz.
PSD_WINDOW_S = 2.0
PSD_MAX_HZ = 50.0


def run_signals(run) -> dict | None:
    """The plotted signals of ``run`` (None if it failed or scored too little)."""
    from scipy.signal import welch

    from unsprung.metrics.weighting import apply_weighting

    tr = run.trace
    if run.error is not None:
        return None
    sl = tr.scored
    a_z = tr.a_z[sl]
    fs = 1.0 / tr.dt
    if a_z.size < 256:  # too short for a spectrum
        return None
    a_wv = apply_weighting(a_z, fs, "wv")
    t = tr.t[sl] - tr.t[sl][0]
    nper = min(int(PSD_WINDOW_S * fs), a_z.size)  # a short section: one window, coarser bins
    f, psd_body = welch(a_z, fs, nperseg=nper)
    _, psd_hub = welch(tr.zu_ddot[sl], fs, nperseg=nper, axis=0)
    keep = f <= PSD_MAX_HZ
    # new arrays, not views: a view of the trace would keep the whole trace alive
    t_cols, drawn = pixel_columns(t, {"a_z": a_z, "a_wv": a_wv}, PLOT_COLUMNS)
    return {
        "t": t_cols,
        **drawn,
        "f": f[keep],
        "psd_body": psd_body[keep],
        "psd_hub": psd_hub[keep].mean(axis=1),
        "modes_hz": mode_frequencies(run.info),
    }


def mode_frequencies(info) -> dict[str, tuple[float, float]]:
    """The body and wheel-hop frequencies of the car's corners (thesis eq. 3.1), Hz: the
    least and the greatest over the corners of each."""
    from unsprung.linear.quarter_car import resonances_hz

    pairs = [resonances_hz(qc) for qc in info.quarter_cars()]
    body, hop = zip(*pairs, strict=True)
    return {"body": (min(body), max(body)), "wheel hop": (min(hop), max(hop))}


def pixel_columns(t: np.ndarray, signals: dict, columns: int) -> tuple[np.ndarray, dict]:
    """Signals sampled at ``t`` as a plot of ``columns`` columns draws them.

    The samples are split into ``columns`` runs of equal length (or fewer, the last run
    shorter); each run gives two points, at its first and last time: its least and its
    greatest value, in the order they came. A line through them draws what a line through
    every sample draws at that resolution, peaks included, from 2 points a column.

    Returns
    -------
    t : ndarray
        The points' times, s (2 a column).
    signals : dict
        Each signal's values at them (new arrays); the input itself if it has no more
        than 2 samples a column.
    """
    n = t.size
    per = -(-n // max(1, columns))
    if per <= 2:
        return t.copy(), {k: np.array(v) for k, v in signals.items()}
    m = -(-n // per)
    start = np.arange(m) * per
    end = np.minimum(start + per, n) - 1
    t_out = np.stack((t[start], t[end]), axis=1).ravel()
    out = {}
    for name, y in signals.items():
        padded = np.concatenate((y, np.full(m * per - n, y[-1])))  # the last run: its end
        runs = padded.reshape(m, per)
        lo, hi = runs.argmin(axis=1), runs.argmax(axis=1)
        first = np.where(lo <= hi, runs.min(axis=1), runs.max(axis=1))
        second = np.where(lo <= hi, runs.max(axis=1), runs.min(axis=1))
        out[name] = np.stack((first, second), axis=1).ravel()
    return t_out, out
