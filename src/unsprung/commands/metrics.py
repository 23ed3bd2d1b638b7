"""``unsprung metrics FILE.csv``: score a vertical-acceleration record (thesis §2.8)."""

from __future__ import annotations

import argparse
import json

from unsprung.metrics.kpi import COMFORT_UNITS, ride_comfort
from unsprung.metrics.records import read_record
from unsprung.metrics.weighting import FAMILIES
from unsprung.tables import format_table


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "metrics",
        help="score a vertical-acceleration record (VDV, MSDV, peak)",
        description="Score a CSV record of vertical acceleration (m/s², gravity removed) with the "
        "thesis's ride metrics: a_peak, VDV of the comfort- and motion-sickness-weighted signal, "
        "ISO MSDV and the weighted RMS.",
    )
    p.add_argument("file", metavar="FILE.csv", help="CSV with a header row and a time column (s)")
    p.add_argument(
        "--time-column",
        default=None,
        help="name of the time column (default: t, or t_s as unsprung run --trace writes it)",
    )
    p.add_argument(
        "--scored",
        action="store_true",
        help="score the rows whose 'scored' column is 1, a trace's scored section, as run"
        " scores it (the weightings run in over the rows before)",
    )
    p.add_argument(
        "--column", default=None, help="acceleration column (default: first non-time column)"
    )
    p.add_argument(
        "--weighting",
        choices=sorted(FAMILIES),
        default="zuo-nayfeh",
        help="zuo-nayfeh: Wv and Wms (thesis); iso: exact Wk and Wf (default: zuo-nayfeh)",
    )
    p.add_argument(
        "--axes",
        nargs="+",
        metavar="AXIS=COLUMN",
        help="score a seat by ISO 2631-1 in several axes instead: x, y, z (m/s²), roll, pitch,"
        " yaw (rad/s²), each from its column, e.g. --axes x=ax y=ay z=az; per axis aw, VDV,"
        " MTVV and crest factor, the point vibration total value and the method that applies;"
        " with z the vertical absorbed power, with x, y or z at ≥ 160 Hz ISO 2631-5's shock"
        " dose",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _axes(spec: list[str]) -> dict[str, str]:
    """``AXIS=COLUMN`` pairs → axis → column (before any file is read)."""
    from unsprung.errors import InputError
    from unsprung.metrics.iso2631 import AXES

    out: dict[str, str] = {}
    for item in spec:
        axis, sep, column = item.partition("=")
        if not sep or not column:
            raise InputError(f"--axes: {item!r} is not AXIS=COLUMN")
        if axis not in AXES:
            raise InputError(f"--axes: unknown axis {axis!r} (known: {', '.join(AXES)})")
        if axis in out:
            raise InputError(f"--axes: axis {axis!r} given twice")
        out[axis] = column
    return out


def run_seat(args: argparse.Namespace) -> int:
    """``--axes``: the multi-axis ISO 2631-1 report of a measured record."""
    from unsprung.metrics.iso2631 import AXES, seat_vibration
    from unsprung.metrics.records import read_records

    axes = _axes(args.axes)
    records = read_records(args.file, list(axes.values()), args.time_column, args.scored)
    first = next(iter(records.values()))
    signals = {a: records[c].values for a, c in axes.items()}
    seat = seat_vibration(signals, first.fs_hz, scored=first.scored)
    extra = _shock_values(signals, first.fs_hz, first.scored)
    if args.json:
        print(json.dumps({**seat.as_dict(), **extra, "duration_s": first.duration_s,
                          "fs_hz": float(f"{first.fs_hz:.9g}")}))  # fmt: skip
        return 0
    rows = []
    for a, v in seat.axes.items():
        unit = AXES[a].unit
        rows.append((a, axes[a], AXES[a].weighting.name, v.aw, v.vdv, v.mtvv, v.crest_factor,
                     unit))  # fmt: skip
    print(f"{first.path}  ISO 2631-1, seated, {first.duration_s:.1f} s at {first.fs_hz:.0f} Hz")
    print(format_table(["axis", "column", "weighting", "aw", "VDV", "MTVV", "crest", "unit"], rows))
    print(f"point vibration total value (comfort k): {seat.total_aw:.4g} m/s²;"
          f" total VDV {seat.total_vdv:.4g} m/s^1.75")  # fmt: skip
    if seat.health_aw is not None:
        print(f"health (largest k·aw of x, y, z; k 1.4, 1.4, 1): {seat.health_aw:.4g} m/s²")
    print(f"method: {seat.method}")
    if "absorbed_power_w" in extra:
        print(f"vertical absorbed power (Lee & Pradko): {extra['absorbed_power_w']:.4g} W")
    if "sed_8h_mpa" in extra:
        dose = ", ".join(f"D_{a} {extra[f'shock_d{a}']:.4g}" for a in "xyz"
                         if f"shock_d{a}" in extra)  # fmt: skip
        print(f"ISO 2631-5: {dose} m/s²; S_ed for 8 h a day of this record"
              f" {extra['sed_8h_mpa']:.3g} MPa: {extra['sed_band']}")  # fmt: skip
    elif "iso2631_5" in extra:
        print(f"ISO 2631-5: {extra['iso2631_5']}")
    return 0


def _shock_values(signals: dict, fs_hz: float, scored: slice) -> dict:
    """The vertical absorbed power (with a z axis; its filter run in before ``scored``) and
    ISO 2631-5 (with any of x, y, z; of the scored rows alone, its day that record repeated)."""
    from unsprung.metrics.absorbed_power import absorbed_power_vertical
    from unsprung.metrics.iso2631_5 import MODEL_RATE_HZ, gravity_left_in, shock_dose

    out: dict = {}
    if "z" in signals:
        out["absorbed_power_w"] = absorbed_power_vertical(signals["z"], fs_hz, scored=scored)
    translations = {a: v[scored] for a, v in signals.items() if a in ("x", "y", "z")}
    if "z" in translations and gravity_left_in(translations["z"]):
        out["iso2631_5"] = "not evaluated: the z column's mean says gravity is in it"
    elif translations and fs_hz < MODEL_RATE_HZ:
        out["iso2631_5"] = f"not evaluated: {fs_hz:.0f} Hz is below its model's 160 Hz"
    elif translations:
        shocks = shock_dose(translations, fs_hz)
        out.update({f"shock_d{a}": d for a, d in shocks.dose.items()})
        out.update(sed_8h_mpa=shocks.s_ed, sed_band=shocks.band)
    return out


def run(args: argparse.Namespace) -> int:
    if args.axes:
        return run_seat(args)
    record = read_record(
        args.file, time_column=args.time_column, column=args.column, scored=args.scored
    )
    result = ride_comfort(record.values, record.fs_hz, args.weighting, scored=record.scored)
    # the sample rate as estimated from time stamps, to 9 digits (1000.0000000001102 is noise)
    fs_hz = float(f"{record.fs_hz:.9g}")
    result.update(duration_s=record.duration_s, fs_hz=fs_hz, weighting=args.weighting)
    if args.json:
        print(json.dumps(result))
        return 0
    units = {**COMFORT_UNITS, "duration_s": "s", "fs_hz": "Hz", "weighting": ""}
    comfort, sick = FAMILIES[args.weighting]
    notes = {
        "a_peak": "max |a|, unweighted",
        "vdv_v": f"(∫ a_w^4 dt)^1/4, {comfort.name}",
        "vdv_ms": f"(∫ a_w^4 dt)^1/4, {sick.name}",
        "msdv": f"(∫ a_w^2 dt)^1/2, {sick.name} (ISO)",
        "aw_v": f"RMS, {comfort.name}",
    }
    rows = [(k, v, units[k], notes.get(k, "")) for k, v in result.items()]
    print(f"{record.path}  column {record.column!r}")
    print(format_table(["metric", "value", "unit", "definition"], rows))
    return 0
