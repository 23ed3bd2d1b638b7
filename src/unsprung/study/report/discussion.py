"""The comparison's "Where and why we differ", written from what was run.

Every statement is about the runs of this comparison: the vehicle as compiled (its masses,
springs and dampers read back from the model), the tyre model, the controllers that ran and
their crossovers, the roads and their specs, the control rate — so a comparison of the
conventional car on an ISO road does not talk about 70 kg corners or FRS.
"""

from __future__ import annotations

import math

from unsprung.study.columns import StudyFacts
from unsprung.study.thesis import COLUMNS, full_car_table


def discussion(means: list[dict], settings, facts: StudyFacts) -> list[str]:
    """Markdown lines of the discussion (``means``: one row per road, speed, controller)."""
    controllers = list(dict.fromkeys(r["controller"] for r in means))
    lines = ["## Where and why we differ", ""]
    lines += _vehicle(settings, facts, controllers)
    if "frs" in controllers:
        lines += _frs(means)
    lines += _tyre(settings.config.tyre)
    lines += _roads(settings.roads)
    lines += _control(settings, controllers)
    return lines + [""]


def _vehicle(settings, facts: StudyFacts, controllers: list[str]) -> list[str]:
    from unsprung.car.vehicle import build_car, vehicle_label

    info = facts.car
    if info is None:  # a summary drawn outside a comparison: compile the car here
        params = (facts.calibration or {}).get("vehicle") or None
        _, info = build_car(None, settings.vehicle, params=params)
    m_u = info.m_u + info.m_below

    def axle(a) -> str:
        return f"{a[0]:g} / {a[2]:g}"

    text = (
        f"- **Vehicle.** The thesis drove IPG CarMaker's multibody car; ours"
        f" (`{vehicle_label(settings.vehicle)}`) is a sprung body of {info.sprung_mass:.0f} kg"
        f" on vertical slide joints (no kinematics, anti-dive or compliance) with, front / rear"
        f" per corner: unsprung mass {axle(m_u)} kg, k_s {axle(info.k_s)} N/m, c_s"
        f" {axle(info.c_s)} N·s/m, tyre k_t {axle(info.k_t)} N/m and c_t {axle(info.c_t)}"
        " N·s/m (models/iwm_car.xml states which of these are the thesis's and which ours)."
    )
    crossings = facts.crossovers_hz
    mixed = [c for c in controllers if c in crossings]
    if mixed:
        parts = []
        for c in mixed:
            table = crossings[c]
            front = _hz(table[0])
            rear = _hz(table[2])
            parts.append(f"`{c}` at {front} front, {rear} rear")
        text += (
            " The mixed laws switch between SH and UNS at each corner's crossovers of its SH and"
            f" UNS responses: {'; '.join(parts)} (the thesis quotes its quarter car's three)."
        )
    return [text]


def _hz(row) -> str:
    values = [f for f in row if f is not None and math.isfinite(f)]
    return ", ".join(f"{f:.2f}" for f in values) + " Hz" if values else "none"


def _frs(means: list[dict]) -> list[str]:
    """FRS against passive in VDV_v here and in the thesis, over the scenarios that ran."""
    ours, theirs = [], []
    by = {(r["road"], r["speed_kmh"], r["controller"]): r for r in means}
    for (road, speed, c), r in by.items():
        p = by.get((road, speed, "passive"))
        if c != "frs" or p is None or r["status"] != "ok" or p["status"] != "ok":
            continue
        ours.append(r["vdv_v"] / p["vdv_v"])
        t = full_car_table(road, speed)
        if t:
            j = COLUMNS.index("vdv_v")
            theirs.append(t[1]["FRS"][j] / t[1]["Nominal"][j])
    if not ours:
        return []
    text = (
        f"- **FRS.** Here FRS gives VDV_v {min(ours):.2f}–{max(ours):.2f} of passive over the"
        f" {len(ours)} cases run"
    )
    if theirs:
        text += (
            f"; the thesis's full-car FRS gives {min(theirs):.2f}–{max(theirs):.2f} (worse than"
            " passive on every road). Neither the quarter car's three crossovers (`frs-qc`) nor"
            " eq. 4.16 read as printed (`frs-printed`) reproduces that (run them to see), so"
            " some behaviour of its Simulink FRS the text does not describe (sensor noise,"
            " filtering, the switching) would be needed."
        )
    return [text + "."]


def _tyre(tyre: str) -> list[str]:
    from unsprung.car.tyre import TYRE_WIDTH_M

    if tyre == "enveloping":
        model = (
            f"MF-Swift's tandem elliptical cam over a {TYRE_WIDTH_M:g} m width, its base"
            " following the contact length as the load changes (docs/physics.md)"
        )
    else:
        model = f"a rigid {TYRE_WIDTH_M:g} m wide disc (no enveloping: `--tyre rigid`)"
    return [
        "- **Tyre.** MF-Swift has a contact patch, an enveloping model and belt dynamics; ours"
        f" is {model} on a vertical spring, with Coulomb friction."
    ]


def _roads(roads) -> list[str]:
    from unsprung.road.variant import RoadVariant

    parts = []
    for name in roads:
        try:
            spec = RoadVariant(str(name)).spec()
        except Exception:  # the comparison validated it; a report never fails on prose
            continue
        rough = spec.roughness
        fit = ""
        if rough is not None and rough.A_m3 is not None:
            whole = getattr(rough, "fit_to", "layer") == "profile"
            fit = (
                f" (A {rough.A_m3:.3g} m³, n {rough.n:g}"
                + (", fitted by the whole profile" if whole else ", the random layer's")
                + ")"
            )
        parts.append(f"`{spec.name}`{fit}")
    return [
        "- **Roads.** Gerotek's measured profiles are not public; ours are synthesised with"
        " Table 2.3's roughness and features whose sizes we chose (`roads/*.toml`): "
        + "; ".join(parts)
        + ". Statistically like the test roads, not the same roads (`compare --seeds N` shows"
        " how much a finding depends on the realisation)."
    ]


#: The laws with road preview (unsprung.control.preview_laws).
PREVIEW_LAWS = ("h2-preview", "sh-preview")


def _control(settings, controllers: list[str]) -> list[str]:
    rate = 1.0 / settings.config.control_dt
    text = (
        f"- **Control.** Our controllers run at {rate:g} Hz with ideal sensing (exact"
        " velocities, accelerations one physics step old) and apply their force at once;"
        " the thesis's Simulink ran continuous laws."
    )
    if any(c.startswith("stft") for c in controllers):
        text += " The STFT samples its corner's sprung acceleration at 100 Hz."
    preview = [c for c in controllers if c in PREVIEW_LAWS]
    if preview:
        names = " and ".join(f"`{c}`" for c in preview)
        text += (
            f" {names} also {'read' if len(preview) > 1 else 'reads'} the road ahead (from the"
            " front wheels, a look-ahead sensor or"
            " the true road), which no thesis law knows: they are measured against `h2`, the"
            " bound of the laws that do not, in docs/study-preview.md."
        )
    return [text]
