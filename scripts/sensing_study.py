"""How the thesis's laws degrade under realistic sensing and a lagging actuator.

Runs the default comparison (4 Gerotek roads × 10 and 60 km/h × passive, SH, UNS, FRS,
STFT) twice, with ideal sensing and with ``--sensing realistic --actuator-lag 0.01``
(unsprung.car.sensing: MEMS accelerometers with noise and bias, velocities integrated
from them, a 10 ms actuator), and writes ``docs/sensing-study.md``: per scenario each law's
VDV_v, a_peak and σ_Fz relative to passive under both, and the test of one hypothesis —
does the thesis's FRS result (FRS worse than passive in VDV_v on every road) appear under
realistic sensing? Runs flagged physically doubtful (docs/physics.md) are marked ⚠.

    python scripts/sensing_study.py [--lag 0.01] [--out DIR] [--page docs/sensing-study.md]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from unsprung.car.config import SimConfig
from unsprung.commands.page import page_main
from unsprung.metrics.doubt import worst
from unsprung.study.columns import doubt_of
from unsprung.study.compare import DEFAULT_CONTROLLERS, CompareSettings, run_compare

KPIS = ("vdv_v", "a_peak", "sigma_fz")
LAWS = [c for c in DEFAULT_CONTROLLERS if c != "passive"]


def table(config: SimConfig, out: Path, label: str) -> dict:
    t = time.perf_counter()
    rows = run_compare(CompareSettings(out=out / label, rrd=False, config=config)).rows
    print(f"{label}: {len(rows)} runs in {time.perf_counter() - t:.0f} s", flush=True)
    return {(r["road"], float(r["speed_kmh"]), r["controller"]): r for r in rows}


def ratio(rows: dict, case: tuple, law: str, key: str) -> float:
    return rows[(*case, law)][key] / rows[(*case, "passive")][key]


def page(ideal: dict, real: dict, lag: float) -> str:
    cases = sorted({k[:2] for k in ideal}, key=lambda c: (c[1], c[0]))
    lines = [
        "# The thesis's laws under realistic sensing",
        "",
        f"Written by `python scripts/sensing_study.py --lag {lag:g}`. Each cell is a law's KPI",
        "relative to the passive car on the same road and speed, ideal sensing → realistic",
        f"sensing with a {1000 * lag:g} ms actuator lag (unsprung.car.sensing: accelerometers",
        "with 300 µg/√Hz noise and 20 mg bias, velocities integrated from them through a",
        "0.3 Hz high-pass, a stroke sensor with 0.2 mm noise). ⚠ / †: a major / minor doubt",
        "of either run (docs/metrics.md has the thresholds).",
        "",
    ]
    for key in KPIS:
        lines += [f"## {key} / passive", "", "| scenario | " + " | ".join(LAWS) + " |",
                  "| --- |" + " --- |" * len(LAWS)]  # fmt: skip
        for case in cases:
            cells = []
            for law in LAWS:
                doubt = worst(doubt_of(real[(*case, law)]), doubt_of(ideal[(*case, law)]))
                mark = f" {doubt.mark}" if doubt.mark else ""
                cells.append(
                    f"{ratio(ideal, case, law, key):.3f} → {ratio(real, case, law, key):.3f}{mark}"
                )
            lines.append(f"| {case[0]} {case[1]:g} km/h | " + " | ".join(cells) + " |")
        lines.append("")
    worse = {
        name: [c for c in cases if ratio(rows, c, "frs", "vdv_v") > 1.0]
        for name, rows in (("ideal", ideal), ("realistic", real))
    }
    lines += [
        "## The hypothesis: FRS worse than passive on every road",
        "",
        "The question: does the thesis's FRS result — FRS worse than the passive car on "
        "every road — appear under realistic sensing and switching? Judged here on VDV_v, "
        "the comfort dose; the scenarios where our FRS is worse than passive:",
        "",
        f"- ideal sensing: {len(worse['ideal'])} of {len(cases)}"
        + (f" ({', '.join(f'{r} {s:g}' for r, s in worse['ideal'])})" if worse["ideal"] else ""),
        f"- realistic sensing and a {1000 * lag:g} ms actuator: {len(worse['realistic'])} of "
        f"{len(cases)}"
        + (
            f" ({', '.join(f'{r} {s:g}' for r, s in worse['realistic'])})"
            if worse["realistic"]
            else ""
        ),
        "",
        "Verdict: "
        + (
            "the thesis's FRS result appears under realistic sensing."
            if len(worse["realistic"]) == len(cases)
            else "realistic sensing and switching do not make FRS worse than passive on every "
            "road here, so they do not explain the thesis's FRS result by themselves."
        ),
        "",
    ]
    return "\n".join(lines)


def _options(ap) -> None:
    ap.add_argument("--lag", type=float, default=0.01, help="actuator lag, s (default 0.01)")
    ap.add_argument("--out", type=Path, default=None, help="where the comparisons write")


def _page(args) -> str:
    out = args.out or Path(tempfile.mkdtemp(prefix="sensing_study_"))
    ideal = table(SimConfig(), out, "ideal")
    real = table(SimConfig(sensing="realistic", actuator_lag_s=args.lag), out, "realistic")
    return page(ideal, real, args.lag).rstrip("\n")


def main(argv=None) -> int:
    return page_main(__doc__, _page, _options, argv, Path("docs/sensing-study.md"))


if __name__ == "__main__":
    sys.exit(main())
