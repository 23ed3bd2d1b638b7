"""The blueprint stored in a recording: what the viewer shows when it opens the file.

Layout, left to right::

    ┌──────────────────────────┬────────────────────────────────┐
    │ 3-D: road and car,       │ CoG acceleration: raw, Wv      │
    │ camera tracking the car  │ control force F_c (4 corners)  │
    ├──────────────────────────┤ tyre load F_z                  │
    │ controller mode (states) │ suspension stroke              │
    ├──────────────────────────┤ STFT estimate and crossovers   │
    │ KPIs (Markdown)          │ (only if the run has either)   │
    └──────────────────────────┴────────────────────────────────┘

The blueprint and selection panels start collapsed and the time panel shows ``sim_time``.
"""

from __future__ import annotations

import numpy as np
import rerun.blueprint as rrb

from unsprung.record.columns import TIMELINE
from unsprung.record.signals import CORNER_SIGNALS

#: Where the 3-D camera starts, relative to the car's first position, m: behind, to the
#: right and above, looking at the car.
EYE_OFFSET_M = np.array([-7.0, -6.0, 3.0])


def car_view(start_m: np.ndarray) -> rrb.Spatial3DView:
    """The 3-D view of ``world`` with an orbital camera that tracks ``world/car``."""
    start = np.asarray(start_m, dtype=float)
    eye = rrb.EyeControls3D(
        kind="Orbital",
        position=start + EYE_OFFSET_M,
        look_target=start,
        eye_up=[0.0, 0.0, 1.0],
        tracking_entity="world/car",
    )
    return rrb.Spatial3DView(origin="world", name="car on the road", eye_controls=eye)


def signal_views(with_frequency: bool) -> list[rrb.TimeSeriesView]:
    """The time-series column: acceleration, the per-corner signals, the STFT estimate."""
    views = [
        rrb.TimeSeriesView(
            origin="signals",
            contents=["$origin/a_z", "$origin/a_wv"],
            name="CoG vertical acceleration (m/s²)",
        ),
    ]
    for entity, (_, what, unit) in CORNER_SIGNALS.items():
        views.append(rrb.TimeSeriesView(origin=f"signals/{entity}", name=f"{what} ({unit})"))
    if with_frequency:
        views.append(rrb.TimeSeriesView(origin="stft", name="STFT estimate and crossovers (Hz)"))
    return views


def recording_blueprint(start_m, *, with_frequency: bool = True) -> rrb.Blueprint:
    """The viewer layout of a run recording.

    Parameters
    ----------
    start_m : array_like, shape (3,)
        The car's first position (CoG, world frame), m: where the camera starts looking.
    with_frequency : bool
        Whether to include the STFT-estimate view (a run without an estimator or
        crossovers has nothing to show there).
    """
    left = rrb.Vertical(
        car_view(start_m),
        rrb.StateTimelineView(origin="mode", name="controller mode"),
        rrb.TextDocumentView(origin="kpi/summary", name="KPIs"),
        row_shares=[4, 1, 2],
    )
    right = rrb.Vertical(*signal_views(with_frequency))
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[2, 3]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, state="expanded"),
        auto_views=False,
    )
