"""``unsprung qc …``: the quarter-car study (crossovers, frequency responses, the study)."""

from __future__ import annotations

import argparse
import json
import math
import sys

from unsprung.commands.arguments import add_jobs_option
from unsprung.errors import InputError
from unsprung.linear.quarter_car import IWM, QuarterCar

#: CLI flag → QuarterCar field, unit.
PARAM_FLAGS = {
    "m_s": ("--m-s", "KG", "sprung mass"),
    "m_u": ("--m-u", "KG", "unsprung mass"),
    "k_s": ("--k-s", "N/M", "suspension stiffness"),
    "c_s": ("--c-s", "NS/M", "passive suspension damping"),
    "k_t": ("--k-t", "N/M", "tyre stiffness"),
    "c_a": ("--c-a", "NS/M", "active damping coefficient"),
}


def _add_params(p: argparse.ArgumentParser) -> None:
    for field, (flag, unit, what) in PARAM_FLAGS.items():
        default = getattr(IWM, field)
        p.add_argument(
            flag,
            dest=field,
            type=float,
            metavar=unit,
            default=default,
            help=f"{what} (default {default:g}, the IWM quarter car)",
        )


def _quarter_car(args: argparse.Namespace) -> QuarterCar:
    values = {f: getattr(args, f) for f in PARAM_FLAGS}
    try:
        return IWM.with_(**values)
    except ValueError as exc:
        field = next((f for f in PARAM_FLAGS if f in str(exc)), None)
        flag = PARAM_FLAGS[field][0] if field else "a parameter"
        raise InputError(f"{flag}: {exc}") from None


def register(sub: argparse._SubParsersAction) -> None:
    qc = sub.add_parser("qc", help="quarter-car study: crossovers, frequency responses, study")
    qsub = qc.add_subparsers(dest="qc_command", metavar="QC_COMMAND", required=True)

    p = qsub.add_parser("crossovers", help="SH/UNS crossover frequencies f1 < f2 < …")
    _add_params(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_crossovers)

    p = qsub.add_parser("frf", help="frequency responses of one controller to road displacement")
    p.add_argument("--controller", required=True, metavar="NAME", help="a registered law")
    p.add_argument(
        "--source",
        choices=("analytic", "mujoco"),
        default="analytic",
        help="exact linear model or the MuJoCo rig driven by a chirp",
    )
    _add_params(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_frf)

    p = qsub.add_parser("study", help="rebuild the thesis's quarter-car figures and tables")
    p.add_argument("--out", default="results/qc", metavar="DIR", help="output directory")
    add_jobs_option(p)
    p.set_defaults(func=run_study)


def run_crossovers(args: argparse.Namespace) -> int:
    from unsprung.linear.quarter_car import crossovers_hz

    qc = _quarter_car(args)
    if qc.c_a == 0:
        raise InputError("--c-a 0 N·s/m: with no active damping SH and UNS are both passive")
    try:
        found = crossovers_hz(qc)
    except ValueError as exc:
        given = ", ".join(f"{flag} {getattr(qc, k):g}" for k, (flag, _, _) in PARAM_FLAGS.items())
        raise InputError(f"quarter car {given}: {exc}") from None
    if args.json:
        print(json.dumps({f"f{i}_hz": f for i, f in enumerate(found, 1)}))
    else:
        text = ", ".join(f"f{i} = {f:.4f} Hz" for i, f in enumerate(found, 1))
        print(f"SH/UNS crossovers: {text}")
        print("mixed laws use SH where an even number of crossovers lie below the frequency")
    return 0


def run_frf(args: argparse.Namespace) -> int:
    from unsprung.control.registry import canonical_law_name
    from unsprung.quarter.responses import RESPONSES, analytic_response, default_grid, rig_responses

    args.controller = canonical_law_name(args.controller)
    qc = _quarter_car(args)
    try:
        if args.source == "analytic":
            f_hz = default_grid()
            resp = analytic_response(args.controller, f_hz, qc)
        else:
            f_hz, responses, _ = rig_responses([args.controller], qc)
            resp = responses[0]
    except ValueError as exc:
        raise InputError(str(exc)) from None
    if args.json:
        out = {"controller": args.controller, "source": args.source, "f_hz": f_hz.tolist()}
        out.update({k: [None if math.isnan(v) else float(v) for v in resp[k]] for k in RESPONSES})
        print(json.dumps(out))
        return 0
    print(f"{args.controller} ({args.source}): |H| to road displacement")
    heads = ("f [Hz]", "z_s acc 1/s2", "z_s disp", "z_u acc 1/s2", "tyre defl")
    print(" ".join(f"{h:>{w}}" for h, w in zip(heads, (8, 14, 10, 14, 10), strict=True)))
    for i in range(0, f_hz.size, 6):
        print(
            f"{f_hz[i]:8.3f} "
            + " ".join(
                f"{resp[k][i]:{w}.4g}" for k, w in zip(RESPONSES, (14, 10, 14, 10), strict=True)
            )
        )
    return 0


def run_study(args: argparse.Namespace) -> int:
    from unsprung.study.quarter import run_study as study

    study(args.out, progress=lambda msg: print(msg, file=sys.stderr, flush=True), jobs=args.jobs)
    print(f"{args.out}/summary.md")
    return 0
