"""Quarter-car frequency responses of any registered law: analytic or from the MuJoCo rig.

Analytic responses exist for the linear laws (passive, sh, gh, hybrid, uns), LQR and H2;
the rig's come from a chirp (:func:`unsprung.quarter.inputs.chirp`) through the FFT-ratio
estimator of :mod:`unsprung.linear.frf`, reduced to 1/24-octave bands. Magnitudes are of the
response to road displacement: sprung and unsprung acceleration in 1/s², sprung
displacement and tyre deflection dimensionless.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from unsprung.control.registry import build_controller, get_law
from unsprung.errors import InputError
from unsprung.linear.frf import band_average, fft_ratio, log_grid
from unsprung.linear.quarter_car import IWM, QuarterCar, frequency_response, state_response
from unsprung.quarter.inputs import RoadInput, chirp
from unsprung.quarter.rig import Variant, simulate_quarter_car

RESPONSES = ("sprung_acc", "sprung_disp", "unsprung_acc", "tyre_defl")
LINEAR_LAWS = ("passive", "sh", "gh", "hybrid", "uns")


def default_grid() -> np.ndarray:
    """1/24-octave band centres from 0.3 to 30 Hz."""
    return log_grid(0.3, 30.0, 24)


def lqr_response(qc: QuarterCar, f_hz: np.ndarray, **params) -> dict[str, np.ndarray]:
    """Exact responses of the LQR closed loop to road displacement (``ż_r = s z_r``)."""
    design = build_controller("lqr", [qc], **params).designs[0]
    a_cl = design.closed_loop()  # design_lqr has checked it is stable
    # per unit road displacement, entering through its velocity alone: (n_f, 4)
    _, s, x = state_response(a_cl, np.zeros(4), design.e, f_hz)
    stroke, _, tyre, _ = x.T
    sprung_acc = x @ a_cl[1]
    unsprung_acc = x @ a_cl[3] + design.e[3] * s
    return {
        "sprung_acc": np.abs(sprung_acc),
        "sprung_disp": np.abs(stroke + tyre + 1.0),
        "unsprung_acc": np.abs(unsprung_acc),
        "tyre_defl": np.abs(tyre),
    }


def analytic_response(
    name: str, f_hz: np.ndarray, qc: QuarterCar = IWM, **params
) -> dict[str, np.ndarray]:
    """Magnitudes of the exact responses of a linear law (or LQR, or H2)."""
    get_law(name)
    if name == "lqr":
        return lqr_response(qc, f_hz, **params)
    if name == "h2":
        response = build_controller("h2", [qc], **params).designs[0].frequency_response(f_hz)
        return {k: np.abs(response[k]) for k in RESPONSES}
    if name not in LINEAR_LAWS:
        raise InputError(
            f"controller {name!r} switches or saturates and has no analytic response;"
            " use --source mujoco"
        )
    return frequency_response(qc, f_hz, name, params.get("alpha", 0.5)).magnitudes()


def rig_responses(
    variants: Sequence[Variant],
    qc: QuarterCar = IWM,
    road: RoadInput | None = None,
    f_hz: np.ndarray | None = None,
):
    """Band-averaged responses of each controller variant on the rig driven by a chirp.

    Returns
    -------
    f_hz : ndarray
    responses : list of dict
        One dict of :data:`RESPONSES` magnitudes per variant.
    trace : QCTrace
        The raw trace (for plots of the STFT estimate and switching).
    """
    road = road or chirp()
    f_hz = default_grid() if f_hz is None else f_hz
    trace, _ = simulate_quarter_car(variants, road, qc)
    # (n_steps, n_sim, 4): the outputs in the order of RESPONSES, transformed in one go
    y = np.stack([trace.zs_ddot, trace.z_s, trace.zu_ddot, trace.tyre_defl], axis=-1)
    f, x_spec, y_spec = fft_ratio(road.z_r, y, road.dt)
    gains = band_average(f, x_spec, y_spec, f_hz)  # (n_band, n_sim, 4)
    responses = [{k: gains[:, i, j] for j, k in enumerate(RESPONSES)} for i in range(len(variants))]
    return f_hz, responses, trace
