"""Named calibrations of the comparison: the roads' and car's unknowns set as a study chose.

Both are chosen from passive runs only, against the thesis's nominal rows:

- ``thesis``: each unknown's best level one at a time, combined (docs/study-thesis-gap.md);
  of the two, the one with the lower passive error E when run (there is no default: a
  comparison runs uncalibrated unless ``--calibration`` names one);
- ``joint``: the unknowns fitted together (docs/study-calibration.md;
  ``scripts/calibration_study.py`` writes ``unsprung/data/joint_calibration.json``).
"""

from __future__ import annotations

import json
from importlib import resources

from unsprung.errors import InputError

#: Named calibrations: ``compare --calibration NAME`` reads ``unsprung/data/NAME_calibration.json``.
CALIBRATIONS = ("thesis", "joint")


def calibration(name: str | None) -> dict:
    """The road and car changes of a calibration (empty for None).

    A calibration holds ``psd_convention``, ``psd_a_scale`` and ``psd_n_offset``
    (the random layers' A and slope, :class:`unsprung.road.variant.RoadVariant`), ``road``
    (TOML overrides, each applied to the roads that have the field), ``vehicle``
    (parameters), ``tyre`` and ``envelope_scale`` (:class:`unsprung.car.config.SimConfig`).
    """
    if name is None:
        return {}
    if name not in CALIBRATIONS:
        raise InputError(f"unknown calibration {name!r}; choose one of: {', '.join(CALIBRATIONS)}")
    text = resources.files("unsprung.data").joinpath(f"{name}_calibration.json").read_text()
    return json.loads(text)
