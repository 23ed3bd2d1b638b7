"""``unsprung metrics``: the scoring command and its input validation."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from unsprung.cli import main
from unsprung.metrics.weighting import WV, get_weighting
from unsprung.resources import example_record

REPO = Path(__file__).resolve().parents[1]


def _write_csv(path, t, a, header="t,a_z"):
    with open(path, "w") as fh:
        fh.write(header + "\n")
        for ti, ai in zip(t, a, strict=True):
            fh.write(f"{ti:.6f},{ai:.9f}\n")
    return path


def _run_json(capsys, *argv):
    assert main(["metrics", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    return json.loads(out)


def test_sine_against_continuous_wv_reference(tmp_path, capsys):
    """A 5 Hz, 1 m/s² sine at 1 kHz for 10 s against the continuous Wv filter."""
    fs, f, duration = 1000.0, 5.0, 10.0
    t = np.arange(int(duration * fs)) / fs
    a = np.sin(2 * np.pi * f * t)
    result = _run_json(capsys, str(_write_csv(tmp_path / "sine.csv", t, a)))
    # Reference: scipy's continuous-time lsim of Wv (eq. 2.13) on a 20x finer grid, the
    # same record including its start-up transient, VDV by the rectangle rule.
    t_fine = np.arange(int(duration * fs * 20)) / (fs * 20)
    _, y, _ = signal.lsim((WV.num, WV.den), np.sin(2 * np.pi * f * t_fine), t_fine)
    vdv_ref = (np.sum(y**4) / (fs * 20)) ** 0.25
    assert result["vdv_v"] == pytest.approx(vdv_ref, rel=0.01)
    assert result["aw_v"] == pytest.approx(np.sqrt(np.mean(y**2)), rel=0.01)
    assert set(result) == {
        "a_peak",
        "vdv_v",
        "vdv_ms",
        "msdv",
        "aw_v",
        "duration_s",
        "fs_hz",
        "weighting",
    }
    assert result["fs_hz"] == pytest.approx(1000.0)
    assert result["duration_s"] == pytest.approx(10.0)
    assert result["a_peak"] == pytest.approx(1.0, abs=1e-6)
    assert result["weighting"] == "zuo-nayfeh"


def test_iso_weighting_option(tmp_path, capsys):
    fs = 1000.0
    t = np.arange(20000) / fs
    a = np.sin(2 * np.pi * 6.3 * t)
    path = str(_write_csv(tmp_path / "s.csv", t, a))
    zn = _run_json(capsys, path)
    iso = _run_json(capsys, path, "--weighting", "iso")
    assert iso["weighting"] == "iso"
    # Wv is within 0.5 dB (6 %) of Wk at 6.3 Hz, so the two comfort doses agree that well
    assert iso["vdv_v"] == pytest.approx(zn["vdv_v"], rel=0.06)


def test_column_selection_and_table(tmp_path, capsys):
    fs = 200.0
    t = np.arange(400) / fs
    path = tmp_path / "two.csv"
    with open(path, "w") as fh:
        fh.write("time,x,z\n")
        for ti in t:
            fh.write(f"{ti:.5f},0.0,{np.sin(2 * np.pi * 2 * ti):.6f}\n")
    r = _run_json(capsys, str(path), "--time-column", "time", "--column", "z")
    assert r["a_peak"] == pytest.approx(1.0, abs=1e-3)
    r0 = _run_json(capsys, str(path), "--time-column", "time")
    assert r0["a_peak"] == 0.0  # default column: the first non-time column, x
    assert main(["metrics", str(path), "--time-column", "time", "--column", "z"]) == 0
    assert "vdv_v" in capsys.readouterr().out


def test_example_record_scores_as_its_spectrum_predicts(capsys):
    # The bundled record (scripts/make_example_record.py) is the linear Table 3.2 quarter
    # car at 60 km/h on ISO 8608 class C (G(φ0) = 256e-6 m³), as a sum of cosines over
    # 0.01–10 cycles/m. Its weighted RMS is predicted by ∫|Wv·H|² G df from the closed-form
    # acceleration FRF; for a Gaussian signal E[a⁴] = 3σ⁴, so VDV ≈ σ (3T)^¼. Over twelve
    # phase seeds the 20 s records scatter about these predictions by 2.2 % (aw) and 3.0 %
    # (VDV) at 1σ with no bias, so 3σ bounds are 7 % and 9 %.
    r = _run_json(capsys, str(example_record()))
    m_s, m_u, k_s, c_s, k_t, v = 480.0, 100.0, 30e3, 1200.0, 300e3, 60 / 3.6
    phi = np.linspace(0.01, 10.0, 4000)
    amp2 = 2 * 256e-6 * (phi / 0.1) ** -2 * (phi[1] - phi[0])  # cosine amplitudes², m²
    s = 2j * np.pi * v * phi
    p = c_s * s + k_s
    h_acc = s**2 * k_t * p / ((m_s * s**2 + p) * (m_u * s**2 + p + k_t) - p**2)
    wv = get_weighting("wv").magnitude(v * phi)
    aw = np.sqrt(np.sum(np.abs(wv * h_acc) ** 2 * amp2 / 2))
    assert r["aw_v"] == pytest.approx(aw, rel=0.07)
    assert r["vdv_v"] == pytest.approx(aw * (3 * r["duration_s"]) ** 0.25, rel=0.09)


def _error(capsys, *argv):
    status = main(["metrics", *argv])
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert len(err.splitlines()) == 1, err
    return err


def test_bad_inputs_give_one_line_errors(tmp_path, capsys):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    assert "empty" in _error(capsys, str(empty))

    fs = 1000.0
    t = np.arange(2500) / fs  # 2.5 s: long enough to be scored
    good = _write_csv(tmp_path / "good.csv", t, np.zeros_like(t))
    err = _error(capsys, str(good), "--column", "acc")
    assert "good.csv" in err and "'acc'" in err
    err = _error(capsys, str(good), "--time-column", "time")
    assert "'time'" in err

    lines = good.read_text().splitlines()
    lines[11] = lines[11].split(",")[0] + ",nan"
    nan = tmp_path / "nan.csv"
    nan.write_text("\n".join(lines) + "\n")
    err = _error(capsys, str(nan))
    assert "nan.csv" in err and "line 12" in err and "'a_z'" in err

    lines = good.read_text().splitlines()
    lines[20], lines[21] = lines[21], lines[20]
    back = tmp_path / "back.csv"
    back.write_text("\n".join(lines) + "\n")
    err = _error(capsys, str(back))
    assert "line 22" in err and "'t'" in err and "increase" in err

    gap = _write_csv(tmp_path / "gap.csv", np.delete(t, 30), np.zeros(t.size - 1))
    err = _error(capsys, str(gap))
    assert "non-uniform" in err and "line 32" in err  # t[30] dropped: data row 30 is line 32

    slow_t = np.arange(50) / 50.0
    slow = _write_csv(tmp_path / "slow.csv", slow_t, np.zeros(50))
    err = _error(capsys, str(slow))
    assert "slow.csv" in err and "50 Hz" in err

    lines = good.read_text().splitlines()
    lines[40] += ",2"  # one field more than the header: which column is it?
    extra = tmp_path / "extra.csv"
    extra.write_text("\n".join(lines) + "\n")
    err = _error(capsys, str(extra))
    assert "line 41" in err and "3 fields" in err and "header has 2" in err

    short = _write_csv(tmp_path / "short.csv", t[:1999], np.zeros(1999))  # 1.999 s
    err = _error(capsys, str(short))
    assert "short.csv" in err and "1.999 s long" in err

    separators = tmp_path / "separators.csv"
    separators.write_text(",,\n,\n")  # no header: every line blank but for commas
    assert "no header row" in _error(capsys, str(separators))

    text = tmp_path / "text.csv"
    text.write_text("t,a\n0.0,1\n0.001,abc\n")
    assert "line 3" in _error(capsys, str(text))

    assert "no such file" in _error(capsys, str(tmp_path / "missing.csv"))

    binary = tmp_path / "bin.csv"
    binary.write_bytes(b"t,a\n0,\xff\xfe\n")
    assert "UTF-8" in _error(capsys, str(binary))


def test_cli_bad_input_has_no_traceback(tmp_path):
    empty = tmp_path / "e.csv"
    empty.write_text("t,a\n")
    proc = subprocess.run(
        [sys.executable, "-m", "unsprung", "metrics", str(empty)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1
    bad_arg = subprocess.run(
        [sys.executable, "-m", "unsprung", "metrics", str(empty), "--weighting", "x"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad_arg.returncode == 2 and bad_arg.stderr.count("\n") == 1


def test_iso_weighting_option_scores_with_iso_2631_table_values(tmp_path, capsys):
    """``--weighting iso`` against ISO 2631-1 Table 3 literals, where the fits differ.

    80 Hz: Wk factor 0.132 (Wv gives 0.173); 1 Hz: Wf factor 0.0235 (Wms gives 0.0263). The
    table has three digits (±0.4 % at 0.132, ±0.2 % at 0.0235) and the digital weighting is
    within 1 % of the continuous filter up to 200 Hz at 1 kHz: 2 % bounds both, the
    fits are 31 % and 12 % away.
    """
    fs = 1000.0
    t = np.arange(int(20 * fs)) / fs
    a = np.sin(2 * np.pi * 80.0 * t)
    iso = _run_json(capsys, str(_write_csv(tmp_path / "80.csv", t, a)), "--weighting", "iso")
    assert iso["aw_v"] == pytest.approx(0.132 / np.sqrt(2), rel=0.02)
    # 1 Hz over 200 s, faded in over 50 s (sin²): a sudden start would ring Wf's 0.16 Hz
    # peak, 43 × its gain at 1 Hz; with a slow envelope MSDV² = |W|²·∫env² dt / 2
    fs = 100.0
    t = np.arange(int(200 * fs)) / fs
    env = np.where(t < 50.0, np.sin(0.5 * np.pi * t / 50.0) ** 2, 1.0)
    a = env * np.sin(2 * np.pi * 1.0 * t)
    iso = _run_json(capsys, str(_write_csv(tmp_path / "1.csv", t, a)), "--weighting", "iso")
    assert iso["msdv"] == pytest.approx(0.0235 * np.sqrt(np.sum(env**2) / fs / 2), rel=0.02)


@pytest.fixture(scope="module")
def fatigue_trace(tmp_path_factory):
    """``run --trace --json`` of SH on fatigue at 60 km/h: the trace file, what run printed
    as JSON and on stderr."""
    import contextlib
    import io

    trace = tmp_path_factory.mktemp("trace") / "t.csv"
    argv = ["run", "--road", "gerotek_fatigue", "--speed", "60", "--controller", "sh",
            "--trace", str(trace), "--json"]  # fmt: skip
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        assert main(argv) == 0
    return trace, json.loads(out.getvalue()), err.getvalue()


def test_a_run_trace_scores_as_the_run_did(fatigue_trace, tmp_path, capsys):
    # run --trace's own file, read back by metrics: the time column t_s is found by itself,
    # --scored scores the rows run scored, the weightings run in over the rows before, and
    # the thesis's metrics come out as run printed them (both from the same single-precision
    # a_z; the trace keeps 9 digits). Without --scored the lead-in and run-out are scored
    # too and VDV_ms moves by far more.
    trace, ran, err = fatigue_trace
    # SH at 60 km/h on fatigue has its rear wheels in the air over 40 % of the time: a
    # major doubt, in the JSON and as one warning line on stderr (stdout stays one object)
    assert ran["liftoff_rl"] > 0.05 and ran["doubt"] == "major"
    assert f"liftoff_rl={ran['liftoff_rl']:.3g}" in ran["doubt_reasons"].split("; ")
    warning = [line for line in err.splitlines() if "warning" in line]
    expected = f"unsprung: warning: major doubt: {ran['doubt_reasons']} (README: Metrics, Doubt)"
    assert warning == [expected]
    assert main(["metrics", str(trace), "--scored", "--json"]) == 0
    scored = json.loads(capsys.readouterr().out)
    for key in ("vdv_v", "vdv_ms", "msdv", "a_peak"):
        assert scored[key] == pytest.approx(ran[key], rel=1e-6), key
    assert main(["metrics", str(trace), "--json"]) == 0
    whole = json.loads(capsys.readouterr().out)
    assert whole["duration_s"] > scored["duration_s"] + 1.0
    # a trace without the column, asked for its scored rows: one line naming it
    (tmp_path / "plain.csv").write_text("t,a\n" + "".join(f"{k / 1000},0\n" for k in range(3000)))
    assert main(["metrics", str(tmp_path / "plain.csv"), "--scored"]) == 2
    assert "'scored'" in capsys.readouterr().err


def test_a_scored_record_keeps_its_run_in_and_names_its_scored_rows(tmp_path):
    # 4 s at 1 kHz, rows 1000–3499 scored: the record holds every row (the weightings'
    # run-in), its scored slice those 2500, and its duration is theirs; scored rows shorter
    # than the 2 s the weighting needs are refused, naming the column
    from unsprung.errors import InputError
    from unsprung.metrics.records import read_record

    def write(first, last):
        rows = "".join(f"{k / 1000},{np.sin(k / 100)},{int(first <= k <= last)}\n"
                       for k in range(4000))  # fmt: skip
        path = tmp_path / f"trace_{first}_{last}.csv"
        path.write_text("t_s,a,scored\n" + rows)
        return path

    record = read_record(write(1000, 3499), scored=True)
    assert record.values.size == 4000 and record.scored == slice(1000, 3500)
    assert record.duration_s == 2.5
    assert read_record(write(1000, 3499)).duration_s == 4.0  # unscored: all of it
    with pytest.raises(InputError, match=r"column 'scored': the scored rows are 1.5 s long"):
        read_record(write(1000, 2499), scored=True)


def test_a_run_agrees_with_quantities_computed_here_from_its_inputs(fatigue_trace):
    # The run checked against what this test computes from the road file, the commanded
    # speed and Table 2.2 alone (not from the code under test): a slip in the time base
    # (a step in ms, a recording rate taken for the physics rate), in the scored section or
    # in a per-wheel quantity fails one of these.
    import tomllib

    trace, ran, _ = fatigue_trace
    road = tomllib.loads((REPO / "roads" / "gerotek_fatigue.toml").read_text())
    length_m = road["length_m"]  # the scored section, 160 m
    wheelbase_m, mass_kg, a_m, b_m, g = 2.800, 1619.96, 1.075, 1.725, 9.81  # Table 2.2; MJCF g
    v_cmd = 60.0 / 3.6
    dt = 1e-3  # the record's step: a row every 1 ms control step (two physics steps)
    names = trace.read_text().splitlines()[0].split(",")
    data = np.loadtxt(trace, delimiter=",", skiprows=1)
    col = {n: data[:, i] for i, n in enumerate(names)}
    scored = col["scored"] == 1.0
    rows = np.flatnonzero(scored)
    assert np.all(np.diff(rows) == 1)  # one stretch
    # the time base: a row per control step, and the scored time is its rows' count × dt
    np.testing.assert_allclose(np.diff(col["t_s"]), dt, atol=2e-7)  # 9 digits of t ≤ 100 s
    assert ran["sim_time_s"] == pytest.approx(rows.size * dt, abs=1e-9)
    # distance: from the front axle entering the section to the rear axle leaving it, the
    # CoG covers the section plus the wheelbase; each end is found to within one step
    x = col["x_m"][rows]
    span = x[-1] - x[0]
    step = v_cmd * dt * 1.05  # one step's travel (the speed within 5 %, checked below)
    assert length_m + wheelbase_m - 2 * step <= span <= length_m + wheelbase_m + 1e-6
    # the commanded speed held on average, and the duration is the distance over it
    v_mean = col["speed_mps"][rows].mean()
    assert v_mean == pytest.approx(v_cmd, rel=0.01)  # the driver's 1 s mean within 1 %
    assert ran["speed_mean_kmh"] == pytest.approx(3.6 * v_mean, rel=1e-6)
    # Σ v dt is the distance, to the trapezoid's error over one step at each end
    assert rows.size * dt * v_mean == pytest.approx(span, abs=2 * step)
    assert rows.size * dt == pytest.approx((length_m + wheelbase_m) / v_cmd, rel=0.01)
    # per wheel: σ_Fz (eq. 2.16), e_c (eq. 2.17) and the lift-off share (F_z < 2 % of F_z0)
    # from the trace's columns and the static loads of Table 2.2 (the weight shared by the
    # axles by the CoG's position, half per wheel)
    f_z0 = {"fl": mass_kg * g * b_m / (a_m + b_m) / 2, "rl": mass_kg * g * a_m / (a_m + b_m) / 2}
    f_z0.update(fr=f_z0["fl"], rr=f_z0["rl"])
    sigmas = []
    for c in ("fl", "fr", "rl", "rr"):
        f_z = col[f"fz_{c}_n"][rows]
        sigma = np.sqrt(np.mean(((f_z - f_z0[c]) / f_z0[c]) ** 2))
        sigmas.append(sigma)
        # the model's static loads are the compiled masses', equal to Table 2.2's within
        # 1e-4 (test_vehicle): σ moves by less than that share of itself
        assert ran[f"sigma_fz_{c}"] == pytest.approx(sigma, rel=1e-4), c
        e_c = np.max(np.abs(col[f"fc_{c}_n"][rows]))
        assert ran[f"e_c_{c}"] == pytest.approx(e_c, rel=1e-6), c  # the trace's 9 digits
        f_rms = np.sqrt(np.mean(col[f"fc_{c}_n"][rows] ** 2))
        assert ran[f"f_c_rms_{c}"] == pytest.approx(f_rms, rel=1e-6), c
        liftoff = np.mean(f_z < 0.02 * f_z0[c])
        # a sample within 1e-4 F_z0 of the threshold may fall either side: a few rows
        assert ran[f"liftoff_{c}"] == pytest.approx(liftoff, abs=5 / rows.size), c
    assert ran["sigma_fz"] == pytest.approx(np.mean(sigmas), rel=1e-4)
    assert ran["e_c"] > 0.0 and ran["liftoff_rl"] > 0.05  # the checks above had work to do
    assert 0.0 < ran["f_c_rms"] < ran["e_c"]
