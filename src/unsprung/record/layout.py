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

from unsprung.record.columns import CORNER_RGB, TIMELINE
from unsprung.record.scene import FOLLOW
from unsprung.record.signals import CORNER_SIGNALS

#: Where the 3-D camera sits relative to the car, m: behind, to the right and above, looking
#: at the car's centre (close enough that the car fills a good part of the view).
EYE_OFFSET_M = np.array([-5.5, -4.5, 2.2])


def car_view(start_m: np.ndarray) -> rrb.Spatial3DView:
    """The 3-D view of ``world`` in the frame of :data:`FOLLOW`, which moves along the road
    with the car (its x, y; no rotation): the camera rides with the car and the road passes
    under it. ``start_m`` is the car's first position (its height sets the look target)."""
    start = np.asarray(start_m, dtype=float)
    eye = rrb.EyeControls3D(
        kind="Orbital",
        position=EYE_OFFSET_M + [0.0, 0.0, start[2]],
        look_target=[0.0, 0.0, start[2]],
        eye_up=[0.0, 0.0, 1.0],
    )
    return rrb.Spatial3DView(
        origin=FOLLOW, contents="/world/**", name="car on the road", eye_controls=eye
    )


def signal_views(with_frequency: bool) -> list[rrb.TimeSeriesView]:
    """The time-series column: acceleration, the per-corner signals, the STFT estimate."""
    views = [
        rrb.TimeSeriesView(
            origin="signals",
            contents=["$origin/a_z", "$origin/a_wv"],
            name="CoG vertical acceleration (m/s²): raw grey, Wv-weighted purple",
            plot_legend=rrb.PlotLegend(visible=False),
        ),
    ]
    # legends would cover the traces: the colours are named in each title instead
    key = ", ".join(f"{c} {_colour_name(CORNER_RGB[c])}" for c in CORNER_RGB)
    for entity, (_, what, unit) in CORNER_SIGNALS.items():
        views.append(
            rrb.TimeSeriesView(
                origin=f"signals/{entity}",
                name=f"{what} ({unit}): {key}",
                plot_legend=rrb.PlotLegend(visible=False),
            )
        )
    if with_frequency:
        views.append(rrb.TimeSeriesView(origin="stft", name="STFT estimate and crossovers (Hz)"))
    return views


def _colour_name(rgb) -> str:
    """A plain name for a corner's line colour."""
    names = {"red": (214, 39, 40), "orange": (255, 127, 14), "blue": (31, 119, 180),
             "cyan": (23, 190, 207), "green": (44, 160, 44), "purple": (148, 103, 189)}  # fmt: skip
    return min(names, key=lambda n: sum((a - b) ** 2 for a, b in zip(names[n], rgb, strict=True)))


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
