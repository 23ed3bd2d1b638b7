"""The comparison's report: ``summary.md`` beside the thesis's Tables 6.1–6.8, and the figures.

Agreement is counted on the thesis's *findings*: for each table, KPI (a_peak, VDV_v, VDV_ms,
σ_Fz) and controller (FRS, STFT, SH, UNS), whether the controller is better (lower) or
worse than the nominal passive car. With one road realisation a finding is reproduced when
our run says the same; with a seed ensemble (``compare --seeds N``) it is reproduced,
contradicted or undecided by the 95 % interval of the paired ratio to passive
(:mod:`unsprung.study.ensemble`), and the tables show the means over seeds.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from unsprung.fileio import write_bytes
from unsprung.study.ensemble import (
    REPRODUCED,
    UNDECIDED,
    Interval,
    paired_ratios,
    seed_means,
    verdict,
)
from unsprung.study.thesis import COLUMNS, ROW_CONTROLLER, ROWS, full_car_table
from unsprung.tables import markdown_table

FINDING_KEYS = ("a_peak", "vdv_v", "vdv_ms", "sigma_fz")
LABELS = {
    "a_peak": "a_peak m/s²",
    "vdv_v": "VDV_v",
    "vdv_ms": "VDV_ms",
    "sigma_fz": "σ_Fz",
    "e_c": "e_c N",
}


def _groups(rows: list[dict]) -> dict[tuple[str, float], dict[str, dict]]:
    out: dict[tuple[str, float], dict[str, dict]] = {}
    for r in rows:
        out.setdefault((r["road"], r["speed_kmh"]), {})[r["controller"]] = r
    return out


def _ok(row: dict | None) -> bool:
    return row is not None and row["status"] == "ok"


def ours_table(group: dict[str, dict]) -> dict[str, tuple]:
    """Our values in the thesis's row layout (None where a run is missing or failed)."""
    out = {}
    for label in ROWS:
        row = group.get(ROW_CONTROLLER[label])
        if not _ok(row):
            continue
        values = [row[k] for k in COLUMNS]
        if label == "Nominal":
            values[-1] = None  # no control force: the thesis prints N/A
        out[label] = tuple(values)
    return out


def findings(
    ours: dict[str, tuple], theirs: dict[str, tuple], ratios: dict | None = None
) -> list[dict]:
    """The thesis's better/worse-than-nominal findings and our verdict on each.

    ``ratios`` maps a controller name to ``{kpi: Interval}`` of its paired ratios to passive
    over seeds; without it each ratio is the single run's.
    """
    out = []
    if "Nominal" not in ours:
        return out
    for label in ("FRS", "STFT", "SH", "UNS"):
        if label not in ours:
            continue
        for key in FINDING_KEYS:
            j = COLUMNS.index(key)
            thesis_better = theirs[label][j] < theirs["Nominal"][j]
            single = ours[label][j] / ours["Nominal"][j]
            ratio = (ratios or {}).get(ROW_CONTROLLER[label], {}).get(key)
            ratio = ratio or Interval(single, single, single, 1)
            found = verdict(thesis_better, ratio)
            out.append(
                {
                    "controller": label,
                    "kpi": key,
                    "thesis_better": thesis_better,
                    "ours_better": ratio.mean < 1.0,
                    "verdict": found,
                    "agree": found == REPRODUCED,
                    "thesis_ratio": theirs[label][j] / theirs["Nominal"][j],
                    "ours_ratio": ratio.mean,
                    "interval": ratio,
                }
            )
    return out


def _normalised(table: dict[str, tuple]) -> dict[str, tuple]:
    nom = table.get("Nominal")
    if nom is None:
        return {}
    return {k: tuple(v[j] / nom[j] for j in range(4)) for k, v in table.items()}


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    return f"{v:.4g}"


def _section(
    road: str, speed: float, group: dict[str, dict], ratios: dict | None = None
) -> tuple[list[str], list[dict]]:
    n_seeds = max((r.get("n_seeds", 1) for r in group.values()), default=1)
    head = f"## {road}, {speed:g} km/h" + (f" ({n_seeds} seeds)" if n_seeds > 1 else "")
    lines = [head, ""]
    failed = [r for r in group.values() if not _ok(r)]
    for r in failed:
        lines.append(f"- **{r['controller']} failed**: {r['error']}")
    ours = ours_table(group)
    thesis = full_car_table(road, speed)
    extra_rows = [c for c in group if c not in ROW_CONTROLLER.values() and _ok(group[c])]
    rows = []
    for label in ROWS:
        if label in ours:
            rows.append([label, *map(_fmt, ours[label])])
        if thesis:
            rows.append([f"*{label} (thesis)*", *map(_fmt, thesis[1][label])])
    for c in extra_rows:
        rows.append([c, *(_fmt(group[c][k]) for k in COLUMNS)])
    title = f"thesis Table {thesis[0]}" if thesis else "no thesis table for this road and speed"
    lines += [
        f"Absolute values{' (means over seeds)' if n_seeds > 1 else ''} ({title}):",
        "",
        markdown_table(["model", *(LABELS[k] for k in COLUMNS)], rows),
        "",
    ]
    norm_rows = []
    thesis_norm = _normalised(thesis[1]) if thesis else {}
    for label, values in _normalised(ours).items():
        spread = (ratios or {}).get(ROW_CONTROLLER[label], {}) if n_seeds > 1 else {}
        cells = [
            _fmt_interval(spread[k]) if k in spread and label != "Nominal" else _fmt(v)
            for k, v in zip(FINDING_KEYS, values, strict=True)
        ]
        norm_rows.append([label, *cells])
        if label in thesis_norm:
            norm_rows.append([f"*{label} (thesis)*", *map(_fmt, thesis_norm[label])])
    if norm_rows:
        how = " (mean of the paired ratios and its 95 % interval over seeds)" if n_seeds > 1 else ""
        lines += [
            f"Normalised to the passive car{how}:",
            "",
            markdown_table(["model", *(LABELS[k] for k in FINDING_KEYS)], norm_rows),
            "",
        ]
    found = findings(ours, thesis[1], ratios) if thesis else []
    if found:
        lines.append(f"Thesis findings (better/worse than nominal): {_counts(found)}.")
        for kind in ("contradicted", UNDECIDED):
            these = [_finding_text(f) for f in found if f["verdict"] == kind]
            if these:
                name = (
                    "Not reproduced"
                    if kind == "contradicted" and n_seeds == 1
                    else kind.capitalize()
                )
                lines.append(f"{name}: " + "; ".join(these) + ".")
        lines.append("")
    lines += _physical_checks(group)
    for f in found:
        f.update(road=road, speed_kmh=speed)
    return lines, found


def _finding_text(f: dict) -> str:
    side = "better" if f["thesis_better"] else "worse"
    ratio = _fmt_interval(f["interval"])
    return f"{f['controller']} {LABELS[f['kpi']]} ({side} in the thesis, {ratio} of nominal here)"


def _fmt_interval(iv: Interval) -> str:
    if iv.n <= 1:
        return f"{iv.mean:.3f}"
    return f"{iv.mean:.3f} [{iv.low:.3f}, {iv.high:.3f}]"


def _counts(found: list[dict]) -> str:
    """ "**R of T** reproduced", and, if any, how many contradicted and undecided."""
    n = {k: sum(f["verdict"] == k for f in found) for k in (REPRODUCED, "contradicted", UNDECIDED)}
    text = f"reproduced **{n[REPRODUCED]} of {len(found)}**"
    if n[UNDECIDED] or any(f["interval"].n > 1 for f in found):
        text += f", contradicted {n['contradicted']}, undecided {n[UNDECIDED]}"
    return text


def _physical_checks(group: dict[str, dict]) -> list[str]:
    """Per run: each wheel's share of the time in the air, stop hits, overtravel, saturation."""
    rows = []
    for c, r in group.items():
        if not _ok(r):
            continue
        liftoff = [f"{100 * r[f'liftoff_{w}']:.1f}" for w in ("fl", "fr", "rl", "rr")]
        rows.append(
            [c, *liftoff, str(r["stop_hits"]), f"{1e3 * r['overtravel_max_m']:.1f}",
             f"{100 * r['saturation']:.1f}"]
        )  # fmt: skip
    if not rows:
        return []
    headers = ["model", *(f"lift-off {w} (%)" for w in ("fl", "fr", "rl", "rr"))]
    headers += ["stop hits", "overtravel (mm)", "saturation (%)"]
    return [
        "Wheels in the air (share of the scored time), suspension stops, actuator limit:",
        "",
        markdown_table(headers, rows),
        "",
    ]


DISCUSSION = """## Where and why we differ

- **Vehicle.** The thesis drove IPG CarMaker's multibody car; ours is Table 2.2's masses,
  springs and dampers on vertical slide joints (no kinematics, anti-dive or compliance), with
  our stated assumptions for unsprung mass (70 kg per corner), tyre damping and inertias. With
  Table 2.2's heavy passive dampers (2500/3000 N·s/m) each corner's SH and UNS responses cross
  only once (about 1.6 Hz front, 2.2 Hz rear), so our mixed controllers switch between SH below
  that and UNS above it; the thesis quotes the quarter car's three crossovers.
- **FRS.** The thesis's full-car FRS is worse than passive in VDV_v on every road (by 3–18 %);
  ours is better on every road. Neither the quarter car's three crossovers (`frs-qc`) nor
  eq. 4.16 read exactly as printed (`frs-printed`: SH above f1, UNS below, since its second
  clause is empty) makes it worse than passive here: measured VDV_v ratios 0.77–0.89 and
  0.90–0.99 of passive over the eight cases, so the thesis's FRS result is not explained by
  its band logic. Some behaviour of its Simulink/CarMaker FRS that the text does not describe
  (sensor noise, filtering, a different switching implementation) would be needed.
- **Tyre.** MF-Swift has a contact patch and an enveloping (effective road) model and belt
  dynamics; ours is a point-like rigid wheel of radius 0.31 m on a 300 kN/m vertical spring
  with Coulomb friction. Short features (25 mm corrugations every 0.75 m, pothole edges) reach
  our hubs almost unfiltered, which shows first in σ_Fz and a_peak.
- **Roads.** Gerotek's measured profiles are not public. Ours have Table 2.3's roughness
  statistics (fitted over 0.1–10 cycles/m, generated over 0.1–20) and features whose sizes we
  chose (see `roads/*.toml`), so they are statistically like the test roads, not the same
  roads. With n = 2.9 the fatigue road's A puts far more power into the 0.1–1 cycles/m band
  than the thesis's responses suggest (its 60 km/h a_peak and σ_Fz are several times the
  thesis's); if Table 2.3's A were per rad/m rather than cycles/m the road would be 5×
  smoother in amplitude.
- **Control.** Our controllers run at 1 kHz with ideal sensing (accelerations one step old) and
  the STFT on 100 Hz samples; the thesis's Simulink ran continuous laws.
"""


def render_summary(rows: list[dict], settings, extra: dict) -> str:
    """The markdown report of a comparison (rows of every seed; tables of their means)."""
    from unsprung.study.columns import CORNER_KEYS, KPI_KEYS, RUN_KEYS

    ratios = paired_ratios(rows, FINDING_KEYS)
    means = seed_means(rows, (*KPI_KEYS, *CORNER_KEYS, *RUN_KEYS))
    groups = _groups(means)
    sections, found = [], []
    for (road, speed), group in groups.items():
        per = {c: ratios.get((road, speed, c), {}) for c in group}
        lines, f = _section(road, speed, group, per)
        sections += lines
        found += f
    wall = extra.get("wall_time_s", float("nan"))
    steps = extra.get("sim_steps", 0)
    seeds = max((r.get("n_seeds", 1) for r in means), default=1)
    head = [
        "# Full-car comparison",
        "",
        f"Roads: {', '.join(dict.fromkeys(r['road'] for r in rows))};"
        f" speeds {', '.join(f'{s:g}' for s in settings.speeds)} km/h;"
        f" controllers {', '.join(dict.fromkeys(r['controller'] for r in rows))};"
        f" vehicle {settings.vehicle}"
        + (
            f"; calibration {settings.calibration} (docs/study-thesis-gap.md: chosen from passive"
            " runs only, so the controllers' findings below are predictions)."
            if getattr(settings, "calibration", None)
            else "."
        ),
        f"{len(rows)} runs ({sum(r['status'] != 'ok' for r in rows)} failed),"
        f" {steps} simulation steps in {wall:.1f} s ({steps / wall if wall else 0:.0f} steps/s).",
        "",
        f"Thesis findings: {_counts(found)} (each controller's better/worse than nominal,"
        " per KPI a_peak, VDV_v, VDV_ms, σ_Fz, over the tables below"
        + (
            f"; over {seeds} road seeds, paired: reproduced or contradicted when the 95 %"
            " interval of the ratio to passive excludes 1, undecided when it includes 1)."
            if seeds > 1
            else ")."
        ),
        "",
    ]
    if found:
        worst = sorted(found, key=lambda f: -abs(math.log(f["ours_ratio"] / f["thesis_ratio"])))[:3]
        head += [
            "The three findings furthest from the thesis (ratio to nominal, ours vs thesis):",
            "",
        ]
        for f in worst:
            head.append(
                f"- {f['road']} {f['speed_kmh']:g} km/h, {f['controller']} {LABELS[f['kpi']]}:"
                f" {f['ours_ratio']:.3f} here, {f['thesis_ratio']:.3f} in the thesis"
            )
        head.append("")
    return "\n".join(head + sections + [DISCUSSION])


def figure_png(road: str, speed: float, group: dict[str, dict]) -> bytes | None:
    """Normalised bar chart of one road and speed, like thesis Figs. 6.1–6.8."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    passive = group.get("passive")
    if not _ok(passive):
        return None
    controllers = [c for c in group if c != "passive" and _ok(group[c])]
    if not controllers:  # nothing to show relative to passive
        return None
    thesis = full_car_table(road, speed)
    to_row = {v: k for k, v in ROW_CONTROLLER.items()}
    fig, ax = plt.subplots(figsize=(8, 4.2))
    width = 0.8 / max(1, len(controllers))
    x = np.arange(len(FINDING_KEYS))
    for i, c in enumerate(controllers):
        vals = [group[c][k] / passive[k] for k in FINDING_KEYS]
        pos = x - 0.4 + width * (i + 0.5)
        ax.bar(pos, vals, width, label=c.upper(), color=f"C{i}")
        label = to_row.get(c)
        if thesis and label:
            t = thesis[1]
            ref = [
                t[label][COLUMNS.index(k)] / t["Nominal"][COLUMNS.index(k)] for k in FINDING_KEYS
            ]
            first = not any(ln.get_label() == "thesis" for ln in ax.lines)
            ax.plot(pos, ref, "k_", markersize=14, mew=2, label="thesis" if first else None)
    ax.axhline(1.0, color="0.3", ls="--", lw=0.8)
    ax.set_xticks(x, [LABELS[k] for k in FINDING_KEYS])
    ax.set_ylabel("relative to passive")
    ax.set_title(
        f"{road}, {speed:g} km/h" + (f" (thesis Fig./Table {thesis[0]})" if thesis else "")
    )
    ax.legend(fontsize=8, ncol=3)
    ax.grid(axis="y", alpha=0.3)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def write_figures(rows: list[dict], out: Path, only: set | None = None) -> None:
    """Write ``fig_<road>_<speed>.png`` for every road and speed with a passive run.

    ``only`` limits it to those ``(road, speed)`` pairs (the ones whose runs just came in).
    """
    for (road, speed), group in _groups(rows).items():
        if only is not None and (road, speed) not in only:
            continue
        png = figure_png(road, speed, group)
        if png is not None:
            write_bytes(out / f"fig_{road}_{speed:g}.png", png)
