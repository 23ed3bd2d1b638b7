"""scripts/calibration_study.py arranges a sweep's rows for the joint fit: samples keyed by
the unknowns every road has, road-specific unknowns reaching only their roads, one output
per scenario and KPI, per seed. Rows made here from a known truth, so the fit must find it."""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from unsprung.study import joint_fit as jf
from unsprung.study.thesis import COLUMNS, full_car_table

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "calibration_study.py"
spec = importlib.util.spec_from_file_location("calibration_study", SCRIPT)
cs = importlib.util.module_from_spec(spec)
sys.modules["calibration_study"] = cs  # its dataclasses look their module up
spec.loader.exec_module(cs)

UNKNOWNS = (
    jf.Unknown("psd_a_scale", 0.5, 2.0, log=True),
    jf.Unknown("m_u", 40.0, 100.0),
    jf.Unknown("road.surface.features.*.spacing_m", 0.5, 3.0, log=True),
)
ROADS = ("gerotek_parallel_corrugations", "gerotek_fatigue")
TRUTH = np.array([0.4, -0.3, 0.5])  # unit coordinates where ours = the thesis
#: d y_k / d u per KPI: independent directions, spacing only where the road has it
SLOPES = {"a_peak": (1.0, 0.2, 0.5), "vdv_v": (0.3, 1.0, -0.4), "vdv_ms": (0.6, -0.5, 1.0),
          "sigma_fz": (-0.2, 0.7, 0.3)}  # fmt: skip


def _rows(n_samples=30, seeds=(1, 2)):
    rng = np.random.default_rng(0)
    rows = []
    for _ in range(n_samples):
        u = rng.uniform(-1.0, 1.0, 3)
        values = {unk.name: unk.value(v) for unk, v in zip(UNKNOWNS, u, strict=True)}
        for road in ROADS:
            for speed in (10, 60):
                nominal = full_car_table(road, speed)[1]["Nominal"]
                for seed in seeds:
                    row = {"road": road, "speed_kmh": float(speed), "seed": seed,
                           "controller": "passive", "status": "ok", **values}  # fmt: skip
                    if road == "gerotek_fatigue":
                        row["road.surface.features.*.spacing_m"] = None
                    for k, slope in SLOPES.items():
                        reach = (1, 1, road != "gerotek_fatigue")
                        y = sum(
                            s * r * (a - b)
                            for s, r, a, b in zip(slope, reach, u, TRUTH, strict=True)
                        )
                        noise = 0.01 * (seed - 1.5)  # the seeds scatter about the truth
                        row[k] = nominal[COLUMNS.index(k)] * math.exp(y + noise)
                    rows.append(row)
    return rows


def test_rows_are_arranged_per_sample_seed_and_scenario():
    rows = _rows()
    rows[5]["status"] = "failed"  # one run did not run: its output alone is missing
    data = cs.arrange(rows, UNKNOWNS)
    assert data.u.shape == (30, 3) and data.y_seeds.shape == (2, 30, 16)
    assert data.seeds == (1, 2) and data.runs == len(rows) and data.failed == 1
    assert np.isnan(data.y_seeds).sum() == 4  # the failed run's four KPIs
    fatigue = [k for k, o in enumerate(data.outputs) if o[0] == "gerotek_fatigue"]
    corrugations = [k for k, o in enumerate(data.outputs) if o[0] != "gerotek_fatigue"]
    assert not data.reach[fatigue, 2].any() and data.reach[corrugations, 2].all()
    assert data.reach[:, :2].all()
    # the seeds' mean of the ratios, not of their logs: ln((e^-0.005 + e^0.005) / 2) ≈ 1.25e-5
    ok = np.isfinite(data.y).all(axis=1)
    resid = data.y_seeds.mean(axis=0)[ok] - data.y[ok]
    assert np.allclose(resid, -np.log(np.cosh(0.005)), atol=1e-12)
    assert data.at(10).size == 8 and all(data.outputs[k][1] == 60 for k in data.at(60))


def test_the_fit_on_the_arranged_rows_finds_the_truth_and_each_speed_alone_too():
    data = cs.arrange(_rows(), UNKNOWNS)
    s = jf.fit_surrogates(data.u, data.y, data.reach)
    fit = jf.minimise(s, np.arange(len(data.outputs)))
    np.testing.assert_allclose(fit.u, TRUTH, atol=1e-3)
    for speed in (10, 60):
        alone = jf.minimise(s, data.at(speed))
        np.testing.assert_allclose(alone.u, TRUTH, atol=1e-3)
    # the calibration written from a fit: 4 significant digits in the fields' own units
    assert UNKNOWNS[1].value(fit.u[1]) == pytest.approx(70.0 - 0.3 * 30.0, abs=0.05)
