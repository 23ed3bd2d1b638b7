"""FRS forensics: which way of building FRS, if any, gives the thesis's FRS — worse than passive.

    unsprung sweep studies/frs_forensics.toml --out results/sweep_frs-forensics
    python scripts/frs_forensics.py results/sweep_frs-forensics \
        [--write docs/study-frs-forensics.md]

Reads the sweep's table and, per variant (a law, or frs-variant with one parameter set),
pairs every run with the passive run of its road, speed and seed: the ratio to passive of
a_peak, VDV_v, VDV_ms and σ_Fz per scenario (mean over seeds, with its 95 % interval), beside
the thesis's FRS rows of Tables 6.1–6.8. Per variant: how often it is worse than passive in
VDV_v, how often its σ_Fz ratio lies in the thesis's FRS range 0.96–1.12, its error E
(mean |ln(ours / thesis)| of the ratios over the scenarios and KPIs) and the thesis's FRS
findings it reproduces. The page says which variant, if any, reproduces the thesis's FRS:
worse in comfort on at least 6 of the 8 scenarios with σ_Fz in that range.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from unsprung.errors import InputError
from unsprung.fileio import write_marked_block
from unsprung.study.ensemble import REPRODUCED, interval, verdict
from unsprung.study.sweep.table import sweep_rows
from unsprung.study.thesis import COLUMNS, full_car_table

KPIS = ("a_peak", "vdv_v", "vdv_ms", "sigma_fz")
NAMES = {"a_peak": "a_peak", "vdv_v": "VDV_v", "vdv_ms": "VDV_ms", "sigma_fz": "σ_Fz"}
#: The thesis's FRS σ_Fz against passive over its 8 tables (the criterion's range).
THESIS_SIGMA_RANGE = (0.96, 1.12)
PARAMS = ("selector", "swap_modes", "hz_as_rad", "lowpass_hz", "hold_hz", "rate_limit_n_per_s",
          "uns_sign")  # fmt: skip
LABELS = {
    "frs": "frs (the text: each corner's own crossovers)",
    "frs-qc": "frs-qc (the quarter car's crossovers on every corner)",
    "frs-printed": "frs-printed (eq. 4.16 as printed)",
    "selector": "selector on the body's heave",
    "swap_modes": "SH and UNS swapped",
    "hz_as_rad": "crossovers in Hz read as rad/s",
    "lowpass_hz": "selector low-passed at {} Hz",
    "hold_hz": "selector sampled and held at {:g} Hz",
    "rate_limit_n_per_s": "force rate-limited to {:g} N/s",
    "uns_sign": "sign error in the UNS branch",
}
#: What the sign-error variant's winning means (printed when it reproduces the thesis).
SIGN_ERROR_READING = (
    "The UNS branch with its sign flipped, F = +c_a ż_u, is Groundhook (`laws.groundhook`):"
    " an FRS that switches between Skyhook and Groundhook reproduces what the thesis's FRS"
    " did — worse than passive in comfort on every road, with road holding near passive's."
    " The thesis's UNS and STFT laws, which use UNS as its text defines it, agree with ours in"
    " nearly all their findings (summary.md), so the error, if it is one, was in its FRS"
    " model alone."
    " It is registered as `frs-thesis`; `frs` stays the law the text describes."
)


def variant(row: dict) -> str:
    """The row's variant label: its law, or frs-variant's one parameter set."""
    if row["controller"] != "frs-variant":
        return LABELS.get(row["controller"], row["controller"])
    for p in PARAMS:
        value = row.get(f"param.{p}")
        if value is not None and not (isinstance(value, float) and math.isnan(value)):
            return LABELS[p].format(value) if "{" in LABELS[p] else LABELS[p]
    return "frs-variant (defaults)"


def paired(rows: list[dict]) -> dict[str, dict[tuple, dict[str, list[float]]]]:
    """variant → (road, speed) → KPI → the ratios to passive, one per seed."""
    ok = [r for r in rows if r["status"] == "ok"]
    passive = {
        (r["road"], r["speed_kmh"], r["seed"]): r for r in ok if r["controller"] == "passive"
    }
    out: dict = {}
    for r in ok:
        base = passive.get((r["road"], r["speed_kmh"], r["seed"]))
        if r["controller"] == "passive" or base is None:
            continue
        case = out.setdefault(variant(r), {}).setdefault((_road(r), float(r["speed_kmh"])), {})
        for k in KPIS:
            case.setdefault(k, []).append(r[k] / base[k])
    return out


def _road(row: dict) -> str:
    return Path(str(row["road"])).stem


def thesis_ratios(road: str, speed: float) -> dict[str, float] | None:
    table = full_car_table(road, speed)
    if not table:
        return None
    frs, nominal = table[1]["FRS"], table[1]["Nominal"]
    return {k: frs[COLUMNS.index(k)] / nominal[COLUMNS.index(k)] for k in KPIS}


def doubtful_cases(rows: list[dict]) -> set[tuple]:
    """The scenarios (road, speed) where a run of the sweep has a major doubt."""
    return {(_road(r), float(r["speed_kmh"])) for r in rows if r.get("doubt") == "major"}


def summary_rows(data: dict, doubtful: set = frozenset()) -> list[tuple]:
    """Per variant: the criterion's counts, E, the findings reproduced, and VDV_v's count on
    the scenarios without a major doubt."""
    out = []
    for name, cases in data.items():
        worse = in_range = reproduced = decided = worse_sound = n_sound = 0
        logs = []
        for (road, speed), kpis in cases.items():
            theirs = thesis_ratios(road, speed)
            if theirs is None:
                continue
            means = {k: interval(v) for k, v in kpis.items()}
            worse += means["vdv_v"].mean > 1.0
            if (road, speed) not in doubtful:
                n_sound += 1
                worse_sound += means["vdv_v"].mean > 1.0
            in_range += THESIS_SIGMA_RANGE[0] <= means["sigma_fz"].mean <= THESIS_SIGMA_RANGE[1]
            for k in KPIS:
                logs.append(abs(math.log(means[k].mean / theirs[k])))
                found = verdict(theirs[k] < 1.0, means[k])
                decided += found != "undecided"
                reproduced += found == REPRODUCED
        n = len(cases)
        error = sum(logs) / len(logs) if logs else math.nan
        out.append((name, worse, in_range, n, error, reproduced, decided, worse_sound, n_sound))
    return out


def page_text(rows: list[dict]) -> str:
    data = paired(rows)
    doubtful = doubtful_cases(rows)
    summary = summary_rows(data, doubtful)
    lines = [
        "| variant | VDV_v worse than passive | … on scenarios without a major doubt | σ_Fz in"
        " 0.96–1.12 of passive | E against the thesis's FRS | thesis FRS findings reproduced |",
        "| --- | --- | --- | --- | --- | --- |",
        "| *thesis FRS (Tables 6.1–6.8)* | *8 of 8* | — | *8 of 8* | — | — |",
    ]
    for name, worse, in_range, n, error, reproduced, decided, w_s, n_s in summary:
        lines.append(f"| {name} | {worse} of {n} | {w_s} of {n_s} | {in_range} of {n} |"
                     f" {error:.3f} | {reproduced} of {decided} decided |")  # fmt: skip
    if doubtful:
        where = ", ".join(f"{r.removeprefix('gerotek_')} {v:g} km/h" for r, v in sorted(doubtful))
        lines += ["", f"Scenarios with a major doubt (a run in them, README, Metrics, Doubt):"
                      f" {where}."]  # fmt: skip
    lines += ["", *_detail(data), ""]
    hits = [s for s in summary if s[1] >= 6 and s[2] >= 6]
    if hits:
        names = ", ".join(h[0] for h in hits)
        lines.append(f"**Reproduces the thesis's FRS:** {names} (worse in VDV_v on ≥ 6 of 8"
                     " scenarios with σ_Fz in the thesis's range).")  # fmt: skip
        if any(h[0] == LABELS["uns_sign"] for h in hits):
            lines += ["", SIGN_ERROR_READING]
    else:
        best = min(summary, key=lambda s: s[4])
        lines.append(
            "**No variant reproduces the thesis's FRS** (worse than passive in VDV_v on ≥ 6 of"
            " 8 scenarios with σ_Fz in 0.96–1.12 of passive). The closest by E is"
            f" {best[0]} (E {best[4]:.3f}, worse in VDV_v on {best[1]} of {best[3]})."
        )
    return "\n".join(lines)


def _detail(data: dict) -> list[str]:
    """VDV_v over passive per scenario: the thesis's FRS, then every variant."""
    cases = sorted({c for v in data.values() for c in v}, key=lambda c: (c[1], c[0]))
    head = "| variant | " + " | ".join(f"{r.removeprefix('gerotek_')} {s:g}" for r, s in cases)
    lines = ["VDV_v over passive per scenario (mean over seeds):", "", head + " |",
             "|" + " --- |" * (len(cases) + 1)]  # fmt: skip
    thesis = [thesis_ratios(*c) for c in cases]
    lines.append("| *thesis FRS* | " + " | ".join(f"*{t['vdv_v']:.2f}*" if t else "—"
                                                  for t in thesis) + " |")  # fmt: skip
    for name, by_case in data.items():
        cells = []
        for c in cases:
            values = by_case.get(c, {}).get("vdv_v")
            cells.append(f"{sum(values) / len(values):.2f}" if values else "—")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", type=Path, help="the sweep's output directory (runs.parquet)")
    ap.add_argument("--write", type=Path, metavar="PAGE", help="put the tables into PAGE")
    args = ap.parse_args(argv)
    try:
        rows = sweep_rows(args.sweep)
    except InputError as exc:
        raise SystemExit(f"frs_forensics: error: {exc}") from None
    text = page_text(rows)
    print(text)
    if args.write:
        write_marked_block(args.write, "frs-forensics", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
