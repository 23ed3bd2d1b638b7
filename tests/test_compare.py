"""The comparison: SH/UNS/mixed KPIs against the physics and the thesis, and its outputs."""

import csv
import json

import numpy as np
import pytest

from unsprung.car.simulate import SimConfig, simulate_batch
from unsprung.cli import main
from unsprung.road import Road
from unsprung.study.compare import CompareSettings, run_compare


@pytest.fixture(scope="module")
def iso_c_60():
    # ISO 8608 class C, 200 m at 60 km/h: a broadband road on which the tyres stay on the
    # ground (< 0.5 % of the time off), the regime the thesis's linear reasoning is about
    runs = simulate_batch("iso8608_c", 60.0, ["passive", "sh", "uns", "stft"])
    return {r.controller: r.kpis for r in runs}


def test_sh_and_uns_improve_comfort_uns_costs_road_holding(iso_c_60):
    # Margins from the measured spread: over three 45 m windows of this road SH read
    # 0.975–0.996 of passive VDV_v, UNS 0.81–0.85, and UNS's σ_Fz exceeded SH's by 3.2–4.3 %
    # (full road: SH 0.989, UNS 0.824, σ_Fz +4.6 %). The bounds below sit inside that.
    k = iso_c_60
    assert k["sh"]["vdv_v"] < k["passive"]["vdv_v"]
    assert k["uns"]["vdv_v"] < 0.9 * k["passive"]["vdv_v"]
    assert k["uns"]["sigma_fz"] > 1.01 * k["sh"]["sigma_fz"]


def test_stft_lies_between_its_governing_models(iso_c_60):
    # measured: STFT VDV_v 0.87 of passive between UNS 0.82 and SH 0.99; σ_Fz 1.2 % below UNS
    # (2.3–3.0 % over the three windows); the bound allows half a percent
    k = iso_c_60
    assert k["uns"]["vdv_v"] <= k["stft"]["vdv_v"] <= k["sh"]["vdv_v"]
    assert k["stft"]["sigma_fz"] < 0.995 * k["uns"]["sigma_fz"]


def test_sh_and_uns_lower_vdv_on_the_fatigue_road_at_60():
    # SH and UNS both beat passive here in the thesis; with the tyres off the ground up to 38 % of
    # the time here the margins are small (measured: SH 0.89, UNS 0.98 of passive), so only the sign
    # is held
    runs = simulate_batch("gerotek_fatigue", 60.0, ["passive", "sh", "uns"])
    k = {r.controller: r.kpis for r in runs}
    assert k["sh"]["vdv_v"] < k["passive"]["vdv_v"]
    assert k["uns"]["vdv_v"] < k["passive"]["vdv_v"]


def _sine_road(wavelength_m, amplitude_m=0.01, length_m=70.0):
    dx = 0.02
    x = np.arange(0.0, 20.0 + length_m + 10.0 + dx / 2, dx)
    y = np.arange(-2.0, 2.0001, 0.02)
    s = x - 20.0
    ramp = np.clip(s / 2.0, 0.0, 1.0)  # 2 m fade-in, no step
    p = np.where(
        (s >= 0) & (s <= length_m), amplitude_m * np.sin(2 * np.pi * s / wavelength_m) * ramp, 0.0
    )
    return Road(
        "sine",
        "single-frequency road",
        x,
        y,
        np.broadcast_to(p, (y.size, x.size)).copy(),
        20.0,
        20.0,
        20.0 + length_m,
    )


@pytest.mark.parametrize("f_hz,expect_uns", [(1.0, False), (4.0, True)])
def test_stft_selects_sh_below_f1_and_uns_above(f_hz, expect_uns):
    # the full car's corners cross once (front ≈ 1.6 Hz, rear ≈ 2.2 Hz): below that SH is the
    # better law, above it UNS. At 36 km/h a 10 m wave is 1 Hz, a 2.5 m wave 4 Hz.
    (run,) = simulate_batch(_sine_road(10.0 / f_hz), 36.0, ["stft"], config=SimConfig(settle_s=1.0))
    tr = run.trace
    sl = tr.scored
    assert np.all(np.isfinite(run.crossovers_hz[:, 0]))
    assert np.all(run.crossovers_hz[:, 0] > 1.0) and np.all(run.crossovers_hz[:, 0] < 4.0)
    after = tr.t[sl] > tr.t[sl][0] + 2.5  # the 2 s window has filled with the sine
    uns_share = tr.mode[sl][after].mean(axis=0)  # mode 1 is UNS
    share = uns_share if expect_uns else 1.0 - uns_share
    assert np.all(share >= 0.9), uns_share


def _small_road_toml(tmp_path):
    path = tmp_path / "short_c.toml"
    path.write_text(
        'name = "short_c"\ndescription = "20 m of ISO C"\nlength_m = 20.0\nwidth_m = 4.0\n'
        "seed = 7\nlead_in_m = 10.0\ntaper_m = 2.0\nrun_out_m = 6.0\n"
        '[surface.iso8608]\nclass = "C"\n'
    )
    return path


def test_compare_writes_every_output(tmp_path, capsys):
    road = _small_road_toml(tmp_path)
    out = tmp_path / "out"
    argv = [
        "compare",
        "--roads",
        str(road),
        "--speeds",
        "60",
        "--controllers",
        "passive",
        "sh",
        "stft",
        "--out",
        str(out),
        "--no-rrd",
    ]
    assert main(argv) == 0
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [r["controller"] for r in rows] == ["passive", "sh", "stft"]
    assert all(r["status"] == "ok" and float(r["vdv_v"]) > 0 for r in rows)
    assert {"sigma_fz_fl", "e_c_rr", "speed_max_error_1s_kmh"} <= set(rows[0])
    doc = json.loads((out / "results.json").read_text())
    assert doc["versions"]["mujoco"] and doc["settings"]["speeds_kmh"] == [60.0]
    assert len(doc["rows"]) == 3
    assert doc["findings"] == []  # no thesis table for this road
    assert {"stop_hits", "overtravel_max_m", "liftoff_rl"} <= set(rows[0])
    summary = (out / "summary.md").read_text()
    assert "short_c, 60 km/h" in summary and "| STFT |" in summary
    # each run's wheels-in-the-air shares and stop counts, as the CSV has them
    for r in rows:
        shares = " | ".join(
            f"{100 * float(r[f'liftoff_{w}']):.1f}" for w in ("fl", "fr", "rl", "rr")
        )
        assert f"| {r['controller']} | {shares} | {r['stop_hits']} |" in summary
    assert (out / "fig_short_c_60.png").stat().st_size > 1000
    assert "3 runs (0 failed)" in capsys.readouterr().out


def test_compare_checks_every_name_before_the_first_run(tmp_path, capsys):
    out = tmp_path / "never"
    argv = [
        "compare",
        "--roads",
        "gerotek_fatigue",
        "--speeds",
        "60",
        "--controllers",
        "passive",
        "skyhook",
        "--out",
        str(out),
    ]
    assert main(argv) == 2
    assert "skyhook" in capsys.readouterr().err
    assert not out.exists()
    assert main(["compare", "--roads", "gerotek_fatigue", "nowhere", "--out", str(out)]) == 2
    assert not out.exists()


def test_jobs_option_reaches_the_comparison_and_the_study(monkeypatch, capsys):
    # the options are passed on (a review found --jobs parsed and then dropped), and a
    # count below one is refused before any work
    import unsprung.study.compare
    import unsprung.study.quarter

    seen = {}

    def fake_compare(settings, progress=None):
        seen["compare"] = settings.jobs
        raise SystemExit(0)

    def fake_study(out, progress=print, jobs=None):
        seen["study"] = jobs
        return {}

    monkeypatch.setattr(unsprung.study.compare, "run_compare", fake_compare)
    monkeypatch.setattr(unsprung.study.quarter, "run_study", fake_study)
    with pytest.raises(SystemExit):
        main(["compare", "--jobs", "1", "--no-rrd"])
    main(["qc", "study", "--jobs", "3", "--out", "unused"])
    assert seen == {"compare": 1, "study": 3}
    for argv in (["compare", "--jobs", "0"], ["qc", "study", "--jobs", "-2"]):
        assert main(argv) == 2
        assert "--jobs must be at least 1" in capsys.readouterr().err


def test_a_failed_run_is_reported_and_the_others_go_on(tmp_path):
    from unsprung.control.controllers import Controller

    class NotANumber(Controller):
        name = "nan"

        def force(self, s):
            return np.full_like(s.zs_dot, np.nan)

    out = tmp_path / "o"
    # a class defined in a test does not pickle into a worker process: run in this one
    settings = CompareSettings(
        roads=["flat"],
        speeds=[36.0],
        controllers=["passive", NotANumber, "sh"],
        out=out,
        rrd=False,
        jobs=1,
    )
    result = run_compare(settings)
    status = {r["controller"]: r for r in result.rows}
    assert status["passive"]["status"] == "ok" and status["sh"]["status"] == "ok"
    assert status["nan"]["status"] == "failed" and "t =" in status["nan"]["error"]
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert "nan failed" in (out / "summary.md").read_text()
