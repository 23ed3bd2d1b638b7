"""ISO 2631-1 at a seat: Wd and We against the standard's tables, each axis's values on
signals whose answers are known, the comfort and health totals, the method's rule."""

import math

import numpy as np
import pytest

from unsprung.errors import InputError
from unsprung.metrics.iso2631 import seat_vibration
from unsprung.metrics.weighting import WD, WE

# ISO 2631-1:1997 Table 3 (Wd) and Table 4 (We), weighting factors at the one-third-octave
# band centres (×1000 in the standard). Printed to three significant digits: ±0.5 in the
# last digit is ≤ 0.4 % at 0.125 (Wd, 80 Hz: 21.1 ± 0.05 is 0.24 %); 0.5 % allows for it.
# Wd at 10 Hz is 202: some transcriptions of Table 3 print 212, which neither the
# standard's own filter (Annex A) nor its neighbours (253 at 8 Hz, 161 at 12.5 Hz, falling
# as 1/f there) give.
ISO_WD_TABLE = {
    0.1: 0.0624, 0.125: 0.0973, 0.16: 0.158, 0.2: 0.243, 0.25: 0.365, 0.315: 0.530,
    0.4: 0.713, 0.5: 0.853, 0.63: 0.944, 0.8: 0.992, 1.0: 1.011, 1.25: 1.008, 1.6: 0.968,
    2.0: 0.890, 2.5: 0.776, 3.15: 0.642, 4.0: 0.512, 5.0: 0.409, 6.3: 0.323, 8.0: 0.253,
    10.0: 0.202, 12.5: 0.161, 16.0: 0.125, 20.0: 0.100, 25.0: 0.0800, 31.5: 0.0632,
    40.0: 0.0494, 50.0: 0.0388, 63.0: 0.0295, 80.0: 0.0211,
}  # fmt: skip
ISO_WE_TABLE = {
    0.1: 0.0625, 0.125: 0.0975, 0.16: 0.159, 0.2: 0.245, 0.25: 0.368, 0.315: 0.536,
    0.4: 0.723, 0.5: 0.862, 0.63: 0.939, 0.8: 0.941, 1.0: 0.880, 1.25: 0.772, 1.6: 0.632,
    2.0: 0.512, 2.5: 0.409, 3.15: 0.323, 4.0: 0.253, 5.0: 0.202, 6.3: 0.160, 8.0: 0.125,
    10.0: 0.100, 12.5: 0.0801, 16.0: 0.0625, 20.0: 0.0500, 25.0: 0.0399, 31.5: 0.0316,
    40.0: 0.0247, 50.0: 0.0194, 63.0: 0.0148, 80.0: 0.0105,
}  # fmt: skip


@pytest.mark.parametrize(("weighting", "table"), [(WD, ISO_WD_TABLE), (WE, ISO_WE_TABLE)])
def test_wd_and_we_match_the_standards_tables(weighting, table):
    f = np.array(list(table))
    ratio = weighting.magnitude(f) / np.array(list(table.values()))
    np.testing.assert_allclose(ratio, 1.0, atol=0.005)


FS = 200.0


def _sine(f_hz, amplitude, seconds=60.0):
    t = np.arange(int(seconds * FS)) / FS
    return amplitude * np.sin(2 * np.pi * f_hz * t)


def test_three_axes_and_their_totals_from_the_tables():
    # x: 1 Hz, 1 m/s² (Wd 1.011); z: 4 Hz, 2 m/s² (Wk 0.967); pitch: 1 Hz, 0.5 rad/s²
    # (We 0.880). A steady sine's weighted RMS is W·A/√2; the filters start at rest, and the
    # 0.4 Hz high-pass's transient (a few seconds) moves a 60 s record's RMS by < 0.5 %: 1 %
    seat = seat_vibration({"x": _sine(1.0, 1.0), "z": _sine(4.0, 2.0),
                           "pitch": _sine(1.0, 0.5)}, FS)  # fmt: skip
    a_x, a_z, a_p = 1.011 / math.sqrt(2), 0.967 * 2 / math.sqrt(2), 0.880 * 0.5 / math.sqrt(2)
    assert seat.axes["x"].aw == pytest.approx(a_x, rel=0.01)
    assert seat.axes["z"].aw == pytest.approx(a_z, rel=0.01)
    assert seat.axes["pitch"].aw == pytest.approx(a_p, rel=0.01)
    # comfort (§8.2): k = 1 for translations, 0.4 m/rad for pitch; health (§7.2.3): the
    # largest of 1.4·a_x and 1·a_z
    assert seat.total_aw == pytest.approx(math.sqrt(a_x**2 + a_z**2 + (0.4 * a_p) ** 2), rel=0.01)
    assert seat.health_aw == pytest.approx(max(1.4 * a_x, a_z), rel=0.01)
    # with a smaller z it is x's 1.4·a_x that decides (1.00 against z's 0.55)
    small_z = seat_vibration({"x": _sine(1.0, 1.0), "z": _sine(4.0, 0.8)}, FS)
    assert small_z.health_aw == pytest.approx(1.4 * a_x, rel=0.01)
    # steady sines: the basic method serves; VDV of a sine is A_w (3T/8)^¼ (the mean of
    # sin⁴ is 3/8)
    assert seat.basic_method_enough and seat.method == "basic (weighted RMS)"
    assert seat.axes["z"].vdv == pytest.approx(0.967 * 2 * (3 * 60 / 8) ** 0.25, rel=0.01)
    # a sine's crest factor is √2, once it fades in (started at full height, the weighting's
    # start-up overshoots the peak by some per cent); a linear 2 s fade-in of 60 s keeps
    # 1 − (2/3)(2/60) of the energy, which raises the crest factor by its inverse root
    t = np.arange(int(60 * FS)) / FS
    faded = seat_vibration({"z": np.clip(t / 2.0, 0.0, 1.0) * _sine(4.0, 2.0)}, FS)
    expected = math.sqrt(2) / math.sqrt(1 - (2 / 3) * (2 / 60))
    assert faded.axes["z"].crest_factor == pytest.approx(expected, rel=0.01)
    k_vdv = [seat.axes["x"].vdv, seat.axes["z"].vdv, 0.4 * seat.axes["pitch"].vdv]
    assert seat.total_vdv == pytest.approx(sum(v**4 for v in k_vdv) ** 0.25, rel=1e-12)


def test_a_seat_is_weighted_over_its_whole_record_and_scored_over_its_rows():
    # 1 Hz, 1 m/s² in x (Wd 1.011 in Table 3) for 30 s, the last 10 s scored: the weighting
    # runs in for 20 s (the 0.4 Hz high-pass settles in a few), so the scored rows hold the
    # steady sine, W·A/√2 (the table's three digits: 0.5 %). The scored duration is theirs.
    # Weighted from the scored rows alone, the start-up transient would be in the RMS.
    x = _sine(1.0, 1.0, seconds=30.0)
    seat = seat_vibration({"x": x}, FS, scored=slice(int(20 * FS), None))
    assert seat.duration_s == pytest.approx(10.0, abs=1e-12)
    assert seat.axes["x"].aw == pytest.approx(1.011 / math.sqrt(2), rel=0.005)
    assert seat.axes["x"].vdv == pytest.approx(1.011 * (3 * 10 / 8) ** 0.25, rel=0.005)
    with pytest.raises(InputError, match="scored rows are empty"):
        seat_vibration({"x": x}, FS, scored=slice(x.size, None))


def test_a_burst_is_caught_by_the_running_rms_and_the_method_says_so():
    # 2 s of 5 Hz at 1 m/s² (Wk 1.039) in 30 s of stillness: the 1 s running RMS inside the
    # burst is the sine's, 1.039/√2; the record's RMS is √(2/30) of that, so MTVV/aw = √15
    # = 3.9 > 1.5 and the basic method underrates it (filter edges: 3 %)
    z = np.zeros(int(30 * FS))
    burst = _sine(5.0, 1.0, seconds=2.0)
    z[int(10 * FS) : int(10 * FS) + burst.size] = burst
    seat = seat_vibration({"z": z}, FS)
    a = seat.axes["z"]
    assert a.mtvv == pytest.approx(1.039 / math.sqrt(2), rel=0.03)
    assert a.aw == pytest.approx(1.039 / math.sqrt(2) * math.sqrt(2 / 30), rel=0.03)
    assert not seat.basic_method_enough
    assert any(r.startswith("z MTVV/aw 3.") for r in seat.reasons), seat.reasons
    # a single shock: a crest factor far over 9
    shock = np.zeros(int(30 * FS))
    shock[int(15 * FS)] = 50.0
    assert any("crest factor" in r for r in seat_vibration({"z": shock}, FS).reasons)


def test_bad_axes_are_one_error():
    with pytest.raises(InputError, match="unknown axis 'w'"):
        seat_vibration({"w": np.zeros(100)}, FS)
    with pytest.raises(InputError, match="same number of samples"):
        seat_vibration({"x": np.zeros(100), "z": np.zeros(99)}, FS)


def test_metrics_scores_a_measured_seat_record_in_several_axes(tmp_path, capsys):
    import json

    from unsprung.cli import main

    t = np.arange(int(60 * FS)) / FS
    ax, az = _sine(1.0, 1.0), _sine(4.0, 2.0)
    path = tmp_path / "seat.csv"
    path.write_text(
        "t,ax,az\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, ax, az, strict=True))
    )
    assert main(["metrics", str(path), "--axes", "x=ax", "z=az", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    # as the tables give them (Wd 1.011 at 1 Hz, Wk 0.967 at 4 Hz), 1 % for the start-up
    assert out["x_aw"] == pytest.approx(1.011 / math.sqrt(2), rel=0.01)
    assert out["z_aw"] == pytest.approx(0.967 * 2 / math.sqrt(2), rel=0.01)
    assert out["total_aw"] == pytest.approx(math.hypot(out["x_aw"], out["z_aw"]), rel=1e-12)
    assert out["basic_method_enough"] is True and out["duration_s"] == pytest.approx(60.0)
    # the vertical absorbed power and ISO 2631-5 of the same columns (their own tests:
    # tests/test_ride_shocks.py)
    from unsprung.metrics.absorbed_power import absorbed_power_vertical
    from unsprung.metrics.iso2631_5 import shock_dose

    assert out["absorbed_power_w"] == pytest.approx(absorbed_power_vertical(az, FS), rel=1e-9)
    shocks = shock_dose({"x": ax, "z": az}, FS)
    assert out["sed_8h_mpa"] == pytest.approx(shocks.s_ed, rel=1e-9)
    assert out["shock_dz"] == pytest.approx(shocks.dose["z"], rel=1e-9) and "shock_dy" not in out
    assert main(["metrics", str(path), "--axes", "x=ax", "z=az"]) == 0
    text = capsys.readouterr().out
    assert "point vibration total value" in text and "method: basic" in text
    assert "absorbed power" in text and "ISO 2631-5" in text and "S_ed" in text
    for argv, needle in ((["--axes", "w=ax"], "unknown axis 'w'"),
                         (["--axes", "x=nope"], "no signal column 'nope'"),
                         (["--axes", "x"], "is not AXIS=COLUMN")):  # fmt: skip
        assert main(["metrics", str(path), *argv]) == 2
        err = capsys.readouterr().err
        assert needle in err and len(err.strip().splitlines()) == 1, err


def test_an_axis_far_under_the_dominant_one_does_not_decide_the_method():
    # z steady at 1 m/s² (4 Hz); y a burst of 2 s at 0.1 m/s² (1 Hz, Wd 1.011) in 30 s:
    # y's own MTVV/aw is √15, but its k·aw (0.018) is under a quarter of z's (0.68), so
    # the seat's RMS is not misled by it; a burst of 1.3 m/s² (k·aw 0.24 ≥ 0.25 × 0.68 =
    # 0.17) decides
    z = _sine(4.0, 1.0, seconds=30.0)
    for amplitude, decides in ((0.1, False), (1.3, True)):
        y = np.zeros_like(z)
        burst = _sine(1.0, amplitude, seconds=2.0)
        y[int(10 * FS) : int(10 * FS) + burst.size] = burst
        seat = seat_vibration({"y": y, "z": z}, FS)
        assert seat.basic_method_enough is not decides, (amplitude, seat.reasons)
        assert all(r.startswith("y ") for r in seat.reasons)
