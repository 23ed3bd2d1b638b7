"""One road at one speed with the comparison's controllers: the body of ``scripts/*.py``.

:func:`run_scenario` runs the batch through :func:`unsprung.study.compare.run_compare` (the
same outputs as ``unsprung compare``) and :func:`print_table` prints it in the layout of the
thesis's Tables 6.1–6.8 beside the thesis's numbers. The scripts' command line is
:func:`unsprung.commands.scenario.scenario_main`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path


def print_table(rows: list[dict], road: str, speed: float) -> None:
    """``rows`` as the thesis's Table 6.x for ``road`` at ``speed`` (km/h), the thesis's
    values in brackets, passive first, each model marked with its run's doubt (⚠ major,
    † minor) and the reasons below the table."""
    from unsprung.study.columns import doubt_of
    from unsprung.study.report.summary import DISPLAY, DOUBT_KEY, LABELS, ours_table
    from unsprung.study.thesis import COLUMNS, ROW_CONTROLLER, ROWS, full_car_table

    by_law = {r["controller"]: r for r in rows}
    ours = ours_table(by_law)
    thesis = full_car_table(road, speed)
    head = f"{'model':12s}" + "".join(f"{LABELS[k]:>19s}" for k in COLUMNS)
    title = f"thesis Table {thesis[0]} in brackets" if thesis else "no thesis table"
    print(f"{road}, {speed:g} km/h ({title})")
    print(head)
    # passive first, by the name it has everywhere else (the thesis's tables call it Nominal
    # and list it last)
    notes = []
    for label in ("Nominal", *(r for r in ROWS if r != "Nominal")):
        if label not in ours:
            continue
        name = DISPLAY.get(label, label)
        doubt = doubt_of(by_law[ROW_CONTROLLER[label]])
        if doubt.reasons:
            notes.append(f"{doubt.mark} {name}: {doubt.describe()}")
        cells = []
        for j, v in enumerate(ours[label]):
            t = thesis[1][label][j] if thesis else None
            text = "—" if v is None else f"{v:.4g}"
            cells.append(f"{text + ('' if t is None else f' ({t:.4g})'):>19s}")
        print(f"{(name + ' ' + doubt.mark).strip():12s}" + "".join(cells))
    if notes:
        print(f"{DOUBT_KEY}:")
        print("\n".join(f"  {n}" for n in notes))
    for r in rows:
        if r["status"] != "ok":
            print(f"{r['controller']} failed: {r['error']}")


def run_scenario(
    road: str, speed_kmh: float, controllers: Sequence[str], vehicle: str, out: Path, rrd: bool
):
    """Run ``road`` at ``speed_kmh`` with ``controllers``; the comparison's result.

    Raises
    ------
    InputError
        Naming the first bad road, controller or vehicle, before any run.
    """
    from unsprung.study.compare import CompareSettings, run_compare

    settings = CompareSettings(
        roads=[road],
        speeds=[speed_kmh],
        controllers=list(controllers),
        vehicle=vehicle,
        out=Path(out),
        rrd=rrd,
    )
    return run_compare(settings)
