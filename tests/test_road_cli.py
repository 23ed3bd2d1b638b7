"""``unsprung roads``: list, show (text and JSON), export in every format, plot."""

import csv
import json

import numpy as np
import pytest
import trimesh

from unsprung.cli import main
from unsprung.road import load_road


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("UNSPRUNG_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "cache"))


def test_list(capsys):
    assert main(["roads", "list"]) == 0
    out = capsys.readouterr().out
    for name in ("gerotek_potholes", "gerotek_fatigue", "iso8608_c", "flat", "qc_bump"):
        assert name in out
    assert "160 m" in out


def test_show_json(capsys):
    assert main(["roads", "show", "gerotek_potholes", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    for key in ("name", "length_m", "width_m", "dx_m", "dy_m", "rms_m", "A_spec", "n_spec",
                "A_fit", "n_fit", "band_cpm", "features"):  # fmt: skip
        assert key in s
    assert s["name"] == "gerotek_potholes" and s["length_m"] == 160.0
    assert s["width_m"] == 4.0 and s["dx_m"] == 0.02 and s["dy_m"] == 0.02
    assert s["A_spec"] == 5.3e-5 and s["n_spec"] == 2.2 and s["band_cpm"] == [0.1, 10.0]
    assert s["A_fit"] > 0 and 1.5 < s["n_fit"] < 3.0 and s["rms_m"] > 0.01
    assert [f["type"] for f in s["features"]] == ["potholes", "potholes"]
    assert main(["roads", "show", "qc_bump", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["A_spec"] is None and s["n_spec"] is None  # no roughness layer
    assert main(["roads", "show", "flat", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["A_fit"] is None and s["rms_m"] == 0.0


def test_show_text_reports_coherence(capsys):
    assert main(["roads", "show", "gerotek_fatigue"]) == 0
    out = capsys.readouterr().out
    assert "coherence" in out and "1.6 m" in out and "0.1–0.3" in out
    assert "3.42e-05" in out


def test_export_every_format(tmp_path, capsys):
    road = load_road("qc_bump")
    for fmt in ("csv", "npz", "stl", "obj", "ply", "glb", "crg"):
        path = tmp_path / f"bump.{fmt}"
        assert main(["roads", "export", "qc_bump", "--format", fmt, "-o", str(path)]) == 0
        assert path.is_file() and path.stat().st_size > 0
    capsys.readouterr()
    with open(tmp_path / "bump.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["x_m", "z_left_m", "z_center_m", "z_right_m"]
    table = np.array(rows[1:], dtype=float)
    assert np.allclose(table[:, 0], road.x)
    assert np.allclose(table[:, 2], road.height(road.x, 0.0), atol=1e-9)
    assert table[:, 1].max() == pytest.approx(0.06, abs=1e-6)
    with np.load(tmp_path / "bump.npz") as data:
        assert np.array_equal(data["z"], road.z) and np.array_equal(data["x"], road.x)
        assert np.array_equal(data["y"], road.y)
    mesh = trimesh.load(tmp_path / "bump.stl")
    assert mesh.bounds[1][2] == pytest.approx(0.06, abs=1e-3)
    assert len(mesh.faces) <= 400_000
    assert np.allclose(load_road(tmp_path / "bump.crg").z, road.z, atol=1e-6)
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert not leftovers  # atomic writes leave no temporary files


def test_mesh_is_decimated_and_faces_up():
    road = load_road("qc_bump")
    mesh = road.to_trimesh(max_faces=20_000)
    assert len(mesh.faces) <= 20_000
    assert np.all(mesh.face_normals[:, 2] > 0)
    assert mesh.bounds[0][0] == 0.0 and mesh.bounds[1][0] == pytest.approx(road.length_m)


def test_export_errors(tmp_path, capsys):
    assert main(["roads", "export", "flat", "-o", str(tmp_path / "x.xyz")]) == 2
    assert "--format" in capsys.readouterr().err
    assert main(["roads", "export", "flat", "-o", str(tmp_path / "no" / "x.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["roads", "export", "flat", "--format", "dxf", "-o", "x"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_plot(tmp_path, capsys):
    path = tmp_path / "road.png"
    assert main(["roads", "plot", "gerotek_angled_corrugations", "-o", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 20_000


def test_plot_of_a_flat_road_is_quiet_and_only_png(tmp_path, capsys):
    import warnings

    path = tmp_path / "flat.png"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a zero PSD on a log axis used to warn
        assert main(["roads", "plot", "flat", "-o", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    jpg = tmp_path / "flat.jpg"
    assert main(["roads", "plot", "flat", "-o", str(jpg)]) == 2
    assert ".png" in capsys.readouterr().err and not jpg.exists()


def test_roads_show_gives_feature_positions_on_the_plots_x_too(capsys):
    assert main(["roads", "show", "gerotek_potholes"]) == 0
    out = capsys.readouterr().out
    # roads/gerotek_potholes.toml: lead-in 20 m + taper 5 m, so the scored section starts at
    # x = 25 m and its first pothole (10 m in) is at x = 35 m on the height map
    assert "at 10, 20, 30, 50" in out and "(x = 35, 45, 55, 75" in out
