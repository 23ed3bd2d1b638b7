"""Road preview past the H2 bound: what the sweep of studies/preview.toml measured.

    unsprung sweep studies/preview.toml --out results/sweep_preview
    python scripts/preview_study.py results/sweep_preview [--write docs/study-preview.md]

Reads the sweep's table and pairs every run with the runs of its road, speed and seed (and
sensing): VDV_v over ``h2``'s, σ_Fz over passive's, the RMS force ``f_c_rms`` over UNS's
(the effort constraint's reference), the peak force ``e_c``; per scenario the mean over the
seeds with its 95 % interval. Writes, between the page's ``preview-study`` markers, the
goals (met on how many scenarios, and by how much where missed), VDV_v over h2 against the
preview length per source, the rival, and realistic sensing with a 10 ms actuator; the
figure docs/figures/preview_length.png; and the study's answer in one paragraph into
docs/beyond-the-thesis.md.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from unsprung.errors import InputError
from unsprung.fileio import write_marked_block
from unsprung.study.ensemble import Interval, interval
from unsprung.study.sweep.table import sweep_rows

FIGURE = Path("docs/figures/preview_length.png")
#: The page the study's one-paragraph answer goes to (between its preview-answer markers).
ANSWER_PAGE = Path("docs/beyond-the-thesis.md")
ROADS = ("gerotek_parallel_corrugations", "gerotek_angled_corrugations", "gerotek_potholes",
         "gerotek_fatigue")  # fmt: skip
SPEEDS = (10.0, 60.0)
SOURCES = ("wheelbase", "sensor", "ideal")
LENGTHS = (1.0, 2.0)
#: The sources run with realistic sensing and a 10 ms actuator (at 1 m).
REALISTIC_SOURCES = ("wheelbase", "sensor")
#: The goals: (label, source, length m, sensing, VDV_v over h2 at most, target scenarios).
GOALS = (
    ("wheelbase preview, ideal sensing: VDV_v ≤ 0.90 × h2, σ_Fz ≤ passive, RMS force ≤ UNS's",
     "wheelbase", 2.0, "ideal", 0.90, 7),
    ("sensor preview of 1 m, ideal sensing: VDV_v ≤ 0.75 × h2", "sensor", 1.0, "ideal", 0.75, 7),
)  # fmt: skip


def _scenario(row: dict) -> tuple[str, float]:
    return Path(str(row["road"])).stem, float(row["speed_kmh"])


def _label(row: dict) -> tuple:
    """(controller, source, preview_m, sensing) of a row; None where the law has none."""
    source = row.get("param.source")
    length = row.get("param.preview_m")
    if isinstance(length, float) and math.isnan(length):
        length = None
    return (row["controller"], source or None, length, row.get("sensing", "ideal"))


def _force_rms(row: dict) -> float:
    """The run's RMS control force averaged over the wheels (from its corners where the
    table has no mean)."""
    if row.get("f_c_rms") is not None:
        return row["f_c_rms"]
    return float(np.mean([row[f"f_c_rms_{c}"] for c in ("fl", "fr", "rl", "rr")]))


def paired(rows: list[dict]) -> dict[tuple, dict[tuple, dict[str, Interval]]]:
    """label → scenario → {"vdv_h2", "sigma_passive", "force_uns", "e_c", "doubt"}."""
    ok = [r for r in rows if r["status"] == "ok"]
    ref = {}
    for r in ok:
        if r["controller"] in ("passive", "uns", "h2"):
            ref[(r["controller"], r.get("sensing", "ideal"), *_scenario(r), r["seed"])] = r
    out: dict = {}
    for r in ok:
        sensing = r.get("sensing", "ideal")
        key = (*_scenario(r), r["seed"])
        h2, uns = ref.get(("h2", sensing, *key)), ref.get(("uns", sensing, *key))
        passive = ref.get(("passive", "ideal", *key))  # passive reads no sensor
        if h2 is None or uns is None or passive is None:
            continue
        cell = out.setdefault(_label(r), {}).setdefault(_scenario(r), {})
        cell.setdefault("vdv_h2", []).append(r["vdv_v"] / h2["vdv_v"])
        cell.setdefault("sigma_passive", []).append(r["sigma_fz"] / passive["sigma_fz"])
        cell.setdefault("force_uns", []).append(_force_rms(r) / _force_rms(uns))
        cell.setdefault("e_c", []).append(r["e_c"])
        # a major doubt of the run or of the h2 run it is measured against
        doubt = any(x.get("doubt") == "major" for x in (r, h2))
        cell.setdefault("major", []).append(float(doubt))
    return {
        label: {case: {k: interval(v) for k, v in cell.items()} for case, cell in cases.items()}
        for label, cases in out.items()
    }


def _ratio(x: float) -> str:
    """A ratio to two decimals, to three where two would read 1.00."""
    return f"{x:.3f}" if abs(x - 1.0) < 0.005 else f"{x:.2f}"


def _cases() -> list[tuple[str, float]]:
    return [(road, speed) for speed in SPEEDS for road in ROADS]


def _short(case: tuple[str, float]) -> str:
    road, speed = case
    return f"{road.removeprefix('gerotek_').replace('_', ' ')} {speed:g}"


def _meets(cell: dict, bound: float, constraints: bool) -> bool:
    """VDV_v at most ``bound`` × h2's (and, with ``constraints``, σ_Fz at most passive's
    and the RMS force at most UNS's), by the means over the seeds."""
    ok = cell["vdv_h2"].mean <= bound
    if constraints:
        ok = ok and cell["sigma_passive"].mean <= 1.0 and cell["force_uns"].mean <= 1.0
    return ok


def goals_table(data: dict) -> list[str]:
    lines = ["| goal | met on | … without a major doubt | target | where missed (VDV_v / h2; σ_Fz /"
             " passive; RMS force / UNS's; † a major doubt) |",
             "| --- | --- | --- | --- | --- |"]  # fmt: skip
    for text, source, length, sensing, bound, target in GOALS:
        cases = data.get(("h2-preview", source, length, sensing), {})
        met = sound = met_sound = 0
        missed = []
        constraints = "σ_Fz" in text
        for case in _cases():
            c = cases.get(case)
            if c is None:
                missed.append(f"{_short(case)}: not run")
                continue
            ok = _meets(c, bound, constraints)
            doubtful = c["major"].mean > 0
            met += ok
            sound += not doubtful
            met_sound += ok and not doubtful
            if not ok:
                extra = f"; {c['sigma_passive'].mean:.2f}; {c['force_uns'].mean:.2f}"
                missed.append(f"{_short(case)}{' †' if doubtful else ''}:"
                              f" {c['vdv_h2'].mean:.2f}{extra if constraints else ''}")  # fmt: skip
        verdict = "met" if met >= target else "missed"
        lines.append(f"| {text} | {met} of 8 | {met_sound} of {sound} | ≥ {target} ({verdict}) |"
                     f" {', '.join(missed) or '—'} |")  # fmt: skip
    # with realistic sensing and a 10 ms actuator: ahead of h2 (VDV_v below h2's)
    for source in REALISTIC_SOURCES:
        cases = data.get(("h2-preview", source, 1.0, "realistic"), {})
        # ahead: the whole 95 % interval over the seeds below h2's
        ahead = [case for case in _cases() if case in cases and cases[case]["vdv_h2"].high < 1.0]
        behind = [f"{_short(c)}: {_ratio(cases[c]['vdv_h2'].mean)}" for c in _cases()
                  if c in cases and c not in ahead]  # fmt: skip
        verdict = "met" if len(ahead) >= 6 else "missed"
        sound = [c for c in _cases() if c in cases and cases[c]["major"].mean == 0]
        ahead_sound = sum(c in ahead for c in sound)
        lines.append(
            f"| realistic sensing, 10 ms actuator, {source} preview of 1 m: VDV_v below h2's"
            f" (with the same sensing; the 95 % interval below 1) | {len(ahead)} of 8 |"
            f" {ahead_sound} of {len(sound)} |"
            f" ≥ 6 ({verdict}) | {', '.join(behind) or '—'} |"
        )
    return lines


def length_table(data: dict, sensing: str = "ideal") -> list[str]:
    """VDV_v over h2 per source and length, per scenario, with σ_Fz and force overall."""
    cases = _cases()
    head = "| source | preview | " + " | ".join(_short(c) for c in cases)
    lines = [head + " | σ_Fz / passive | RMS force / UNS's | seeds |",
             "|" + " --- |" * (len(cases) + 5)]  # fmt: skip
    for source in SOURCES:
        for length in LENGTHS:
            by_case = data.get(("h2-preview", source, length, sensing), {})
            cells = [_ratio(by_case[c]["vdv_h2"].mean) if c in by_case else "—" for c in cases]
            sig = [by_case[c]["sigma_passive"].mean for c in cases if c in by_case]
            force = [by_case[c]["force_uns"].mean for c in cases if c in by_case]
            span = lambda v: f"{min(v):.2f}–{max(v):.2f}" if v else "—"  # noqa: E731
            seeds = max((by_case[c]["vdv_h2"].n for c in cases if c in by_case), default=0)
            lines.append(f"| {source} | {length:g} m | " + " | ".join(cells)
                         + f" | {span(sig)} | {span(force)} | {seeds} |")  # fmt: skip
    return lines


def rival_table(data: dict) -> list[str]:
    lines = ["| law | source | VDV_v / h2 (range over scenarios) | lower than h2 on (95 % interval"
             " below 1) | σ_Fz /"
             " passive | RMS force / UNS's |", "| --- | --- | --- | --- | --- | --- |"]  # fmt: skip
    rows = [("h2", None, None)] + [("h2-preview", s, 1.0) for s in SOURCES]
    rows += [("sh-preview", s, None) for s in SOURCES]
    for law, source, length in rows:
        by_case = data.get((law, source, length, "ideal"), {})
        if not by_case:
            continue
        vdv = [by_case[c]["vdv_h2"].mean for c in _cases() if c in by_case]
        sig = [by_case[c]["sigma_passive"].mean for c in _cases() if c in by_case]
        force = [by_case[c]["force_uns"].mean for c in _cases() if c in by_case]
        name = law + (f" {length:g} m" if length else "")
        lower = sum(by_case[c]["vdv_h2"].high < 1.0 for c in _cases() if c in by_case)
        lines.append(f"| {name} | {source or '—'} | {min(vdv):.2f}–{max(vdv):.2f} |"
                     f" {lower} of {len(vdv)} | {min(sig):.2f}–{max(sig):.2f} |"
                     f" {min(force):.2f}–{max(force):.2f} |")  # fmt: skip
    return lines


def realistic_table(data: dict) -> list[str]:
    cases = _cases()
    lines = ["| law (realistic sensing, 10 ms actuator) | " + " | ".join(_short(c) for c in cases)
             + " |", "|" + " --- |" * (len(cases) + 1)]  # fmt: skip
    rows = [("h2-preview", s, 1.0) for s in REALISTIC_SOURCES]
    for law, source, length in rows:
        by_case = data.get((law, source, length, "realistic"), {})
        cells = [_ratio(by_case[c]["vdv_h2"].mean) if c in by_case else "—" for c in cases]
        name = f"{law} {source}" + (f" {length:g} m" if length else "")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def doubt_note(data: dict) -> list[str]:
    """The scenarios where some run of a reported law carries a major doubt."""
    flagged = {}
    for label, cases in data.items():
        for case, cell in cases.items():
            if cell["major"].mean > 0:
                flagged.setdefault(case, set()).add(label[0])
    if not flagged:
        return ["No run of the study carries a major doubt."]
    where = "; ".join(
        f"{_short(c)} ({', '.join(sorted(laws))})" for c, laws in sorted(flagged.items())
    )
    text = (
        "Scenarios where a run of a law, or the h2 run it is measured against, has a major"
        f" doubt (README, Metrics, Doubt; marked † above, counted apart): {where}."
    )
    return [text]


def figure(data: dict, path: Path) -> None:
    from unsprung.study.report.style import png_bytes, pyplot, text_pt

    plt = pyplot()
    width = 9.0
    fig, axes = plt.subplots(1, 2, figsize=(width, 3.6), sharey=True)
    size = text_pt(width)
    for ax, speed in zip(axes, SPEEDS, strict=True):
        for k, source in enumerate(SOURCES):
            means, lows, highs = [1.0], [1.0], [1.0]
            for length in LENGTHS:
                by_case = data.get(("h2-preview", source, length, "ideal"), {})
                v = [by_case[(r, speed)]["vdv_h2"].mean for r in ROADS if (r, speed) in by_case]
                means.append(float(np.exp(np.mean(np.log(v)))) if v else math.nan)
                lows.append(min(v) if v else math.nan)
                highs.append(max(v) if v else math.nan)
            x = [0.0, *LENGTHS]
            colour = f"C{k}"
            ax.plot(x, means, "o-", color=colour, label=source)
            ax.fill_between(x, lows, highs, color=colour, alpha=0.15, linewidth=0)
        ax.axhline(1.0, color="0.4", linewidth=0.8)
        ax.set_title(f"{speed:g} km/h", fontsize=size)
        ax.set_xlabel("preview length (m)", fontsize=size)
        ax.tick_params(labelsize=size)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("VDV_v / h2's", fontsize=size)
    axes[0].legend(fontsize=size, title="source", title_fontsize=size)
    fig.suptitle("h2-preview: VDV_v over h2 against preview length (geometric mean over the"
                 " roads, band: range)", fontsize=size)  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.png")
    tmp.write_bytes(png_bytes(fig, 110, tight_layout=True))
    tmp.replace(path)
    plt.close(fig)


def closed_form_table() -> list[str]:
    """What the quarter-car closed form says preview is worth: the RMS of Wv-weighted
    comfort over h2's (the square root of the power ratio) at the same road holding and
    effort, under white road velocity, for each speed and length — the front corner of the
    full car's equivalent quarter car and the Table 3.2 quarter car."""
    from unsprung.car.vehicle import build_car
    from unsprung.control.h2 import design_for_constraints, h2_indices
    from unsprung.linear.quarter_car import IWM

    _, info = build_car()
    cars = {"Table 3.2 quarter car": IWM, "full car, front corner": info.quarter_cars()[0],
            "full car, rear corner": info.quarter_cars()[2]}  # fmt: skip
    lines = ["| quarter car | " + " | ".join(f"{v:g} km/h, {length:g} m" for v in SPEEDS
                                         for length in LENGTHS) + " |",
             "|" + " --- |" * (1 + len(SPEEDS) * len(LENGTHS))]  # fmt: skip
    for name, qc in cars.items():
        base = h2_indices(qc, design_for_constraints(qc, "wv", 1.0, 1.0, 1.0, 1e-7))["comfort"]
        cells = []
        for v in SPEEDS:
            for length in LENGTHS:
                tau = round(length / (v / 3.6) / 1e-3) * 1e-3  # the chain's whole periods
                d = design_for_constraints(qc, "wv", 1.0, 1.0, 1.0, 1e-7, tau)
                cells.append(f"{math.sqrt(h2_indices(qc, d, tau)['comfort'] / base):.2f}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    # what holds it back: the effort constraint (the front corner, 60 km/h, 2 m)
    qc, tau = cars["full car, front corner"], 0.12
    lines += ["", "The same on the full car's front corner at 60 km/h with 2 m of preview, with"
              " more RMS force allowed than UNS's:", "",
              "| RMS force / UNS's | h2's comfort / passive's (power) | with preview | RMS ratio |",
              "| --- | --- | --- | --- |"]  # fmt: skip
    for ratio in (1.0, 2.0, 4.0):
        h2 = h2_indices(qc, design_for_constraints(qc, "wv", 1.0, 1.0, ratio, 1e-7))["comfort"]
        d = design_for_constraints(qc, "wv", 1.0, 1.0, ratio, 1e-7, tau)
        with_preview = h2_indices(qc, d, tau)["comfort"]
        lines.append(f"| {ratio:g} | {h2:.3f} | {with_preview:.3f} |"
                     f" {math.sqrt(with_preview / h2):.2f} |")  # fmt: skip
    return lines


def provenance(sweep: Path) -> str:
    """Where and when the sweep ran: the machine's CPUs, MuJoCo's version, the table's date."""
    import datetime
    import os

    from unsprung.study.provenance import versions

    made = datetime.date.fromtimestamp((sweep / "runs.parquet").stat().st_mtime).isoformat()
    return (f"Measured on {os.cpu_count()} cores, MuJoCo {versions()['mujoco']}, {made}:"
            f" `unsprung sweep studies/preview.toml --out {sweep}`.")  # fmt: skip


def page_text(rows: list[dict], data: dict, made: str = "") -> str:
    """The page's tables from the sweep's ``rows`` and their pairing ``data``
    (:func:`paired`)."""
    seeds = sorted({r["seed"] for r in rows})
    lines = [
        f"{made} {len(rows)} runs, {len(seeds)} road seeds; ratios are means over the seeds"
        " of the paired per-seed ratios.",
        "",
        "### Goals",
        "",
        *goals_table(data),
        "",
        "### What the closed form expects",
        "",
        "The weighted comfort's RMS with the optimal preview over h2's, at the same road"
        " holding and RMS force, on a road of white velocity (`unsprung.control.preview`):",
        "",
        *closed_form_table(),
        "",
        "### VDV_v over h2 against preview length (ideal sensing)",
        "",
        f"![VDV_v over h2 against preview length](figures/{FIGURE.name})",
        "",
        *length_table(data),
        "",
        "### The rival (ideal sensing)",
        "",
        *rival_table(data),
        "",
        "### Realistic sensing and a 10 ms actuator (VDV_v over h2 with the same sensing)",
        "",
        *realistic_table(data),
        "",
        *doubt_note(data),
    ]
    return "\n".join(lines)


def _summary(data: dict, label: tuple) -> str:
    """``a–b × h2's (geometric mean g), lower on k of n`` of a label's VDV_v over h2."""
    cells = list(data.get(label, {}).values())
    v = [c["vdv_h2"].mean for c in cells]
    if not v:
        return "not run"
    mean = float(np.exp(np.mean(np.log(v))))
    lower = sum(c["vdv_h2"].high < 1.0 for c in cells)  # the whole 95 % interval
    return (f"{_ratio(min(v))}–{_ratio(max(v))} × h2's (geometric mean {mean:.2f}), lower"
            f" (the 95 % interval) on {lower} of {len(v)} scenarios")  # fmt: skip


def answer_text(data: dict) -> str:
    """The study in one paragraph, for docs/beyond-the-thesis.md."""
    met = []
    for text, source, length, sensing, bound, target in GOALS:
        cases = data.get(("h2-preview", source, length, sensing), {})
        n = sum(_meets(c, bound, "σ_Fz" in text) for c in cases.values())
        met.append(f"{text}: {n} of 8 (target {target})")
    return (
        "**The answer** (docs/study-preview.md, from `studies/preview.toml`). Past the H2 bound"
        " the road ahead is worth this much VDV_v, at h2's road holding and effort. From the"
        " car's own front wheels, 2 m of wheelbase preview gives "
        + _summary(data, ("h2-preview", "wheelbase", 2.0, "ideal"))
        + ". A 1 m look-ahead sensor gives "
        + _summary(data, ("h2-preview", "sensor", 1.0, "ideal"))
        + ". The true road 1 m ahead gives "
        + _summary(data, ("h2-preview", "ideal", 1.0, "ideal"))
        + ". With realistic sensing and a 10 ms actuator, wheelbase preview of 1 m gives "
        + _summary(data, ("h2-preview", "wheelbase", 1.0, "realistic"))
        + " under the same sensing. The simple rival sh-preview on the true road gives "
        + _summary(data, ("sh-preview", "ideal", None, "ideal"))
        + ". Goals met: "
        + "; ".join(met)
        + "."
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", type=Path, help="the sweep's output directory (runs.parquet)")
    ap.add_argument("--write", type=Path, metavar="PAGE", help="put the tables into PAGE")
    args = ap.parse_args(argv)
    try:
        rows = sweep_rows(args.sweep)
    except InputError as exc:
        raise SystemExit(f"preview_study: error: {exc}") from None
    data = paired(rows)
    text = page_text(rows, data, provenance(args.sweep))
    print(text)
    answer = answer_text(data)
    print("\n" + answer)
    if args.write:
        figure(data, FIGURE)
        write_marked_block(args.write, "preview-study", text)
        write_marked_block(ANSWER_PAGE, "preview-answer", answer)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
