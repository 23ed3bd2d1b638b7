"""The one figure set-up of every plot ``unsprung`` draws: backend, law colours, PNG bytes.

Every figure is drawn off-screen (matplotlib's Agg backend, chosen before pyplot is first
imported, so a machine without a display draws the same) and handed on as PNG bytes, which
the caller writes atomically.
"""

from __future__ import annotations

import io

#: Colours of the laws other than passive (grey): matplotlib's cycle without its grey C7,
#: so a ninth law is not drawn in passive's colour.
LAW_COLOURS = tuple(f"C{i}" for i in range(10) if i != 7)
PASSIVE_COLOUR = "0.4"
#: The width report.html shows a figure at (its body's width), px, and the least height of
#: a figure's text there, px: a figure W inches wide is scaled by REPORT_WIDTH_PX / (W·dpi).
REPORT_WIDTH_PX = 1200
MIN_TEXT_PX = 10.0


def text_pt(width_in: float, px: float = MIN_TEXT_PX + 0.5) -> float:
    """The font size (pt) that shows ``px`` pixels high in the report for a figure
    ``width_in`` inches wide (the dpi cancels: pt·dpi/72 px drawn, scaled to the page)."""
    return px * 72.0 * width_in / REPORT_WIDTH_PX


def shown_px(fontsize_pt: float, width_in: float) -> float:
    """How high text of ``fontsize_pt`` is in the report on a figure ``width_in`` wide, px."""
    return fontsize_pt / 72.0 * REPORT_WIDTH_PX / width_in


def law_colour(index: int) -> str:
    """The colour of the ``index``-th law after passive (repeats after nine)."""
    return LAW_COLOURS[index % len(LAW_COLOURS)]


def pyplot():
    """``matplotlib.pyplot`` on the off-screen Agg backend (imported on first use)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig, dpi: float, *, tight_layout: bool = False, **savefig) -> bytes:
    """``fig`` as PNG bytes at ``dpi``, then closed (pyplot keeps no reference to it).

    ``tight_layout`` lays the figure out once before saving: cheaper than
    ``bbox_inches="tight"``, which draws the figure twice to find its bounds.
    """
    buf = io.BytesIO()
    if tight_layout:
        fig.tight_layout()
    fig.savefig(buf, format="png", dpi=dpi, **savefig)
    pyplot().close(fig)
    return buf.getvalue()
