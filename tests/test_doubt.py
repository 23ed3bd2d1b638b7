"""A run's doubt: the documented thresholds, graded none / minor / major, its reasons with
their values, the worst of several, and a ratio's inheritance of the passive run's doubt."""

import math

import pytest

from unsprung.metrics.doubt import MAJOR, MINOR, NONE, assess, ratio_doubt, worst


@pytest.mark.parametrize(
    ("values", "level"),
    [
        ({}, NONE),
        # a wheel in the air: over 0.5 % of the scored time minor, over 5 % major (strictly)
        ({"liftoff_fl": 0.005}, NONE),
        ({"liftoff_fr": 0.0051}, MINOR),
        ({"liftoff_rl": 0.05}, MINOR),
        ({"liftoff_rr": 0.0501}, MAJOR),
        # one or two stop hits minor, three major
        ({"stop_hits": 1}, MINOR),
        ({"stop_hits": 2}, MINOR),
        ({"stop_hits": 3}, MAJOR),
        ({"stop_hits": 0.25}, MINOR),  # a seed mean: one seed of four hit a stop once
        # any saturation minor, over 2 % of the corner-time major
        ({"saturation": 1e-4}, MINOR),
        ({"saturation": 0.02}, MINOR),
        ({"saturation": 0.021}, MAJOR),
        # rim bottoming: minor however often
        ({"bottoming_hits": 5}, MINOR),
        # no evidence is no doubt: a failed run's NaN, a flag that is not a number
        ({"liftoff_rl": math.nan, "stop_hits": math.nan, "saturation": True}, NONE),
    ],
)
def test_thresholds(values, level):
    assert assess(values).level == level


def test_reasons_name_each_check_with_its_value_and_the_worst_sets_the_level():
    d = assess({"liftoff_rl": 0.345, "liftoff_fl": 0.001, "stop_hits": 2, "saturation": 0.04})
    assert d.level == MAJOR and d.major and d.mark == "⚠"
    # the front-left wheel's 0.1 % is below the minor threshold: no reason
    assert d.reasons == ("liftoff_rl=0.345", "stop_hits=2", "saturation=0.04")
    assert d.describe() == "major: liftoff_rl=0.345; stop_hits=2; saturation=0.04"
    assert assess({"stop_hits": 1}).mark == "†" and assess({}).describe() == "none"


def test_a_ratio_inherits_the_passive_runs_doubt():
    law, passive = {"stop_hits": 1}, {"liftoff_rr": 0.3}
    d = ratio_doubt(law, passive)
    assert d.level == MAJOR
    assert d.reasons == ("stop_hits=1", "passive:liftoff_rr=0.3")
    assert ratio_doubt({}, {}).level == NONE
    assert ratio_doubt({"saturation": 0.5}, {}).level == MAJOR  # the law's own doubt stays
    assert worst().level == NONE and worst(assess(law), assess({})).level == MINOR


def test_a_seed_mean_has_its_own_doubt_not_its_first_seeds():
    from unsprung.study.ensemble import seed_means

    base = {"road": "r", "speed_kmh": 60.0, "controller": "sh", "status": "ok", "error": ""}
    # one seed with a wheel in the air 8 % of the time (major), three with none: the mean
    # share is 2 % (minor)
    rows = [dict(base, seed=s, liftoff_rl=x, doubt=assess({"liftoff_rl": x}).level,
                 doubt_reasons="") for s, x in enumerate((0.08, 0.0, 0.0, 0.0))]  # fmt: skip
    (mean,) = seed_means(rows, ["liftoff_rl"])
    assert mean["liftoff_rl"] == pytest.approx(0.02)
    assert mean["doubt"] == MINOR and mean["doubt_reasons"] == "liftoff_rl=0.02"
