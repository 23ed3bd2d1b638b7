"""Seed ensembles: the interval arithmetic, the three verdicts, and ``compare --seeds``."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from unsprung.cli import main
from unsprung.study.ensemble import Interval, interval, paired_ratios, seed_means, verdict
from unsprung.study.report.summary import findings


def test_interval_is_student_t_over_seeds():
    iv = interval([1.0, 2.0, 3.0])
    # mean 2, s = 1, n = 3: half width t(0.975, 2)·1/√3 with t = 4.3027 (printed t tables)
    assert iv.mean == 2.0 and iv.n == 3
    assert iv.high - 2.0 == pytest.approx(4.302653 / math.sqrt(3), rel=1e-6)
    assert iv.low == pytest.approx(4.0 - iv.high)
    one = interval([0.9])
    assert (one.low, one.mean, one.high) == (0.9, 0.9, 0.9)
    assert interval([math.nan, 1.0]).n == 1  # failed seeds are left out


@pytest.mark.parametrize(
    ("thesis_better", "low", "high", "expected"),
    [
        (True, 0.8, 0.95, "reproduced"),
        (True, 1.02, 1.1, "contradicted"),
        (False, 1.02, 1.1, "reproduced"),
        (False, 0.8, 0.95, "contradicted"),
        (True, 0.95, 1.05, "undecided"),
        (False, 0.95, 1.05, "undecided"),
    ],
)
def test_verdicts(thesis_better, low, high, expected):
    assert verdict(thesis_better, Interval((low + high) / 2, low, high, 8)) == expected


def test_ratios_are_paired_by_seed():
    rows = [
        {"road": "r", "speed_kmh": 60, "controller": c, "seed": s, "status": "ok", "vdv_v": v}
        for c, s, v in [("passive", 1, 2.0), ("passive", 2, 4.0), ("uns", 1, 1.0), ("uns", 2, 3.0)]
    ]
    iv = paired_ratios(rows, ["vdv_v"])[("r", 60, "uns")]["vdv_v"]
    # per seed 0.5 and 0.75: mean 0.625 (unpaired, the ratio of means would be 4/6 = 0.667)
    assert iv.mean == pytest.approx(0.625) and iv.n == 2
    means = {r["controller"]: r for r in seed_means(rows, ["vdv_v"])}
    assert means["passive"]["vdv_v"] == 3.0 and means["uns"]["n_seeds"] == 2


def test_a_finding_inside_its_interval_is_undecided_not_counted():
    cols = (10.0, 1.0, 1.0, 1.0, 5.0)  # a_peak, vdv_v, vdv_ms, sigma_fz, e_c
    ours = {"Nominal": cols, "UNS": (9.0, 0.99, 1.1, 1.2, 5.0)}
    theirs = {"Nominal": cols, "UNS": (9.0, 0.9, 0.9, 0.9, 5.0)}  # better in all four
    wide = {"uns": {"vdv_v": Interval(0.99, 0.97, 1.01, 8)}}
    found = {f["kpi"]: f for f in findings(ours, theirs, wide)}
    assert found["vdv_v"]["verdict"] == "undecided" and not found["vdv_v"]["agree"]
    assert found["a_peak"]["verdict"] == "reproduced"  # no interval given: the single ratio
    assert found["sigma_fz"]["verdict"] == "contradicted"


ROAD = (
    'name = "short_c"\ndescription = "20 m of ISO C"\nlength_m = 20.0\nwidth_m = 4.0\n'
    "seed = 7\nlead_in_m = 10.0\ntaper_m = 2.0\nrun_out_m = 6.0\n"
    '[surface.iso8608]\nclass = "C"\n'
)


def test_compare_with_seeds_runs_every_controller_on_the_same_seeds(tmp_path, capsys):
    road = tmp_path / "short_c.toml"
    road.write_text(ROAD)
    out = tmp_path / "out"
    argv = ["compare", "--roads", str(road), "--speeds", "60", "--controllers", "passive",
            "uns", "--seeds", "3", "--out", str(out), "--jobs", "1"]  # fmt: skip
    assert main(argv) == 0
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [(r["controller"], r["seed"]) for r in rows] == [
        ("passive", "7"), ("passive", "8"), ("passive", "9"),
        ("uns", "7"), ("uns", "8"), ("uns", "9"),
    ]  # fmt: skip
    vdv = {(r["controller"], r["seed"]): float(r["vdv_v"]) for r in rows}
    assert len({vdv[("passive", s)] for s in "789"}) == 3  # three different roads
    ratios = [vdv[("uns", s)] / vdv[("passive", s)] for s in "789"]
    summary = (out / "summary.md").read_text()
    assert "short_c, 60 km/h (3 seeds)" in summary
    mean = sum(ratios) / 3
    assert f"| UNS | {mean:.4g}" not in summary  # with seeds the cell is an interval
    assert f"{mean:.3f} [" in summary
    # recordings of the first seed only
    assert sorted(p.name for p in (out / "runs").glob("*.rrd")) == [
        "short_c_60_passive.rrd",
        "short_c_60_uns.rrd",
    ]
    assert "6 runs (0 failed)" in capsys.readouterr().out


def test_bad_seed_count_is_one_line(capsys):
    assert main(["compare", "--seeds", "0"]) == 2
    err = capsys.readouterr().err
    assert "--seeds must be in [1, 100]" in err and len(err.strip().splitlines()) == 1


def test_a_calibration_changes_roads_and_car_as_its_file_says(tmp_path, monkeypatch):
    import json

    import unsprung.study.compare as compare
    from unsprung.car.config import SimConfig
    from unsprung.car.simulate import Case, simulate_cases
    from unsprung.road.variant import RoadVariant

    road = tmp_path / "rough.toml"
    road.write_text(
        'name = "rough"\ndescription = "20 m"\nlength_m = 20.0\nwidth_m = 4.0\nseed = 7\n'
        "lead_in_m = 10.0\ntaper_m = 2.0\nrun_out_m = 6.0\n"
        "[surface.roughness]\nA_m3 = 3.0e-5\nn = 2.5\nband_cpm = [0.1, 20.0]\n"
    )
    cal = {
        "psd_convention": "two-sided-cpm",
        "road": {"surface.roughness.band_cpm": [0.2, 20.0], "surface.features.*.spacing_m": 1.5},
        "vehicle": {"m_u": 40.0},
        "tyre": "enveloping",
        "envelope_scale": 1.5,
        "psd_a_scale": 0.5,
        "psd_n_offset": 0.3,
    }
    monkeypatch.setattr(compare, "calibration", lambda name: cal if name else {})
    out = tmp_path / "out"
    settings = compare.CompareSettings(
        roads=[str(road)], speeds=[60.0], controllers=["passive"], out=out, rrd=False,
        jobs=1, calibration="thesis",
    )  # fmt: skip
    (row,) = compare.run_compare(settings).rows
    # the same run built by hand: the road with the applicable changes (no features here, so
    # no spacing; A × 2 × 0.5, n + 0.3), 40 kg corners, the tyre's envelope 1.5 × as long
    variant = RoadVariant(str(road), None, 1.0, "two-sided-cpm",
                          (("surface.roughness.band_cpm", (0.2, 20.0)),), 0.5, 0.3)  # fmt: skip
    assert (variant.spec().roughness.A_m3, variant.spec().roughness.n) == (3.0e-5, 2.8)
    (alone,) = simulate_cases(
        [Case(variant.load(), 60.0, "passive")], "iwm", SimConfig(envelope_scale=1.5),
        vehicle_params={"m_u": 40.0},
    )  # fmt: skip
    assert row["vdv_v"] == pytest.approx(alone.kpis["vdv_v"], rel=1e-9)
    plain = compare.run_compare(
        compare.CompareSettings(**{**settings.__dict__, "calibration": None, "out": tmp_path / "p"})
    ).rows[0]
    assert abs(plain["vdv_v"] / row["vdv_v"] - 1) > 0.01
    doc = json.loads((out / "results.json").read_text())
    assert doc["settings"]["calibration"]["vehicle"] == {"m_u": 40.0}
    assert "calibration thesis" in (out / "summary.md").read_text()


def test_an_unknown_calibration_is_refused():
    from unsprung.errors import InputError
    from unsprung.study.compare import calibration

    with pytest.raises(InputError, match="unknown calibration 'best'"):
        calibration("best")


@pytest.mark.parametrize("name", ["thesis", "joint"])
def test_a_bundled_calibration_holds_only_what_compare_applies_and_every_value_is_valid(name):
    from unsprung.car.config import SimConfig
    from unsprung.car.vehicle import check_vehicle_params
    from unsprung.road.variant import RoadVariant, applicable
    from unsprung.study.calibration import calibration
    from unsprung.study.thesis import DEFAULT_ROADS

    cal = calibration(name)
    known = {"psd_convention", "psd_a_scale", "psd_n_offset", "tyre", "envelope_scale", "road",
             "vehicle", "source"}  # fmt: skip
    assert set(cal) <= known, set(cal) - known  # a misspelt key would be ignored silently
    assert (Path(__file__).resolve().parents[1] / cal["source"]).is_file()
    check_vehicle_params(cal.get("vehicle", {}))
    SimConfig(tyre=cal.get("tyre", "enveloping"), envelope_scale=cal.get("envelope_scale", 1.0))
    for road in DEFAULT_ROADS:  # every road builds under it (spec only: no grid)
        changes = applicable(road, tuple(cal.get("road", {}).items()))
        RoadVariant(road, None, 1.0, cal.get("psd_convention", "one-sided-cpm"), changes,
                    cal.get("psd_a_scale", 1.0), cal.get("psd_n_offset", 0.0)).spec()  # fmt: skip
    # every road field reaches a default road
    reached = {k for road in DEFAULT_ROADS for k, _ in applicable(road, tuple(cal["road"].items()))}
    assert reached == set(cal.get("road", {}))
