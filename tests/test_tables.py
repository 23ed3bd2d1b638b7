"""The shared table writers: CSV as kpis.csv, sweep tables and the quarter-car study write it,
and the largest differences between two studies' rows (scripts/kpi_diff.py, solver_check.py)."""

import csv
import io
import math

import pytest

from unsprung.study.columns import largest_differences
from unsprung.tables import csv_text


def test_csv_text_of_dicts_and_sequences():
    text = csv_text(["a", "b", "c"], [{"a": 1 / 3, "c": "x", "extra": 9}, (None, 2, 0.5)])
    assert text == "a,b,c\n0.33333333,,x\n,2,0.5\n"  # 8 significant digits, None and missing empty
    assert csv_text(["v"], [(1 / 3,)], ".3g") == "v\n0.333\n"
    # a text cell with a comma is quoted, so the file reads back as written
    rows = list(csv.reader(io.StringIO(csv_text(["e"], [{"e": "failed: a, b"}]))))
    assert rows == [["e"], ["failed: a, b"]]


def _row(**values):
    base = {"road": "r", "seed": 1, "speed_kmh": 10.0, "controller": "sh", "vehicle": "iwm"}
    return {**base, **values}


def test_largest_differences_are_relative_to_the_larger_and_skip_timings():
    a = [_row(a_peak=1.0, vdv_v=2.0, sigma_fz=math.nan, wall_time_s=1.0), _row(seed=2, a_peak=2.0)]
    b = [_row(a_peak=1.1, vdv_v=2.0, sigma_fz=math.nan, wall_time_s=9.0), _row(seed=2, a_peak=4.0)]
    worst = largest_differences(a, b)
    # relative to the larger of the two, whichever study it is in: |2 − 4| / 4
    assert worst["a_peak"] == (pytest.approx(0.5), ("r", 2, 10.0, "sh", "iwm"))
    assert worst["vdv_v"][0] == 0.0 and worst["sigma_fz"][0] == 0.0  # equal, and NaN on both
    assert "wall_time_s" not in worst
    b[0]["vdv_v"] = math.nan  # a value lost on one side only
    assert largest_differences(a, b)["vdv_v"][0] == math.inf


def test_largest_differences_refuse_two_different_studies():
    with pytest.raises(ValueError, match="differ in their runs"):
        largest_differences([_row(a_peak=1.0)], [_row(seed=3, a_peak=1.0)])


class _Run:
    """What RunResult.of_run reads of a finished car.trace.Run."""

    def __init__(self, kpis, error=None):
        self.road, self.speed_kmh, self.controller, self.vehicle = "r", 60.0, "uns", "iwm"
        self.kpis, self.error, self.ok, self.wall_time_s = kpis, error, error is None, 2.5


def test_a_run_result_is_its_kpis_csv_row():
    from unsprung.study.columns import CSV_COLUMNS, RunResult

    ok = RunResult.of_run(_Run({"vdv_v": 1.5, "liftoff_rl": 0.2, "stop_hits": 3}), seed=7)
    assert ok.ok and ok.status == "ok" and ok["error"] == "" and ok["seed"] == 7
    assert list(ok.row()) == list(CSV_COLUMNS) == list(ok)  # kpis.csv's order
    assert csv_text(["seed", "vdv_v"], [ok]) == "seed,vdv_v\n7,1.5\n"  # read by column
    assert ok["vdv_v"] == 1.5 and math.isnan(ok["a_peak"])  # a value the run lacks is NaN
    assert ok.doubt.level == "major"
    assert ok.doubt.reasons == ("liftoff_rl=0.2", "stop_hits=3")
    assert ok["doubt"] == "major" and ok["doubt_reasons"] == "liftoff_rl=0.2; stop_hits=3"
    failed = RunResult.of_run(_Run({}, error="wheel fl off the ground"), seed=None)
    assert failed.status == "failed" and failed["error"] == "wheel fl off the ground"
    assert math.isnan(failed["vdv_v"]) and failed["wall_time_s"] == 2.5  # its time, no KPIs
    assert dict(failed)["status"] == "failed"
