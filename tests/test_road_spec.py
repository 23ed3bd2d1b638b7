"""Road TOML files: the bundled roads parse, and bad input gives one-line errors (exit 2)."""

import subprocess
import sys

import pytest

from unsprung.cli import main
from unsprung.resources import roads_dir
from unsprung.road import bundled_names, list_roads, read_spec

GOOD = """\
name = "test_road"
description = "a small road for tests"
length_m = 20.0
width_m = 4.0
dx_m = 0.02
dy_m = 0.02
seed = 7
lead_in_m = 2.0
taper_m = 1.0
run_out_m = 2.0

[surface.roughness]
A_m3 = 2.0e-6
n = 2.0
band_cpm = [0.1, 10.0]

[[surface.features]]
type = "potholes"
x_m = [5.0]
y_m = [0.8]
depth_m = 0.08
length_m = 0.8
width_m = 0.8
edge_m = 0.15
"""

EXPECTED = {
    "gerotek_parallel_corrugations", "gerotek_angled_corrugations", "gerotek_potholes",
    "gerotek_fatigue", "iso8608_a", "iso8608_b", "iso8608_c", "iso8608_d", "iso8608_e",
    "flat", "qc_bump",
}  # fmt: skip

TABLE_2_3 = {
    "gerotek_parallel_corrugations": (2.2e-6, 1.6),
    "gerotek_angled_corrugations": (7.67e-6, 1.9),
    "gerotek_potholes": (5.30e-5, 2.2),
    "gerotek_fatigue": (3.42e-5, 2.9),
}


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("UNSPRUNG_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cache"))


def test_bundled_roads_parse_and_are_named_by_their_file():
    assert EXPECTED <= set(bundled_names())
    for info in list_roads():
        spec = read_spec(info.path)
        assert spec.name == info.path.stem
        assert spec.width_m >= 4.0  # track 1.6 m
        assert spec.dx_m == spec.dy_m == 0.02
        assert spec.lead_in_m == 20.0 and spec.run_out_m == 15.0
        if info.name.startswith("gerotek_"):
            assert spec.length_m >= 150.0
            assert (spec.roughness.A_m3, spec.roughness.n) == TABLE_2_3[info.name]


def test_gerotek_features_are_the_thesis_ones():
    corr = read_spec(roads_dir() / "gerotek_parallel_corrugations.toml").features[0]
    assert corr["type"] == "corrugations" and corr["height_m"] == 0.025
    assert corr["angle_deg"] == [0.0]
    angled = read_spec(roads_dir() / "gerotek_angled_corrugations.toml").features[0]
    assert len(set(angled["angle_deg"])) > 1  # the angle varies along the road
    holes = read_spec(roads_dir() / "gerotek_potholes.toml").features
    assert all(f["type"] == "potholes" and f["depth_m"] == 0.08 for f in holes)
    assert read_spec(roads_dir() / "gerotek_fatigue.toml").features == ()
    bump = read_spec(roads_dir() / "qc_bump.toml").features[0]
    assert bump["type"] == "bump" and bump["height_m"] == 0.06


def _error(capsys, path):
    status = main(["roads", "show", str(path)])
    err = capsys.readouterr().err.strip()
    assert status == 2, err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("unsprung: error: ")
    return err


def _bad(tmp_path, name, old, new, count=1):
    text = GOOD.replace(old, new, count)
    assert text != GOOD
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


CASES = [
    # (name, old, new, words that must appear besides the file name)
    ("missing", "length_m = 20.0\n", "", ["'length_m'", "missing"]),
    ("wrongtype", "width_m = 4.0", 'width_m = "four"', ["'width_m'", "'four'", "number"]),
    ("negative", "length_m = 20.0", "length_m = -20.0", ["'length_m'", "-20"]),
    ("zero_a", "A_m3 = 2.0e-6", "A_m3 = 0.0", ["'surface.roughness.A_m3'", "> 0", "0"]),
    ("negative_a", "A_m3 = 2.0e-6", "A_m3 = -1e-6", ["'surface.roughness.A_m3'", "-1e-06"]),
    # so rough the synthesised heights would overflow to inf (found by the fuzzer)
    ("huge_a", "A_m3 = 2.0e-6", "A_m3 = 9.1e74", ["'surface.roughness.A_m3'", "9.1e+74"]),
    # the least normal double as road index gave NaN heights (the lateral weights' beta
    # function of n/2 underflows; found by the fuzzer)
    ("tiny_n", "n = 2.0", "n = 2.2250738585072014e-308", ["'surface.roughness.n'", "2.22507e-308"]),
    ("zero_n", "n = 2.0", "n = 0.0", ["'surface.roughness.n'", "≥ 0.001", "got 0"]),
    (
        "feature_type",
        'type = "potholes"',
        'type = "ramp"',
        ["'surface.features[0].type'", "'ramp'"],
    ),
    ("outside_x", "x_m = [5.0]", "x_m = [19.9]", ["'surface.features[0].x_m[0]'", "outside"]),
    ("outside_y", "y_m = [0.8]", "y_m = [1.9]", ["'surface.features[0].y_m[0]'", "outside"]),
    ("typo", "seed = 7", "seed = 7\nlenght_m = 3.0", ["'lenght_m'", "unknown"]),
    ("band", "band_cpm = [0.1, 10.0]", "band_cpm = [0.1, 40.0]", ["band_cpm", "Nyquist", "40"]),
    ("multiple", "length_m = 20.0", "length_m = 20.01", ["'length_m'", "multiple", "dx_m"]),
    ("seedtype", "seed = 7", "seed = 7.5", ["'seed'", "integer", "7.5"]),
]


@pytest.mark.parametrize(("name", "old", "new", "words"), CASES, ids=[c[0] for c in CASES])
def test_bad_field_gives_one_line_naming_file_field_value(tmp_path, capsys, name, old, new, words):
    path = _bad(tmp_path, name, old, new)
    err = _error(capsys, path)
    assert f"{name}.toml" in err
    for word in words:
        assert word in err, err


def test_good_file_loads(tmp_path, capsys):
    path = tmp_path / "good.toml"
    path.write_text(GOOD, encoding="utf-8")
    assert main(["roads", "show", str(path)]) == 0
    assert "test_road" in capsys.readouterr().out


def test_invalid_toml_and_bytes(tmp_path, capsys):
    syntax = tmp_path / "syntax.toml"
    syntax.write_text(GOOD.replace("seed = 7", "seed = = 7"), encoding="utf-8")
    err = _error(capsys, syntax)
    assert "syntax.toml" in err and "invalid TOML" in err and "line 7" in err
    binary = tmp_path / "binary.toml"
    binary.write_bytes(GOOD.encode().replace(b"a small road", b"a sm\xffall road"))
    err = _error(capsys, binary)
    assert "binary.toml" in err and "UTF-8" in err and "line 2" in err
    assert "no such file" in _error(capsys, tmp_path / "missing.toml")
    err = _error(capsys, "no_such_road")
    assert "no_such_road" in err and "gerotek_potholes" in err and "iso8608_c" in err


def test_subprocess_bad_toml_has_no_traceback(tmp_path):
    path = _bad(tmp_path, "BAD", "A_m3 = 2.0e-6", "A_m3 = -2.0e-6")
    proc = subprocess.run(
        [sys.executable, "-m", "unsprung", "roads", "show", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1
    assert "BAD.toml" in proc.stderr and "A_m3" in proc.stderr and "-2e-06" in proc.stderr
