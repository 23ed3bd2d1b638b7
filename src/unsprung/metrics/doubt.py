"""How far a run's KPIs can be trusted: its doubt, graded ``none`` / ``minor`` / ``major``.

The thesis's models are linear: no wheel leaves the road, no suspension reaches a stop, no
actuator runs out of force. Where a run does any of these, its KPIs depend on what those
models leave out (the stops' and the rim's stiffness, the tyre's behaviour off the ground,
the force limit) and a comparison with the thesis is not like for like. Each check below
reads one run value (``unsprung.metrics.quantities.RUN_CHECKS``) and grades it by the
thresholds of :data:`RULES` (the README's table is :func:`markdown_table`): a wheel in the air
over 0.5 % of the scored time is a minor doubt, over 5 % a major one; one or two stop hits
minor, three or more major; any saturation minor, over 2 % of the corner-time major; any rim
bottoming minor.

A run's doubt is its worst check; its reasons name each check past its minor threshold with
the value (``liftoff_rl=0.345``, ``stop_hits=2``, ``saturation=0.04``). A ratio to the
passive run inherits the passive run's doubt (:func:`ratio_doubt`). Only a major doubt sets
a run's findings apart in the comparison's counts; a minor one is marked and counted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from unsprung.metrics.quantities import CORNER_SUFFIXES

NONE, MINOR, MAJOR = "none", "minor", "major"
LEVELS = (NONE, MINOR, MAJOR)
#: The marks the report's tables give a doubtful run.
MARKS = {NONE: "", MINOR: "†", MAJOR: "⚠"}


@dataclass(frozen=True)
class DoubtRule:
    """One check: its value's key (``{wheel}`` for one per wheel) and its two thresholds.

    A value above ``minor_above`` is a minor doubt, above ``major_above`` a major one.
    """

    key: str
    minor_above: float
    major_above: float
    meaning: str
    share: bool  # a share of time (shown in %) rather than a count
    label: str  # the check in a sentence

    def threshold_text(self, above: float) -> str:
        if not math.isfinite(above):
            return "—"
        return f"> {100 * above:g} %" if self.share else f"> {above:g}"

    def keys(self) -> list[str]:
        """The run values the rule reads (one per wheel for ``{wheel}``)."""
        if "{" not in self.key:
            return [self.key]
        return [self.key.format(wheel=w) for w in CORNER_SUFFIXES]

    def names(self, reason: str) -> bool:
        """Whether ``reason`` (``key=value``) is this rule's."""
        return reason.partition("=")[0] in self.keys()


RULES = (
    DoubtRule("liftoff_{wheel}", minor_above=0.005, major_above=0.05, share=True,
              meaning="share of the scored time the wheel is off the road",
              label="a wheel in the air"),
    DoubtRule("stop_hits", minor_above=0.0, major_above=2.0, share=False,
              meaning="bump- and rebound-stop engagements, four corners", label="stop hits"),
    DoubtRule("saturation", minor_above=0.0, major_above=0.02, share=True,
              meaning="share of corner-time at the actuator's force limit",
              label="actuator saturation"),
    DoubtRule("bottoming_hits", minor_above=0.0, major_above=math.inf, share=False,
              meaning="rim bottoming engagements, four tyres", label="rim bottoming"),
)  # fmt: skip


@dataclass(frozen=True)
class Doubt:
    """A run's doubt: its level and the checks that set it.

    Attributes
    ----------
    level : str
        ``none``, ``minor`` or ``major``.
    reasons : tuple of str
        ``key=value`` of each check past its minor threshold, in :data:`RULES`' order.
    """

    level: str = NONE
    reasons: tuple[str, ...] = ()

    @property
    def major(self) -> bool:
        return self.level == MAJOR

    @property
    def mark(self) -> str:
        """``⚠`` (major), ``†`` (minor) or nothing."""
        return MARKS[self.level]

    @property
    def reasons_text(self) -> str:
        """The reasons as one field (``kpis.csv``, sweep tables): ``; ``-separated."""
        return "; ".join(self.reasons)

    def describe(self) -> str:
        """One line: ``major: liftoff_rl=0.345; stop_hits=2`` (``none`` without a reason)."""
        return f"{self.level}: {self.reasons_text}" if self.reasons else NONE


def _value(values: Mapping, key: str) -> float:
    v = values.get(key)
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        return math.nan  # missing, or a failed run's NaN: no evidence either way
    return float(v)


def assess(values: Mapping) -> Doubt:
    """The doubt of a run (or of the seed mean of runs) from its row of run values."""
    level, reasons = 0, []
    for rule in RULES:
        for key in rule.keys():
            v = _value(values, key)
            if not v > rule.minor_above:  # NaN included
                continue
            level = max(level, 2 if v > rule.major_above else 1)
            reasons.append(f"{key}={v:.3g}")
    return Doubt(LEVELS[level], tuple(reasons))


def worst(*doubts: Doubt) -> Doubt:
    """The worst level of ``doubts`` with all their reasons (each once, in order)."""
    level = max((LEVELS.index(d.level) for d in doubts), default=0)
    reasons = tuple(dict.fromkeys(r for d in doubts for r in d.reasons))
    return Doubt(LEVELS[level], reasons)


def ratio_doubt(law: Mapping, passive: Mapping) -> Doubt:
    """The doubt of a law's KPI over the passive car's: the worse of the two runs', the
    passive run's reasons marked ``passive:``."""
    own, base = assess(law), assess(passive)
    inherited = Doubt(base.level, tuple(f"passive:{r}" for r in base.reasons))
    return worst(own, inherited)


def markdown_table() -> str:
    """The thresholds of :data:`RULES` as the README's Markdown table."""
    lines = ["| check | what it counts | minor | major |", "| --- | --- | --- | --- |"]
    for r in RULES:
        name = r.key.replace("{wheel}", "<wheel>")
        minor, major = r.threshold_text(r.minor_above), r.threshold_text(r.major_above)
        lines.append(f"| `{name}` | {r.meaning} | {minor} | {major} |")
    return "\n".join(lines)


def checks_named(reasons) -> list[str]:
    """The labels of the rules ``reasons`` name, in :data:`RULES`' order, each once."""
    reasons = list(reasons)
    return [rule.label for rule in RULES if any(rule.names(r) for r in reasons)]


def thresholds_text() -> str:
    """The thresholds of :data:`RULES` in one line, major then minor (for the report)."""
    parts = []
    for level, attr in ((MAJOR, "major_above"), (MINOR, "minor_above")):
        each = [f"{r.label} {r.threshold_text(getattr(r, attr))}" for r in RULES
                if math.isfinite(getattr(r, attr))]  # fmt: skip
        parts.append(f"{level}: " + ", ".join(each))
    return "; ".join(parts)
