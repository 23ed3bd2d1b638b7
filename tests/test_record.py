"""Rerun recordings of runs: what the file holds, read back; atomic writes; ``unsprung replay``."""

import dataclasses
import os
from collections import defaultdict

import numpy as np
import pytest
import rerun as rr
from scipy.spatial.transform import Rotation

from unsprung import record
from unsprung.car.simulate import simulate
from unsprung.car.vehicle import CORNERS
from unsprung.cli import main
from unsprung.errors import InputError, SimulationError
from unsprung.record import scene, signals, viewer
from unsprung.road import load_road

#: Every entity the recording promises (module docstring of unsprung.record).
ENTITIES = {
    "/world", "/world/road", "/world/car", "/world/car/shell", "/signals/a_z", "/signals/a_wv",
    "/signals/f_c", "/signals/f_z", "/signals/stroke", "/kpi/summary", "/kpi/values", "/run",
    *(f"/world/wheels/{c}{part}" for c in CORNERS for part in ("", "/tyre", "/spoke")),
    *(f"/stft/f_est/{c}" for c in CORNERS), *(f"/stft/crossover/{c}" for c in CORNERS),
    *(f"/mode/{c}" for c in CORNERS),
}  # fmt: skip


@pytest.fixture(scope="module", autouse=True)
def strict_rerun():
    before = rr.strict_mode()
    rr.set_strict_mode(True)  # any misuse of the rerun API raises instead of warning
    yield
    rr.set_strict_mode(before)


@pytest.fixture(scope="module")
def road():
    return load_road("qc_bump")  # 55 m, one 60 mm bump: 3.45 s at 36 km/h


@pytest.fixture(scope="module")
def run(road):
    r = simulate(road, 36.0, "stft")
    assert r.ok and np.isfinite(r.trace.f_est).any()
    return r


@pytest.fixture(scope="module")
def rrd(run, road, tmp_path_factory):
    return record.write_recording(run, road, tmp_path_factory.mktemp("rec") / "run.rrd")


class Recording:
    """The chunks of an .rrd read back with rerun's RrdReader, by entity."""

    def __init__(self, path):
        reader = rr.chunk.RrdReader(path)
        self.stores = reader.recordings()
        self.blueprints = reader.blueprints()
        self.static = defaultdict(list)
        self.temporal = defaultdict(list)
        for ch in reader.stream().to_chunks():
            (self.static if ch.is_static else self.temporal)[ch.entity_path].append(ch)
        self.view_rows = []
        for store in self.blueprints:
            for ch in reader.stream(store=store).to_chunks():
                batch = ch.to_record_batch()  # components only: log_time needs pandas
                components = [n for n in batch.schema.names if ":" in n]
                self.view_rows.append((ch.entity_path, batch.select(components).to_pylist()))

    @property
    def entities(self) -> set[str]:
        return set(self.static) | set(self.temporal)

    def column(self, entity: str, component: str) -> tuple[np.ndarray, list]:
        """Times (ns) and values of ``component`` over the temporal rows of ``entity``."""
        times, values = [], []
        for ch in self.temporal[entity]:
            batch = ch.to_record_batch()
            times.append(batch.column("sim_time").to_numpy().astype(np.int64))
            values += batch.column(component).to_pylist()
        t = np.concatenate(times)
        order = np.argsort(t, kind="stable")
        return t[order], [values[i] for i in order]

    def static_value(self, entity: str, component: str):
        (ch,) = self.static[entity]
        return ch.to_record_batch().column(component).to_pylist()[0]


@pytest.fixture(scope="module")
def loaded(rrd):
    return Recording(rrd)


def _ns(t):
    return np.rint(np.asarray(t) * 1e9).astype(np.int64)


def test_file_is_one_recording_with_every_promised_entity(rrd, loaded, run):
    assert rrd.read_bytes()[:4] == record.RRD_MAGIC
    assert [s.recording_id for s in loaded.stores] == [record.recording_id(run)]
    assert loaded.stores[0].application_id == "unsprung"
    assert ENTITIES <= loaded.entities, sorted(ENTITIES - loaded.entities)
    assert rrd.stat().st_size < 5e6


def test_scalar_series_have_one_row_per_trace_sample(loaded, run):
    tr = run.trace
    t, _ = loaded.column("/signals/a_z", "Scalars:scalars")
    assert t.size == tr.t.size
    np.testing.assert_array_equal(t, _ns(tr.t))
    _, a_z = loaded.column("/signals/a_z", "Scalars:scalars")
    np.testing.assert_array_equal(np.array(a_z)[:, 0], _f32(tr.a_z))


def _f32(values):
    """What the recording keeps of a value: single precision."""
    return np.asarray(values, dtype=np.float32).astype(np.float64)


def test_weighted_and_corner_series_are_every_second_sample(loaded, run):
    tr = run.trace
    step = round(1 / (record.signals.SIGNAL_RATE_HZ * tr.dt))
    assert step == 2  # 500 Hz of a 1 kHz trace
    for entity, field in (("/signals/f_c", "f_c"), ("/signals/f_z", "f_z"),
                          ("/signals/stroke", "stroke")):  # fmt: skip
        t, v = loaded.column(entity, "Scalars:scalars")
        np.testing.assert_array_equal(t, _ns(tr.t[::step]))
        # (n, 4): four series, the trace's own samples in single precision
        np.testing.assert_array_equal(np.array(v), _f32(getattr(tr, field)[::step]))
        assert loaded.static_value(entity, "SeriesLines:names") == list(CORNERS)


def test_weighted_acceleration_is_wv_of_the_raw(loaded, run):
    from unsprung.metrics.weighting import apply_weighting

    t, a_wv = loaded.column("/signals/a_wv", "Scalars:scalars")
    expected = apply_weighting(run.trace.a_z, 1 / run.trace.dt, "wv")[::2]  # at 500 Hz
    np.testing.assert_array_equal(t, _ns(run.trace.t[::2]))
    # weighted at the full rate, then sampled: single precision, 6e-8 of the values
    np.testing.assert_allclose(np.array(a_wv)[:, 0], expected, rtol=1e-7, atol=1e-12)


def test_poses_are_decimated_to_50_hz_and_in_rerun_order(loaded, run):
    tr = run.trace
    step = round(1 / (record.POSE_RATE_HZ * tr.dt))
    assert step == 20
    t, xyz = loaded.column("/world/car", "Transform3D:translation")
    _, q = loaded.column("/world/car", "Transform3D:quaternion")
    np.testing.assert_array_equal(t, _ns(tr.t[::step]))
    xyz, q = np.array(xyz)[:, 0], np.array(q)[:, 0]  # one transform per row
    np.testing.assert_allclose(xyz, tr.pos[::step], rtol=2e-7, atol=1e-6)  # rerun: float32
    wxyz = tr.quat[::step] / np.linalg.norm(tr.quat[::step], axis=1, keepdims=True)
    np.testing.assert_allclose(q, wxyz[:, [1, 2, 3, 0]], rtol=0, atol=1e-6)
    # the 3-D view's frame follows the car along the road: its x and y, on the ground, no
    # rotation (so the camera does not pitch and roll with the body)
    t_f, follow = loaded.column("/world/follow", "Transform3D:translation")
    np.testing.assert_array_equal(t_f, t)
    follow = np.array(follow)[:, 0]
    np.testing.assert_allclose(follow[:, :2], tr.pos[::step, :2], rtol=2e-7, atol=1e-6)
    assert np.all(follow[:, 2] == 0.0)
    with pytest.raises(KeyError, match="quaternion"):  # no rotation is logged at all
        loaded.column("/world/follow", "Transform3D:quaternion")


def test_wheels_sit_at_their_corners_at_the_traced_height_and_roll_forward(run):
    tr, info = run.trace, run.info
    rows = scene.pose_rows(tr.t, tr.dt)
    centres, quats = scene.wheel_poses(run, rows)
    np.testing.assert_array_equal(centres[..., 2], tr.wheel_z[rows])
    body = scene.body_rotation(tr.quat[rows])
    for i in range(4):
        # the axle is the body's y (turned by the steer angle at the front, ≤ 0.1 rad)
        axle = Rotation.from_quat(quats[:, i]).apply([0.0, 1.0, 0.0])
        assert np.all(axle @ [0.0, 1.0, 0.0] > np.cos(0.1))
        # in plan the centre is the corner carried by the body (pitch moves it by mm)
        corner = tr.pos[rows] + body.apply([info.corner_x[i], info.corner_y[i], 0.0])
        assert np.max(np.abs(centres[:, i, :2] - corner[:, :2])) < 0.02
    # rolling, not skidding: the rim point at the bottom has no forward speed, v + ω × r = 0
    dt = tr.dt * (rows[1] - rows[0])
    wheel = Rotation.from_quat(quats[:, 2])
    omega = (wheel[1:] * wheel[:-1].inv()).as_rotvec() / dt  # world angular velocity, rad/s
    v_centre = np.diff(centres[:, 2], axis=0) / dt
    v_bottom = v_centre + np.cross(omega, [0.0, 0.0, -info.wheel_radius])
    assert np.median(omega[:, 1]) == pytest.approx(10.0 / info.wheel_radius, rel=0.01)
    assert np.median(np.abs(v_bottom[:, 0])) < 0.01 * 10.0


def test_stft_estimate_skips_nan_and_crossovers_are_horizontal_lines(loaded, run):
    tr = run.trace
    for i, c in enumerate(CORNERS):
        t, v = loaded.column(f"/stft/f_est/{c}", "Scalars:scalars")
        v = np.array(v)[:, 0]
        assert np.all(np.isfinite(v))
        # a held estimate: each logged value holds until the next logged time
        rows = np.searchsorted(_ns(tr.t), t)
        np.testing.assert_array_equal(v, tr.f_est[rows, i])
        finite = tr.f_est[np.isfinite(tr.f_est[:, i]), i]
        assert v[-1] == finite[-1] and set(v) == set(finite)
        t, lines = loaded.column(f"/stft/crossover/{c}", "Scalars:scalars")
        np.testing.assert_array_equal(t, _ns(tr.t[[0, -1]]))
        expected = run.crossovers_hz[i][np.isfinite(run.crossovers_hz[i])]
        np.testing.assert_array_equal(np.array(lines), [expected, expected])


def test_mode_timeline_reproduces_every_sample(loaded, run):
    tr = run.trace
    for i, c in enumerate(CORNERS):
        assert loaded.static_value(f"/mode/{c}", "StateConfiguration:values") == list(tr.mode_names)
        t, states = loaded.column(f"/mode/{c}", "StateChange:state")
        # a StateChange holds until the next one: expand it back to one mode per sample
        held = np.searchsorted(t, _ns(tr.t), side="right") - 1
        names = np.array([s[0] for s in states])[held]
        np.testing.assert_array_equal(names, np.array(tr.mode_names)[tr.mode[:, i]])


def test_kpis_are_a_markdown_table_and_machine_readable_values(loaded, run):
    (text,) = loaded.static_value("/kpi/summary", "TextDocument:text")
    assert loaded.static_value("/kpi/summary", "TextDocument:media_type") == ["text/markdown"]
    assert "| KPI | value | unit |" in text
    for key, value in run.kpis.items():
        assert f"| {key} | {signals.format_value(value)} |" in text
        assert loaded.static_value("/kpi/values", key) == [value]
    assert "| vdv_v |" in text and "m/s^1.75" in text
    for key in ("road", "controller", "vehicle"):
        assert loaded.static_value("/run", key) == [getattr(run, key)]
    assert loaded.static_value("/run", "speed_kmh") == [36.0]
    assert loaded.static_value("/run", "ok") == [True]
    assert "error" not in loaded.static  # only a failed run has one


def test_blueprint_is_stored_with_every_view(loaded):
    assert [b.application_id for b in loaded.blueprints] == ["unsprung"]
    views = {}
    eye = None
    for entity, rows in loaded.view_rows:
        for row in rows:
            if row.get("ViewBlueprint:class_identifier"):
                views[row["ViewBlueprint:display_name"][0]] = (
                    row["ViewBlueprint:class_identifier"][0],
                    row["ViewBlueprint:space_origin"][0],
                )
            if entity.endswith("/EyeControls3D") and row.get("EyeControls3D:position"):
                eye = np.array(row["EyeControls3D:position"][0])
    kinds = sorted(kind for kind, _ in views.values())
    assert kinds == ["3D", "StateTimeline", "TextDocument"] + ["TimeSeries"] * 5, views
    assert views["car on the road"] == ("3D", "world/follow")
    assert views["KPIs"] == ("TextDocument", "kpi/summary")
    assert views["STFT estimate and crossovers (Hz)"] == ("TimeSeries", "stft")
    # the eye sits behind, right of and above the car, in the frame that follows it
    assert eye[0] < 0 and eye[1] < 0 and eye[2] > 0


def test_a_failure_half_way_leaves_nothing_under_the_final_name(run, road, tmp_path, monkeypatch):
    def broken(*args):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(scene, "log_car_motion", broken)
    with pytest.raises(RuntimeError, match="disk on fire"):
        record.write_recording(run, road, tmp_path / "a.rrd", max_road_faces=2000)
    assert list(tmp_path.iterdir()) == []
    # an existing recording stays as it was
    (tmp_path / "b.rrd").write_bytes(b"RRF2 old")
    with pytest.raises(RuntimeError):
        record.write_recording(run, road, tmp_path / "b.rrd", max_road_faces=2000)
    assert [p.name for p in tmp_path.iterdir()] == ["b.rrd"]
    assert (tmp_path / "b.rrd").read_bytes() == b"RRF2 old"


def test_a_failed_rename_leaves_no_temporary_file(run, road, tmp_path, monkeypatch):
    def full_disk(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", full_disk)
    with pytest.raises(OSError, match="No space"):
        record.write_recording(run, road, tmp_path / "a.rrd", max_road_faces=2000)
    assert list(tmp_path.iterdir()) == []


def test_separate_recordings_from_one_process(run, road, tmp_path):
    passive = simulate(road, 36.0, "passive")
    global_before = rr.get_global_data_recording()
    a = record.write_recording(run, road, tmp_path / "stft.rrd", max_road_faces=2000)
    b = record.write_recording(passive, road, tmp_path / "passive.rrd", max_road_faces=2000)
    again = record.write_recording(run, road, tmp_path / "again.rrd", max_road_faces=2000)
    ra, rb, rc = Recording(a), Recording(b), Recording(again)
    assert rr.get_global_data_recording() is global_before  # never touches the global stream
    assert ra.stores[0].recording_id == rc.stores[0].recording_id  # same run, same id
    assert ra.stores[0].recording_id != rb.stores[0].recording_id
    # a passive car has no frequency estimate: no STFT entities and no STFT view
    assert not any(e.startswith("/stft") for e in rb.entities)
    names = {r["ViewBlueprint:display_name"][0] for _, rows in rb.view_rows for r in rows
             if r.get("ViewBlueprint:display_name")}  # fmt: skip
    assert "STFT estimate and crossovers (Hz)" not in names
    assert rb.static_value("/mode/fl", "StateConfiguration:values") == ["passive"]


def test_a_failed_run_is_recorded_with_its_error(run, road, tmp_path):
    failed = dataclasses.replace(run, error=SimulationError("wheel airborne", time_s=2.5), kpis={})
    rec = Recording(record.write_recording(failed, road, tmp_path / "f.rrd", max_road_faces=2000))
    assert rec.static_value("/run", "error") == ["t = 2.500 s: wheel airborne"]
    assert rec.static_value("/run", "ok") == [False]
    (text,) = rec.static_value("/kpi/summary", "TextDocument:text")
    assert "No KPIs" in text and "| status | failed |" in text
    assert "/kpi/values" not in rec.entities


def test_bad_arguments(run, road, tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        record.write_recording(run, road, tmp_path / "missing" / "a.rrd")
    for bad in (1, 2.5, True):
        with pytest.raises(ValueError, match="max_road_faces"):
            record.write_recording(run, road, tmp_path / "a.rrd", max_road_faces=bad)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("content", [None, b"", b"time,a_z\n0,0\n", "dir"])
def test_replay_rejects_what_is_not_a_recording_in_one_line(tmp_path, capsys, content):
    path = tmp_path / "run.rrd"
    if content == "dir":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    assert main(["replay", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("unsprung: error: ") and str(path) in err
    assert len(err.strip().splitlines()) == 1


def test_replay_commands_are_built_without_starting_anything(rrd):
    exe = str(viewer.rerun_executable())
    assert os.path.isfile(exe)
    assert viewer.viewer_command(rrd) == [exe, str(rrd)]
    web = viewer.viewer_command(rrd, web=True, bind="0.0.0.0", port=9877, web_port=9091)
    # the web viewer alone: the browser fetches the recording from replay's own server
    assert web == [exe, "--serve-web", "--bind", "0.0.0.0", "--port", "9877",
                   "--web-viewer-port", "9091"]  # fmt: skip
    assert viewer.web_address("127.0.0.1", 9877, 9091, "a b.rrd") == (
        "http://localhost:9091/?url=http%3A%2F%2Flocalhost%3A9877%2Fa%2520b.rrd"
    )


def test_replay_serves_the_recording_over_http_to_any_origin(rrd):
    import urllib.error
    import urllib.request

    port = viewer.free_port()
    with viewer.serve_file(rrd, "127.0.0.1", port):
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/{rrd.name}", timeout=10) as r:
            assert r.read() == rrd.read_bytes()
            assert r.headers["Access-Control-Allow-Origin"] == "*"
        with pytest.raises(urllib.error.HTTPError, match="404"):  # only that one file
            urllib.request.urlopen(f"http://127.0.0.1:{port}/../secret", timeout=10)
        with pytest.raises(InputError, match=f"--port {port}"):  # a port that is taken
            with viewer.serve_file(rrd, "127.0.0.1", port):
                pass


@pytest.mark.parametrize("web", [False, True])
def test_replay_runs_the_viewer_and_waits(rrd, capsys, monkeypatch, web):
    started = []
    monkeypatch.setattr(viewer, "wait_for_viewer", lambda cmd: started.append(cmd) or 0)
    monkeypatch.setenv("DISPLAY", ":0")
    argv = ["replay", str(rrd), *(["--web", "--port", "9877", "--web-port", "9091"] * web)]
    assert main(argv) == 0
    (cmd,) = started
    if web:  # the viewer's own gRPC port is any free one; 9877 serves the file
        assert cmd[:-5] == viewer.viewer_command(rrd, web=True, port=9877, web_port=9091)[:-5]
        assert cmd[-2:] == ["--web-viewer-port", "9091"] and str(rrd) not in cmd
    else:
        assert cmd == viewer.viewer_command(rrd)
    out = capsys.readouterr().out
    assert ("http://localhost:9091/?url=http%3A%2F%2Flocalhost%3A9877%2F" in out) == web


def test_replay_without_a_display_points_to_web(rrd, capsys, monkeypatch):
    monkeypatch.setattr(viewer, "wait_for_viewer", pytest.fail)
    monkeypatch.setattr(viewer.sys, "platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["replay", str(rrd)]) == 2
    assert "--web" in capsys.readouterr().err


def test_replay_reports_a_viewer_that_fails(rrd, capsys, monkeypatch):
    monkeypatch.setattr(viewer, "wait_for_viewer", lambda cmd: 1)
    monkeypatch.setenv("DISPLAY", ":0")
    assert main(["replay", str(rrd)]) == 1
    assert "exited with status 1" in capsys.readouterr().err


def test_replay_names_a_taken_viewer_port_in_one_line(rrd, capsys, monkeypatch):
    # the viewer would print its own "Address already in use" and exit 1
    import socket

    monkeypatch.setattr(viewer, "wait_for_viewer", pytest.fail)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["replay", str(rrd), "--web", "--web-port", str(port)]) == 2
    err = capsys.readouterr().err
    assert f"--web-port {port}: taken" in err and len(err.strip().splitlines()) == 1


def test_sigterm_stops_the_viewer_with_us(tmp_path):
    # a viewer left running holds its port; SIGTERM (and SIGHUP) stop it as Ctrl-C does,
    # and the command exits with 128 + 15
    import os
    import signal
    import sys
    import threading
    import time

    pid_file = tmp_path / "pid"
    child = f"import os, time; open({str(pid_file)!r}, 'w').write(str(os.getpid())); time.sleep(60)"
    threading.Timer(1.5, os.kill, (os.getpid(), signal.SIGTERM)).start()
    before = signal.getsignal(signal.SIGTERM)
    with pytest.raises(SystemExit) as info:
        viewer.wait_for_viewer([sys.executable, "-c", child])
    assert info.value.code == 128 + signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) is before  # our handler is put back
    pid = int(pid_file.read_text())
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        pytest.fail(f"the viewer (pid {pid}) outlived the SIGTERM")
