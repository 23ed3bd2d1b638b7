"""Faults injected: NaN sensors, raising and saturating controllers, unwritable and full
output, interrupts. Each ends with a clear report and whole outputs."""

import csv
import io
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from unsprung.car.plant import FullCarPlant
from unsprung.car.simulate import simulate_batch
from unsprung.cli import main
from unsprung.control.controllers import ActiveSkyhook, Controller
from unsprung.errors import InputError
from unsprung.study import compare
from unsprung.study.compare import CompareSettings, run_compare

SHORT_ROAD = """name = "short"
description = "16 m of ISO C for fault tests"
length_m = 16.0
width_m = 4.0
seed = 11
lead_in_m = 8.0
taper_m = 1.0
run_out_m = 6.0
[surface.iso8608]
class = "C"
"""


@pytest.fixture
def short_road(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(SHORT_ROAD)
    return path


class Raises(Controller):
    name = "raises"

    def force(self, s):
        if s.zs_dot[0, 0] != 0.0:  # fails on the first real input, after the first step
            raise ZeroDivisionError("a bug in a law")
        return np.zeros_like(s.zs_dot)


class Saturates(Controller):
    name = "saturates"

    def force(self, s):
        return np.full_like(s.zs_dot, 1e6)


def test_nan_from_a_sensor_fails_that_car_with_a_clear_reason(short_road, monkeypatch):
    original = FullCarPlant.sense

    def faulty_sense(self):
        state = original(self)
        if self.batch.bind("time")[0] > 0.5:
            state.zs_dot[0, 2] = np.nan  # the rl sprung velocity of car 0 goes bad
        return state

    monkeypatch.setattr(FullCarPlant, "sense", faulty_sense)
    runs = simulate_batch(short_road, 36.0, [ActiveSkyhook])
    err = runs[0].error
    assert err is not None and "corner rl" in str(err) and "sensed signal is not finite" in str(err)
    assert 0.5 < err.time_s < 0.6


def test_a_controller_that_raises_fails_its_cars_only(short_road):
    runs = simulate_batch(short_road, 36.0, ["passive", Raises, "uns"])
    assert runs[0].ok and runs[2].ok
    assert "controller 'raises' raised ZeroDivisionError: a bug in a law" in str(runs[1].error)


def test_saturated_actuators_are_clipped_and_reported(short_road):
    (run,) = simulate_batch(short_road, 36.0, [Saturates])
    assert run.ok
    np.testing.assert_allclose(run.trace.f_c, 6000.0)  # the actuator's ±6 kN
    assert run.kpis["saturation"] == pytest.approx(1.0)
    assert run.kpis["e_c"] == pytest.approx(6000.0)


def test_output_under_a_regular_file_is_a_one_line_error(tmp_path, short_road, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    status = main(
        [
            "compare",
            "--roads",
            str(short_road),
            "--speeds",
            "36",
            "--out",
            str(blocker / "out"),
            "--no-rrd",
        ]
    )
    err = capsys.readouterr().err
    assert status == 2 and "cannot create the output directory" in err
    assert len(err.strip().splitlines()) == 1


def _no_temporaries(directory):
    return [p for p in directory.rglob("*") if p.name.endswith(".tmp")]


def test_a_disk_that_fills_up_loses_nothing_already_written(tmp_path, short_road, monkeypatch):
    out = tmp_path / "out"
    settings = CompareSettings(
        roads=[str(short_road)],
        speeds=[36.0, 72.0],
        controllers=["passive", "sh"],
        out=out,
        rrd=False,
        jobs=1,
    )
    run_compare(settings)  # a complete result to compare against
    before = (out / "kpis.csv").read_text()
    import unsprung.fileio as fileio

    real_fsync, calls = os.fsync, {"n": 0}

    def full_disk(fd):
        calls["n"] += 1
        if calls["n"] > 4:  # the second batch's writes fail part-way
            raise OSError(28, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(fileio.os, "fsync", full_disk)
    with pytest.raises(OSError, match="No space left"):
        run_compare(settings)
    # the first batch's tables (4 files) went out whole; the second batch's kpis.csv did not
    # go out at all: the file under the final name is the whole first-batch table, not half
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [r["speed_kmh"] for r in rows] == ["36", "36"] and all(r["status"] == "ok" for r in rows)

    def no_wall_time(text):
        return [line.rsplit(",", 1)[0] for line in text.splitlines()]

    assert no_wall_time(before)[:3] == no_wall_time((out / "kpis.csv").read_text())
    assert _no_temporaries(out) == []


def test_full_disk_at_the_cli_is_one_line_exit_1(tmp_path, short_road, capsys, monkeypatch):
    import unsprung.fileio as fileio

    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fileio.os, "fsync", full_disk)
    status = main(
        [
            "compare",
            "--roads",
            str(short_road),
            "--speeds",
            "36",
            "--controllers",
            "passive",
            "--out",
            str(tmp_path / "o"),
            "--no-rrd",
            "--jobs",
            "1",
        ]
    )
    err = capsys.readouterr().err
    assert status == 1 and "No space left on device" in err and "Traceback" not in err


def test_an_interrupt_leaves_whole_outputs_and_a_rerun_matches(tmp_path, short_road, monkeypatch):
    out = tmp_path / "out"
    settings = CompareSettings(
        roads=[str(short_road)],
        speeds=[36.0, 72.0],
        controllers=["passive", "uns"],
        out=out,
        rrd=True,
        jobs=1,
    )

    class InterruptInTheSecondBatch(compare.StudyProgress):
        def batch(self, key, label, share, car_steps):
            if key == 1 and share > 0.5:  # the 36 km/h batch (longer) is the first, key 0
                raise KeyboardInterrupt

    monkeypatch.setattr(compare, "StudyProgress", InterruptInTheSecondBatch)
    with pytest.raises(KeyboardInterrupt):
        run_compare(settings, progress=io.StringIO())
    monkeypatch.undo()
    rows = list(csv.DictReader((out / "kpis.csv").open()))
    assert [r["speed_kmh"] for r in rows] == ["36", "36"]  # the first batch, whole
    assert len(list((out / "runs").glob("*.rrd"))) == 2
    assert _no_temporaries(out) == []
    run_compare(settings)
    again = (out / "kpis.csv").read_text()
    fresh = tmp_path / "fresh"
    run_compare(CompareSettings(**{**settings.__dict__, "out": fresh}))

    # identical KPIs (the wall-time column aside)
    def no_wall_time(text):
        return [line.rsplit(",", 1)[0] for line in text.splitlines()]

    assert no_wall_time(again) == no_wall_time((fresh / "kpis.csv").read_text())


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_sigint_to_a_parallel_compare(tmp_path, short_road):
    # a real Ctrl-C to the command with worker processes: exit 130, one line, no workers left
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "unsprung",
        "compare",
        "--roads",
        str(short_road),
        "flat",
        "--speeds",
        "10",
        "--controllers",
        *("passive", "sh", "uns", "gh", "hybrid", "lqr", "frs", "stft"),
        "--out",
        str(out),
        "--jobs",
        "2",
        "--no-rrd",
    ]
    # eight controllers make the flat road's batch about 15 s of work on this machine (three
    # took 8 s, close enough to a fixed wait to race); the interrupt comes 2 s after the
    # output directory appears, i.e. once the inputs are validated and the workers start
    # a shell that starts jobs in the background hands them SIGINT ignored (and Python then
    # never turns it into KeyboardInterrupt): give the command Ctrl-C as a terminal would
    proc = subprocess.Popen(
        cmd, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, preexec_fn=_default_sigint
    )
    deadline = time.monotonic() + 60
    while not out.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(2.0)
    assert proc.poll() is None, "the comparison ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "unsprung: interrupted"
    assert _no_temporaries(out) == []
    leftover = subprocess.run(["pgrep", "-f", str(out)], capture_output=True, text=True)
    assert leftover.stdout.strip() == ""


def test_bad_sim_config_names_the_field():
    from unsprung.car.simulate import SimConfig

    with pytest.raises(InputError, match="timestep must be a number in"):
        SimConfig(timestep=-1.0)
    with pytest.raises(InputError, match="control_every must be an integer"):
        SimConfig(control_every=1.5)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        # 1.9 m < the 1.6 m track + 2 × 0.2 m of room: refused, not "left the road" later
        (("width_m = 4.0", "width_m = 1.9"), ["width_m 1.9 m", "too narrow", "2 m"]),
        # no lead-in and a 1 m taper: the scored section starts at 1 m, but the car's front
        # axle starts 1 m + its wheelbase onto the road
        (("lead_in_m = 8.0", "lead_in_m = 0.0"), ["starts at 1 m", "lengthen lead_in_m"]),
    ],
)
def test_a_road_the_car_cannot_drive_is_refused_before_any_run(tmp_path, change, words):
    path = tmp_path / "bad.toml"
    path.write_text(SHORT_ROAD.replace(*change))
    with pytest.raises(InputError) as err:
        simulate_batch(path, 60.0, ["passive"])
    assert str(path) in str(err.value) and all(w in str(err.value) for w in words)
    out = tmp_path / "never"
    argv = ["compare", "--roads", "flat", str(path), "--speeds", "60", "--out", str(out)]
    assert main([*argv, "--controllers", "passive"]) == 2
    assert not out.exists()
