"""Turn a study's sweep table into its page under docs/ and its figures.

    python scripts/study_pages.py thesis-gap   [--table results/sweep_thesis_gap/runs.parquet]
    python scripts/study_pages.py gain-tradeoff
    python scripts/study_pages.py iwm-penalty

Each reads the table ``unsprung sweep studies/<name>.toml`` wrote and writes
``docs/study-<name>.md`` and ``docs/figures/study-<name>*.png``. (The calibration
``unsprung compare --calibration thesis`` applies is the joint fit of
``scripts/calibration_study.py``, not these one-at-a-time rows.)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from unsprung.fileio import write_bytes, write_text
from unsprung.study.ensemble import interval, paired_ratios
from unsprung.study.report.style import png_bytes, pyplot
from unsprung.study.thesis import COLUMNS, full_car_table
from unsprung.tables import markdown_table

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FIGURES = DOCS / "figures"
KPIS = ("a_peak", "vdv_v", "vdv_ms", "sigma_fz")
LABEL = {"a_peak": "a_peak", "vdv_v": "VDV_v", "vdv_ms": "VDV_ms", "sigma_fz": "σ_Fz"}
SHORT = {
    "gerotek_parallel_corrugations": "parallel",
    "gerotek_angled_corrugations": "angled",
    "gerotek_potholes": "potholes",
    "gerotek_fatigue": "fatigue",
}


def load(table: Path) -> list[dict]:
    import pyarrow.parquet as pq

    if not table.exists():
        sys.exit(f"error: {table}: no such table; run `unsprung sweep` on the study's spec first")
    rows = pq.read_table(table).to_pylist()
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        print(f"{table}: {len(bad)} failed runs left out", file=sys.stderr)
    return rows


def _png(fig) -> bytes:
    return png_bytes(fig, 150, bbox_inches="tight")


def _scenario(r: dict) -> tuple[str, int]:
    return r["road"], int(round(r["speed_kmh"]))


def _scenario_name(key) -> str:
    return f"{SHORT.get(key[0], key[0])} {key[1]}"


# ----------------------------------------------------------------------------- thesis gap

#: The unknowns of the thesis-gap spec: column, our default, how a level is written.
UNKNOWNS = {
    "psd_convention": ("PSD convention", "one-sided-cpm"),
    "road.surface.roughness.band_cpm": ("band lower edge (cycles/m)", None),
    "road.surface.features.*.spacing_m": ("corrugation spacing (m)", None),
    "road.surface.features.*.length_m": ("pothole length (m)", None),
    "road.surface.features.*.edge_m": ("pothole edge (m)", None),
    "m_u": ("unsprung mass (kg)", None),
    "tyre": ("tyre model", "enveloping"),
    "c_t": ("tyre damping (N·s/m)", None),
}
DEFAULT_LEVEL = {
    "psd_convention": "one-sided-cpm",
    "road.surface.roughness.band_cpm": "0.1",
    "road.surface.features.*.spacing_m": "0.75",
    "road.surface.features.*.length_m": "0.8",
    "road.surface.features.*.edge_m": "0.15",
    "m_u": "70",
    "tyre": "enveloping",
    "c_t": "100",
}


def _level(key: str, value) -> str | None:
    """A row's level of an unknown as text; None where the row keeps our default."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    if key == "road.surface.roughness.band_cpm":
        value = json.loads(value) if isinstance(value, str) else value
        return f"{value[0]:g}"
    text = f"{value:g}" if isinstance(value, int | float) else str(value)
    return None if text == DEFAULT_LEVEL[key] else text


def _setting(r: dict) -> tuple[str, str] | None:
    """``(unknown, level)`` of a one-at-a-time row; None for the baseline."""
    changed = [(k, _level(k, r.get(k))) for k in UNKNOWNS]
    changed = [(k, v) for k, v in changed if v is not None]
    return changed[0] if changed else None


def _order(item) -> tuple:
    """Unknowns in spec order, numeric levels by value."""
    (key, level), _ = item
    try:
        return (list(UNKNOWNS).index(key), float(level), "")
    except ValueError:
        return (list(UNKNOWNS).index(key), 0.0, level)


def _gap_cells(rows: list[dict]) -> dict:
    """{setting: {scenario: {kpi: mean over seeds of ours / thesis nominal}}}."""
    acc: dict = {}
    for r in rows:
        if r["status"] != "ok":
            continue
        scen = _scenario(r)
        thesis = full_car_table(*scen)
        nominal = thesis[1]["Nominal"]
        cell = acc.setdefault(_setting(r), {}).setdefault(scen, {k: [] for k in KPIS})
        for k in KPIS:
            cell[k].append(r[k] / nominal[COLUMNS.index(k)])
    return {
        s: {scen: {k: float(np.mean(v)) for k, v in c.items()} for scen, c in d.items()}
        for s, d in acc.items()
    }


def _cases(key: str, level: str, cells: dict, rows: list[dict]) -> str:
    """How many scenarios the setting ran, and why the others that should have did not."""
    failed = {
        _scenario_name(_scenario(r))
        for r in rows
        if r["status"] != "ok" and _setting(r) == (key, level) and _scenario(r) not in cells
    }
    note = f" ({', '.join(sorted(failed))}: could not run)" if failed else ""
    return f"{len(cells)}{note}"


def _error(cells: dict, baseline: dict) -> float:
    """Mean |ln(ours/thesis)| over every scenario and KPI, where the setting changes
    nothing (a corrugation spacing on the fatigue road) the baseline's value."""
    logs = []
    for scen, base in baseline.items():
        cell = cells.get(scen, base)
        logs += [abs(math.log(cell[k])) for k in KPIS]
    return float(np.mean(logs))


def _kpi_means(cells: dict, baseline: dict) -> dict:
    """Geometric mean over the 8 scenarios of each KPI's ratio (baseline where unchanged)."""
    out = {}
    for k in KPIS:
        logs = [math.log(cells.get(s, b)[k]) for s, b in baseline.items()]
        out[k] = math.exp(float(np.mean(logs)))
    return out


def _moves(cells: dict, baseline: dict) -> list[str]:
    """Per unknown, the largest change of each KPI (geometric mean over the 8 scenarios)."""
    base = _kpi_means(baseline, baseline)
    out = []
    for key, (name, _) in UNKNOWNS.items():
        levels = {lv: c for (k, lv), c in cells.items() if k == key}
        if not levels:
            continue
        parts = []
        for k in KPIS:
            factors = {lv: _kpi_means(c, baseline)[k] / base[k] for lv, c in levels.items()}
            lv = max(factors, key=lambda v: abs(math.log(factors[v])))
            parts.append(f"{LABEL[k]} ×{factors[lv]:.2f} (at {lv})")
        out.append(f"- **{name}**: " + ", ".join(parts) + ".")
    return out


def thesis_gap(rows: list[dict]) -> None:
    cells = _gap_cells(rows)
    baseline = cells.pop(None)
    scenarios = sorted(baseline, key=lambda s: (list(SHORT).index(s[0]), s[1]))
    base_err = _error(baseline, baseline)
    table, best = [], {}
    table.append(
        [
            "ours (defaults)",
            "",
            *(f"{v:.2f}" for v in _kpi_means(baseline, baseline).values()),
            f"{base_err:.3f}",
            f"{len(baseline)}",
        ]
    )
    for (key, level), c in sorted(cells.items(), key=_order):
        err = _error(c, baseline)
        means = _kpi_means(c, baseline)
        table.append(
            [
                UNKNOWNS[key][0],
                level,
                *(f"{v:.2f}" for v in means.values()),
                f"{err:.3f}",
                _cases(key, level, c, rows),
            ]
        )
        if err < best.get(key, (None, base_err))[1]:
            best[key] = (level, err)
    head = ["unknown", "level", *(f"{LABEL[k]} ours/thesis" for k in KPIS), "error E", "cases run"]
    per_kpi = []
    for k in KPIS:
        rows_k = [["ours (defaults)", "", *(f"{baseline[s][k]:.2f}" for s in scenarios)]]
        for (key, level), c in sorted(cells.items(), key=_order):
            rows_k.append(
                [UNKNOWNS[key][0], level, *(f"{c[s][k]:.2f}" if s in c else "=" for s in scenarios)]
            )
        per_kpi += [
            f"### {LABEL[k]}, ours / thesis nominal",
            "",
            markdown_table(["unknown", "level", *map(_scenario_name, scenarios)], rows_k),
            "",
        ]
    calibration = {key: level for key, (level, _) in best.items()}
    _gap_figure(cells, baseline, scenarios)
    n_seeds = len({r["seed"] for r in rows})
    chosen = "; ".join(f"{UNKNOWNS[k][0]} {v}" for k, v in calibration.items()) or "our defaults"
    lines = [
        "# Study: the gap to the thesis's tables (passive car)",
        "",
        "Written by `python scripts/study_pages.py thesis-gap` from the table of"
        " `unsprung sweep studies/thesis_gap.toml` "
        f"({len(rows)} passive runs: 8 scenarios × {n_seeds} road seeds × the unknowns one"
        " at a time).",
        "",
        "The thesis does not state how its Table 2.3 PSD is normalised, where its roads' band"
        " starts, its corrugation spacing, its pothole shape, the unsprung mass of its"
        " CarMaker car or its tyre's damping and enveloping. Each row below changes one of"
        " these from our defaults and gives the passive car's KPIs as ours / thesis (nominal"
        " rows of Tables 6.1–6.8), the geometric mean over the 8 scenarios, and E, the mean"
        " |ln(ours/thesis)| over the 8 scenarios and 4 KPIs (0 is the thesis exactly;"
        " a scenario a setting does not touch, or where it could not run, keeps its"
        " baseline value). `cases run` counts the scenarios a setting changed; read per"
        " rad/m, Table 2.3's potholes A is smaller than what the pothole features alone"
        " carry, so that road cannot be built under that reading with our feature sizes.",
        "",
        markdown_table(head, table),
        "",
        "## One at a time, then together",
        "",
        "The best level of each unknown here, combined, is"
        f" **{chosen}**: `unsprung compare --calibration thesis`"
        " (`src/unsprung/data/thesis_calibration.json`). Varied one at a time, the unknowns"
        " cannot show how they act together, nor which of them the data cannot tell apart:"
        " the joint calibration ([study-calibration.md](study-calibration.md),"
        " `--calibration joint`) varies these unknowns and more together, checks its fit on"
        " held-out speeds and runs both settings with 8 road seeds.",
        "",
        "## What moves what",
        "",
        "The largest change each unknown makes to each KPI (geometric mean over the 8"
        " scenarios, against our defaults):",
        "",
        *_moves(cells, baseline),
        "",
        "![ours/thesis per unknown](figures/study-thesis-gap.png)",
        "",
        "## Per scenario",
        "",
        *per_kpi,
    ]
    write_text(DOCS / "study-thesis-gap.md", "\n".join(lines))
    print(f"baseline E {base_err:.3f}; best one at a time {calibration}")


def _gap_figure(cells, baseline, scenarios) -> None:
    plt = pyplot()

    fig, axes = plt.subplots(1, 4, figsize=(14, 5), sharey=True)
    settings = [("ours (defaults)", baseline)] + [
        (f"{UNKNOWNS[k][0]}: {lv}", c) for (k, lv), c in sorted(cells.items(), key=_order)
    ]
    y = np.arange(len(settings))
    for ax, k in zip(axes, KPIS, strict=True):
        for j, s in enumerate(scenarios):
            vals = [c.get(s, baseline[s])[k] for _, c in settings]
            ax.scatter(vals, y, s=12, label=_scenario_name(s), color=f"C{j}")
        ax.axvline(1.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ticks = [0.25, 0.5, 1.0, 2.0, 4.0]
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.set_xlim(0.2, 5.0)
        ax.set_title(f"{LABEL[k]}: ours / thesis (–)")
        ax.grid(alpha=0.3)
    axes[0].set_yticks(y, [name for name, _ in settings], fontsize=7)
    axes[0].invert_yaxis()
    axes[-1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.suptitle("Passive car against the thesis's nominal rows, one unknown at a time")
    FIGURES.mkdir(parents=True, exist_ok=True)
    write_bytes(FIGURES / "study-thesis-gap.png", _png(fig))


# ----------------------------------------------------------------------------- gain trade-off


def gain_tradeoff(rows: list[dict]) -> None:
    plt = pyplot()

    rows = [dict(r, controller=_gain_name(r)) for r in rows]
    ratios = paired_ratios(rows, ["vdv_v", "sigma_fz"])
    scenarios = sorted({_scenario(r) for r in rows})
    lines = [
        "# Study: the gain trade-off (VDV_v against σ_Fz)",
        "",
        "Written by `python scripts/study_pages.py gain-tradeoff` from the table of"
        f" `unsprung sweep studies/gain_tradeoff.toml` ({len(rows)} runs). Every law of the"
        " thesis with an active gain c_a, at c_a = 200 … 3000 N·s/m, on 8 road seeds; each"
        " point is the mean over seeds of the paired ratio to the passive car on the same"
        " seed, with its 95 % interval. Lower-left is better: less vertical vibration dose"
        " and less tyre-load variation.",
        "",
    ]
    for scen in scenarios:
        fig, ax = plt.subplots(figsize=(7.5, 5.5))
        points = {}
        for (road, speed, name), kp in ratios.items():
            if (road, int(round(speed))) != scen or name == "passive":
                continue
            law, c_a = name.split("@")
            points.setdefault(law, []).append((float(c_a), kp["vdv_v"], kp["sigma_fz"]))
        front = _pareto([(v.mean, s.mean, law, c) for law, ps in points.items() for c, v, s in ps])
        for i, (law, ps) in enumerate(sorted(points.items())):
            ps.sort()
            x = [p[1].mean for p in ps]
            y = [p[2].mean for p in ps]
            xerr = [[p[1].mean - p[1].low for p in ps], [p[1].high - p[1].mean for p in ps]]
            yerr = [[p[2].mean - p[2].low for p in ps], [p[2].high - p[2].mean for p in ps]]
            ax.errorbar(x, y, xerr=xerr, yerr=yerr, fmt="-o", ms=4, lw=1, capsize=2,
                        color=f"C{i}", label=law.upper())  # fmt: skip
            ax.annotate(f"{ps[-1][0]:g}", (x[-1], y[-1]), fontsize=6, color=f"C{i}")
        ax.plot([1], [1], "ks", label="passive")
        ax.set_xlabel("VDV_v / passive (–)")
        ax.set_ylabel("σ_Fz / passive (–)")
        ax.set_title(f"{_scenario_name(scen)} km/h: c_a 200 … 3000 N·s/m (last point labelled)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        name = f"study-gain-tradeoff-{SHORT.get(scen[0], scen[0])}-{scen[1]}.png"
        write_bytes(FIGURES / name, _png(fig))
        table = [[law.upper(), f"{c:g}", f"{v:.3f}", f"{s:.3f}"] for v, s, law, c in sorted(front)]
        lines += [
            f"## {_scenario_name(scen)} km/h",
            "",
            f"![trade-off](figures/{name})",
            "",
            "On the Pareto front (no other law and gain is lower in both):",
            "",
            markdown_table(["law", "c_a (N·s/m)", "VDV_v / passive", "σ_Fz / passive"], table),
            "",
        ]
    lines += _failures(rows)
    write_text(DOCS / "study-gain-tradeoff.md", "\n".join(lines))


def _failures(rows: list[dict]) -> list[str]:
    """The runs that failed, grouped by scenario, law and gain, with the first reason."""
    groups: dict = {}
    for r in rows:
        if r["status"] != "ok":
            key = (_scenario_name(_scenario(r)), r["controller"].split("@")[0], r["c_a"])
            groups.setdefault(key, []).append(r["error"])
    if not groups:
        return []
    out = ["## Runs that failed", "",
           "Left out of the figures and fronts above (each point is the mean over the seeds"
           " that ran):", ""]  # fmt: skip
    for (scen, law, c_a), errors in sorted(groups.items(), key=str):
        reason = errors[0].split(": ", 1)[-1] if "unstable" in errors[0] else errors[0]
        out.append(f"- {scen} km/h, {law.upper()} at c_a {c_a:g} N·s/m: {len(errors)} of 8"
                   f" seeds; {reason[:160]}")  # fmt: skip
    return [*out, ""]


def _gain_name(r: dict) -> str:
    if r["controller"] == "passive":
        return "passive"
    return f"{r['controller']}@{r['c_a']:g}"


def _pareto(points: list[tuple]) -> list[tuple]:
    """The points no other point beats in both of the first two coordinates."""
    return [
        p for p in points
        if not any(q[0] <= p[0] and q[1] <= p[1] and (q[0] < p[0] or q[1] < p[1]) for q in points)
    ]  # fmt: skip


# ----------------------------------------------------------------------------- IWM penalty


def iwm_penalty(rows: list[dict]) -> None:
    plt = pyplot()

    ok = [r for r in rows if r["status"] == "ok"]
    by = {
        (r["road"], int(round(r["speed_kmh"])), r["vehicle"], r["controller"], r["seed"]): r
        for r in ok
    }
    scenarios = sorted({_scenario(r) for r in ok}, key=lambda s: (list(SHORT).index(s[0]), s[1]))
    laws = [c for c in ("sh", "uns", "frs", "stft") if any(k[3] == c for k in by)]
    seeds = sorted({k[4] for k in by})
    table, shares = [], {law: {k: [] for k in ("vdv_v", "sigma_fz")} for law in laws}
    for scen in scenarios:
        cells = [_scenario_name(scen)]
        for k in ("vdv_v", "sigma_fz"):
            ref = {s: by.get((*scen, "conventional", "passive", s)) for s in seeds}
            iwm = {s: by.get((*scen, "iwm", "passive", s)) for s in seeds}
            pen = [iwm[s][k] / ref[s][k] - 1 for s in seeds if ref[s] and iwm[s]]
            iv = interval(pen)
            cells.append(f"{100 * iv.mean:+.1f} % [{100 * iv.low:+.1f}, {100 * iv.high:+.1f}]")
            penalised = iv.low > 0  # a share of a penalty there is not is no measure
            for law in laws:
                won = []
                for s in seeds:
                    ctrl = by.get((*scen, "iwm", law, s))
                    if not (ref[s] and iwm[s] and ctrl):  # a failed run: that seed is left out
                        continue
                    gap = iwm[s][k] - ref[s][k]
                    won.append((iwm[s][k] - ctrl[k]) / gap if gap else math.nan)
                w = interval(won) if penalised else interval([])
                shares[law][k].append(w)
                seeds_note = "" if w.n in (0, len(seeds)) else f" ({w.n} seeds)"
                cells.append(f"{w.mean:.2f}{seeds_note}" if penalised else "n/a")
        table.append(cells)
    head = ["scenario", "IWM penalty VDV_v"] + [f"{law.upper()} won back" for law in laws]
    head += ["IWM penalty σ_Fz"] + [f"{law.upper()} won back" for law in laws]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=False)
    x = np.arange(len(scenarios))
    for ax, k in zip(axes, ("vdv_v", "sigma_fz"), strict=True):
        w = 0.8 / len(laws)
        for i, law in enumerate(laws):
            m = [iv.mean for iv in shares[law][k]]
            err = [
                [iv.mean - iv.low for iv in shares[law][k]],
                [iv.high - iv.mean for iv in shares[law][k]],
            ]
            ax.bar(
                x - 0.4 + w * (i + 0.5), m, w, yerr=err, capsize=2, label=law.upper(), color=f"C{i}"
            )
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xticks(x, [_scenario_name(s) for s in scenarios], rotation=30, fontsize=8)
        ax.set_ylabel("share of the IWM penalty won back (–)")
        ax.set_title(f"{LABEL[k]}: 1 = back to the conventional car")
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    write_bytes(FIGURES / "study-iwm-penalty.png", _png(fig))
    lines = [
        "# Study: the IWM penalty and what each law wins back",
        "",
        "Written by `python scripts/study_pages.py iwm-penalty` from the table of"
        f" `unsprung sweep studies/iwm_penalty.toml` ({len(rows)} runs, {len(seeds)} road seeds)."
        " The penalty is the IWM car's passive KPI over the conventional car's (70 against 56"
        " kg unsprung per corner, same total mass and CoG), minus 1, on the same seed; a law's"
        " share won back is (IWM passive − IWM law) / (IWM passive − conventional passive) per"
        " seed: 1 brings the IWM car back to the conventional one, above 1 beats it, below 0"
        " makes the IWM car worse still. Penalty: mean [95 % interval]; shares: means, n/a"
        " where the penalty's interval reaches 0 or below (the IWM car is not worse there:"
        " at 60 km/h the corrugations excite the wheels near 22 Hz, above the wheel-hop"
        " frequency, where a heavier hub moves less).",
        "",
        markdown_table(head, table),
        "",
        *[
            f"Failed: {r['road']} {r['speed_kmh']:g} km/h, {r['vehicle']} {r['controller']},"
            f" seed {r['seed']}: {r['error']} (that seed left out of its cell)."
            for r in rows
            if r["status"] != "ok"
        ],  # fmt: skip
        "",
        "![share won back](figures/study-iwm-penalty.png)",
        "",
    ]
    write_text(DOCS / "study-iwm-penalty.md", "\n".join(lines))


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", choices=("thesis-gap", "gain-tradeoff", "iwm-penalty"))
    p.add_argument("--table", type=Path, help="runs.parquet (default results/sweep_<spec>/)")
    args = p.parse_args(argv)
    stem = args.study.replace("-", "_")
    rows = load(args.table or ROOT / "results" / f"sweep_{stem}" / "runs.parquet")
    FIGURES.mkdir(parents=True, exist_ok=True)
    if args.study == "thesis-gap":
        thesis_gap(rows)
    else:
        {"gain-tradeoff": gain_tradeoff, "iwm-penalty": iwm_penalty}[args.study](rows)
    print(f"wrote docs/study-{args.study}.md")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
