"""Tyre geometry: the surface the wheel centre rides on, for a rigid or an enveloping tyre.

The car's tyre is a vertical spring in series with a contact (models/iwm_car.xml); what the
road looks like to it is the *wheel-centre surface*, where its ground patches are put
(:mod:`unsprung.car.contact`). Two tyres (``--tyre``):

- ``rigid``: a rigid disc of the wheel radius R and :data:`TYRE_WIDTH_M` — the road dilated
  by that cylinder, plus R. On a step or a cleat it climbs on the edge at once, as a rigid
  wheel does.
- ``enveloping`` (default): MF-Swift's tandem elliptical cam (Schmeitz, "A semi-empirical
  three-dimensional model of the pneumatic tyre rolling over arbitrarily uneven road
  surfaces", PhD thesis, TU Delft 2004; Pacejka, "Tire and Vehicle Dynamics", 3rd ed.,
  §10.1). An elliptical cam — the tyre's outer contour — rests on the road where it first
  touches it (:func:`unsprung.road.envelope.cam_envelope`, averaged over parallel cams
  across the tyre's width), and two such cams, the tandem base ``l_s`` apart, ride ahead of
  and behind the wheel centre: the effective road height is their mean,
  ``w(x) = ½ [e(x + l_s/2) + e(x − l_s/2)]``. The base is a share of the contact length,
  which grows with the tyre's deflection ρ, so it is evaluated as the car runs
  (:func:`tandem_half_base`); a wheel in the air has no contact length and its two cams
  meet. ``wheel_centre_surface`` is the single cam's surface plus R; the tandem is taken
  on it by the ground patches.

Why a base that follows the load: two points a fixed ``l_s`` apart cancel a wavelength of
``2 l_s`` exactly (a zero of ``cos(π l_s / λ)``: at 10 km/h an unsprung spectrum would have
a null near 14 Hz, as a fixed footprint's mean has its comb), while a tyre's contact length
moves with its load, and so does the null. docs/physics.md measures what is left of it.

Parameters (a TNO MF-Swift 6.1 property file of a 205/60 R15, the example tyre of the
open-source MFeval; its cam semi-axes are given as multiples of the free radius, which we
take as R for our 205/55 R16 of nearly the same radius, 0.316 against 0.314 m):
``ELLIPS_LENGTH`` 1.471 (a_e/R), ``ELLIPS_HEIGHT`` 0.9622 (b_e/R), ``ELLIPS_ORDER`` 1.5174
(c_e), ``ELLIPS_SHIFT`` 0.8335 (l_s over the contact length 2a) and the contact half-length
``a = R (Q_RA2 ρ/R + Q_RA1 sqrt(ρ/R))`` with ``Q_RA1`` 0.671, ``Q_RA2`` 0.733 (Besselink,
Schmeitz & Pacejka 2010, eq. 9): 2a = 0.12 m front and 0.09 m rear at the static loads.
:data:`TYRE_WIDTH_M` is about the width of a 205-section tyre.
"""

from __future__ import annotations

import numpy as np

#: The tyre's width across the road, m (both tyres).
TYRE_WIDTH_M = 0.2
#: The elliptical cam's semi-axis along the road and its height, as multiples of R.
CAM_LENGTH = 1.471
CAM_HEIGHT = 0.9622
#: The cam's exponent (2: an ellipse; lower: more pointed at its bottom).
CAM_ORDER = 1.5174
#: The tandem base l_s as a share of the contact length 2a.
CAM_SHIFT = 0.8335
#: The contact half-length's coefficients: a = R (Q_RA2 ρ/R + Q_RA1 sqrt(ρ/R)).
Q_RA1 = 0.671
Q_RA2 = 0.733
#: The tyres ``--tyre`` selects, the default first.
TYRES = ("enveloping", "rigid")
#: Also accepted by :class:`~unsprung.car.config.SimConfig`: the rigid *sphere* of the first
#: contact design, kept so the patch contact can be checked against MuJoCo's own full-radius
#: sphere wheels on the raw road (tests/test_vehicle_contact.py).
SHAPES = (*TYRES, "sphere")


def cam_axes(radius: float, envelope_scale: float = 1.0) -> tuple[float, float, float]:
    """The elliptical cam's ``(a_e, b_e, c_e)`` for a tyre of ``radius`` m: m, m, -.

    ``envelope_scale`` stretches the cam along the road (a tyre that envelops over a longer
    length than Schmeitz's fit: a calibration's unknown), its height kept.
    """
    return CAM_LENGTH * radius * envelope_scale, CAM_HEIGHT * radius, CAM_ORDER


def contact_half_length(deflection, radius: float):
    """The contact patch's half-length ``a`` at tyre deflection ``deflection`` (m), m; 0 for
    a tyre in the air."""
    rho = np.maximum(deflection, 0.0) / radius
    return radius * (Q_RA2 * rho + Q_RA1 * np.sqrt(rho))


def tandem_half_base(deflection, radius: float):
    """Half the tandem base, ``l_s / 2 = CAM_SHIFT · a``, at deflection ``deflection`` (m), m."""
    return CAM_SHIFT * contact_half_length(deflection, radius)


def wheel_centre_surface(
    road, radius: float, tyre: str = "enveloping", envelope_scale: float = 1.0
) -> np.ndarray:
    """Height of the wheel centre over each grid point of ``road``, m, shape (ny, nx).

    For the enveloping tyre, over a single cam of :func:`cam_axes` (the tandem is taken
    where the surface is read, at the base the tyre's deflection gives:
    :func:`tandem_half_base`, times the same ``envelope_scale``).
    """
    if tyre == "rigid":
        return road.envelope(radius, TYRE_WIDTH_M, shape="disc") + radius
    if tyre == "enveloping":
        return road.cam_envelope(*cam_axes(radius, envelope_scale), TYRE_WIDTH_M) + radius
    if tyre == "sphere":
        return road.envelope(radius) + radius
    raise ValueError(f"tyre must be one of {', '.join(SHAPES)}, got {tyre!r}")
