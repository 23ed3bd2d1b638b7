"""The CLI names of the control laws, their parameters (with units) and what they sense."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from unsprung.control import controllers as c
from unsprung.control import preview_laws as pl
from unsprung.errors import InputError
from unsprung.linear.quarter_car import IWM, QuarterCar, crossovers_hz


@dataclass(frozen=True)
class Param:
    """One tunable parameter of a law.

    ``value`` is the default; a callable is evaluated the first time :attr:`default` is read
    (a default that needs scipy, so that importing the registry — the command line does, to
    list the laws — stays light).
    """

    value: object
    unit: str
    description: str

    @property
    def default(self) -> object:
        """The parameter's default value."""
        if callable(self.value):
            return _computed(self.value)
        return self.value


@functools.cache
def _computed(make: Callable[[], object]) -> object:
    return make()


@dataclass(frozen=True)
class LawSpec:
    """A registered law: its class, kind, description, parameters and sensed signals."""

    name: str
    cls: type
    kind: str
    description: str
    senses: tuple[str, ...]
    params: dict[str, Param] = field(default_factory=dict)


_ALPHA = Param(
    0.5, "-", "weighting between the sky-/groundhook terms (a choice; thesis gives none)"
)
_CROSS = Param(
    None, "Hz", "SH/UNS crossovers f1 < f2 < ...; default: from each corner's quarter car"
)

#: The thesis used its quarter car's crossovers (Table 3.2 car) on the full car too.
_QC_CROSS = Param(
    lambda: tuple(round(f, 4) for f in crossovers_hz(IWM)),
    "Hz",
    "SH/UNS crossovers of the IWM quarter car of Table 3.2, for every corner",
)

#: The STFT estimator's settings (thesis §4.2.2).
_STFT = {
    "fs_hz": Param(100.0, "Hz", "sample rate of the sprung accelerometer (eq. 4.14)"),
    "window_s": Param(2.0, "s", "Hamming window length (bin 1/window_s)"),
    "zero_pad": Param(1, "-", "FFT length as a multiple of the window"),
    "interpolate": Param(False, "-", "parabolic peak interpolation"),
}

#: The H2 law's parameters (h2 and h2-preview).
_H2_PARAMS = {
    "weighting": Param(
        "wv",
        "-",
        "comfort weighting: wv (Zuo-Nayfeh Wk, as VDV_v), wk (ISO 2631-1 Wk),"
        " j-bands (the thesis's J_c / J_rh bands)",
    ),
    "q_c": Param(1.0, "s^4/m^2", "weight on the weighted sprung acceleration squared"),
    "q_rh": Param(None, "1/m^2", "weight on tyre deflection squared; default: from holding_ratio"),
    "holding_ratio": Param(
        1.0,
        "-",
        "road-holding constraint: tyre-deflection power over the corner's passive"
        " one under a white road velocity (sets q_rh per corner)",
    ),
    "force_ratio": Param(
        1.0,
        "-",
        "effort constraint: RMS force over UNS's at the corner's c_a under the"
        " same road (sets r_F per corner); None: r_F as given",
    ),
    "r_F": Param(
        1.0e-7,
        "1/N^2",
        "weight on control force squared, when force_ratio is None (and the start of its search)",
    ),
}

#: Where a preview law's road comes from (unsprung.control.road_ahead).
_PREVIEW = {
    "source": Param(
        "wheelbase",
        "-",
        "preview source: wheelbase (each rear corner reads the road its front corner met),"
        " sensor (a look-ahead sensor with noise, resolution and latency), ideal (the true road)",
    ),
    "sensor_noise_m": Param(0.003, "m", "look-ahead sensor: height error per cell, 1 sigma"),
    "sensor_resolution_m": Param(0.05, "m", "look-ahead sensor: cell length along the track"),
    "sensor_latency_s": Param(0.05, "s", "look-ahead sensor: from exposure to the law"),
    "sensor_range_m": Param(15.0, "m", "look-ahead sensor: farthest point it reads"),
    "sensor_seed": Param(0, "-", "look-ahead sensor: seed of its cells' errors"),
}

LAWS: dict[str, LawSpec] = {
    s.name: s
    for s in (
        LawSpec("passive", c.Passive, "passive", "no control force (the nominal model)", ()),
        LawSpec("sh", c.ActiveSkyhook, "active", "active Skyhook F = -c_a zs'", ("zs_dot",)),
        LawSpec("gh", c.ActiveGroundhook, "active", "active Groundhook F = +c_a zu'", ("zu_dot",)),
        LawSpec(
            "hybrid",
            c.ActiveHybrid,
            "active",
            "active hybrid F = -c_a (a zs' - (1-a) zu')",
            ("zs_dot", "zu_dot"),
            {"alpha": _ALPHA},
        ),
        LawSpec(
            "uns",
            c.UnsprungNegativeSkyhook,
            "active",
            "Unsprung Negative Skyhook F = -c_a zu'",
            ("zu_dot",),
        ),
        LawSpec(
            "lqr",
            c.LQR,
            "active",
            "full-state LQR on each corner's quarter car (eqs. 3.29-3.32)",
            ("stroke", "zs_dot", "tyre_defl", "zu_dot"),
            {
                "q_c": Param(1.0, "s^4/m^2", "weight on sprung acceleration squared"),
                "q_rh": Param(1.0e4, "1/m^2", "weight on tyre deflection squared (a choice)"),
                "r_F": Param(1.0e-6, "1/N^2", "weight on control force squared (a choice)"),
            },
        ),
        LawSpec(
            "h2",
            c.H2,
            "active",
            "H2-optimal full-state law on ISO-weighted comfort with a road-holding constraint"
            " (beyond the thesis)",
            ("stroke", "zs_dot", "zs_ddot", "tyre_defl", "zu_dot"),
            _H2_PARAMS,
        ),
        LawSpec(
            "h2-preview",
            pl.H2Preview,
            "active",
            "h2 with optimal road preview: feedforward on the road preview_m ahead, from the"
            " front wheels (wheelbase), a look-ahead sensor or the true road (beyond the thesis)",
            ("stroke", "zs_dot", "zs_ddot", "tyre_defl", "zu_dot", "road ahead"),
            {
                **_H2_PARAMS,
                "preview_m": Param(1.0, "m", "preview length ahead of each wheel that has one"),
                **_PREVIEW,
            },
        ),
        LawSpec(
            "sh-preview",
            pl.SkyhookPreview,
            "active",
            "active Skyhook plus a feedforward cancelling what the passive suspension passes"
            " from the road lead_s ahead (a simple preview law; beyond the thesis)",
            ("zs_dot", "road ahead"),
            {
                "gain": Param(1.0, "-", "gain g of the feedforward −g (c_s żr + k_s zr,hp)"),
                "lead_s": Param(0.05, "s", "how far ahead the feedforward reads the road"),
                "cutoff_hz": Param(
                    3.0, "Hz", "first-order low-pass of the feedforward (its lag ≈ 1/(2π f_c))"
                ),
                **_PREVIEW,
            },
        ),
        LawSpec(
            "frs",
            c.FRSMixed,
            "mixed",
            "mixed SH/UNS by frequency-range selectors (eq. 4.16)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {"crossovers_hz": _CROSS},
        ),
        LawSpec(
            "stft",
            c.STFTMixed,
            "mixed",
            "mixed SH/UNS by an STFT frequency estimate (eq. 4.17)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {"crossovers_hz": _CROSS, **_STFT},
        ),
        LawSpec(
            "mixed-lp",
            c.LPMixed,
            "mixed",
            "mixed SH/UNS by a recursive, windowless frequency estimate (linear prediction)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {
                "crossovers_hz": _CROSS,
                "fs_hz": Param(100.0, "Hz", "sample rate of the sprung accelerometer"),
                "time_constant_s": Param(
                    0.3, "s", "time constant of the estimate's averages (its latency)"
                ),
            },
        ),
        LawSpec(
            "blend",
            c.FrequencyBlend,
            "active",
            "frequency-shaped SH/UNS blend, complementary high-passes at the crossovers"
            " (beyond the thesis)",
            ("zs_dot", "zu_dot"),
            {"crossovers_hz": _CROSS},
        ),
        LawSpec(
            "sh-uns-gh",
            c.ThreeModeSTFT,
            "mixed",
            "mixed SH/UNS/GH by the STFT estimate: GH in a band around wheel hop"
            " (beyond the thesis)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {
                "crossovers_hz": _CROSS,
                "gh_band_hz": Param(
                    None,
                    "Hz",
                    "GH band (low, high); default: where GH wins on each corner's"
                    " quarter car at road_holding_weight",
                ),
                "road_holding_weight": Param(
                    0.4,
                    "-",
                    "weight on road holding against comfort that sets the GH band"
                    " (0.4: the IWM quarter car's SH/UNS/GH oracle at J_rh = 1)",
                ),
                **_STFT,
            },
        ),
        LawSpec(
            "frs-qc",
            c.FRSMixed,
            "mixed",
            "FRS with the IWM quarter car's three crossovers on every corner (as the thesis)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {"crossovers_hz": _QC_CROSS},
        ),
        LawSpec(
            "frs-printed",
            c.FRSPrinted,
            "mixed",
            "diagnostic: eq. 4.16 as printed (SH above f1, UNS below), quarter-car crossovers",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {"crossovers_hz": _QC_CROSS},
        ),
        LawSpec(
            "frs-variant",
            c.FRSVariant,
            "mixed",
            "diagnostic: FRS built as the thesis's model might have differed from its text"
            " (docs/study-frs-forensics.md)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {
                "crossovers_hz": _CROSS,
                "selector": Param("corner", "-", "the selector's signals: 'corner' or 'cog'"),
                "swap_modes": Param(False, "-", "UNS where the band logic says SH, and back"),
                "hz_as_rad": Param(False, "-", "the crossovers in Hz taken as rad/s"),
                "lowpass_hz": Param(None, "Hz", "first-order low-pass of the selector's inputs"),
                "hold_hz": Param(None, "Hz", "sample-and-hold rate of the selector's inputs"),
                "rate_limit_n_per_s": Param(None, "N/s", "largest rate of change of the force"),
                "uns_sign": Param(1.0, "-", "sign of the UNS branch (−1: F = +c_a ż_u)"),
            },
        ),
        LawSpec(
            "frs-thesis",
            c.FRSVariant,
            "mixed",
            "FRS as the thesis's results behave: its UNS branch's sign flipped (F = +c_a ż_u,"
            " Groundhook), the one build of docs/study-frs-forensics.md that is worse than"
            " passive in VDV_v on 8 of 8 scenarios with σ_Fz near passive's, as the thesis's FRS",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {
                "crossovers_hz": _CROSS,
                "uns_sign": Param(-1.0, "-", "sign of the UNS branch (−1: F = +c_a ż_u)"),
            },
        ),
        LawSpec(
            "stft-qc",
            c.STFTMixed,
            "mixed",
            "STFT with the IWM quarter car's three crossovers on every corner (as the thesis)",
            ("zs_dot", "zs_ddot", "zu_dot"),
            {"crossovers_hz": _QC_CROSS, **_STFT},
        ),
        LawSpec(
            "sa-sh-2state",
            c.SASkyhook2State,
            "semi-active",
            "Skyhook 2-state (eq. 3.7)",
            ("zs_dot", "stroke_dot"),
        ),
        LawSpec(
            "sa-sh-linear",
            c.SASkyhookLinear,
            "semi-active",
            "Skyhook linear (eq. 3.8)",
            ("zs_dot", "stroke_dot"),
            {"alpha": _ALPHA},
        ),
        LawSpec(
            "sa-sh-add",
            c.SASkyhookADD,
            "semi-active",
            "Skyhook ADD (eq. 3.9)",
            ("zs_ddot", "stroke_dot"),
        ),
        LawSpec(
            "sa-gh-2state",
            c.SAGroundhook2State,
            "semi-active",
            "Groundhook 2-state (3.13)",
            ("zu_dot", "stroke_dot"),
        ),
        LawSpec(
            "sa-gh-linear",
            c.SAGroundhookLinear,
            "semi-active",
            "Groundhook linear (3.14)",
            ("zu_dot", "stroke_dot"),
            {"alpha": _ALPHA},
        ),
        LawSpec(
            "sa-gh-add",
            c.SAGroundhookADD,
            "semi-active",
            "Groundhook ADD (eq. 3.15)",
            ("zu_ddot", "stroke_dot"),
        ),
        LawSpec(
            "sa-hybrid",
            c.SAHybrid,
            "semi-active",
            "hybrid (eqs. 3.16-3.19)",
            ("zs_dot", "zu_dot", "stroke_dot"),
            {"alpha": _ALPHA},
        ),
        LawSpec(
            "sa-mixed-sh-add",
            c.SAMixedSkyhookADD,
            "semi-active",
            "mixed Skyhook-ADD with a frequency-range selector (eq. 4.7)",
            ("zs_dot", "zs_ddot", "stroke_dot"),
            {
                "f_alpha_hz": Param(
                    3.3, "Hz", "selector frequency (a choice: ~ geometric mean of the resonances)"
                )
            },
        ),
    )
}


def law_names() -> list[str]:
    """Every registered CLI name, in registry order."""
    return list(LAWS)


def canonical_law_name(name: str) -> str:
    """The registered name ``name`` means, whatever its case (``UNS`` is ``uns``, as the
    tables print it).

    Raises
    ------
    InputError
        For a name no law has in any case, with the closest registered name if one is
        near (``unz``: did you mean ``uns``?) and the list of all.
    """
    if name in LAWS:
        return name
    folded = {k.lower(): k for k in LAWS}
    if name.lower() in folded:
        return folded[name.lower()]
    import difflib

    close = difflib.get_close_matches(name.lower(), list(folded), n=1, cutoff=0.6)
    hint = f" (did you mean {folded[close[0]]!r}?)" if close else ""
    raise InputError(f"unknown controller {name!r}{hint}; choose one of: {', '.join(LAWS)}")


def get_law(name: str) -> LawSpec:
    """The :class:`LawSpec` of ``name`` (any case); an unknown name is an :class:`InputError`
    (:func:`canonical_law_name`)."""
    return LAWS[canonical_law_name(name)]


def build_controller(name: str, corners: Sequence[QuarterCar], **overrides) -> c.Controller:
    """Build the controller ``name`` for ``corners``, with parameters changed by ``overrides``.

    Raises
    ------
    InputError
        Unknown controller or parameter name.
    """
    name = canonical_law_name(name)
    spec = get_law(name)
    unknown = set(overrides) - set(spec.params)
    if unknown:
        known = ", ".join(spec.params) or "none"
        raise InputError(
            f"controller {name!r}: unknown parameter {sorted(unknown)[0]!r} (parameters: {known})"
        )
    params = {k: p.default for k, p in spec.params.items()}
    params.update(overrides)
    controller = spec.cls(corners, **params)
    controller.name = name  # the one place a registered law is named (frs-qc, not frs)
    return controller
