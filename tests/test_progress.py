"""Progress of a study in batches: the runs done, car-steps per second and the ETA from the
batches' shares weighted by their cost, a line per tenth and per batch in a log, one line
redrawn on a terminal, and late reports of a finished batch ignored."""

import io

import pytest

from unsprung.study import progress as progress_module
from unsprung.study.progress import StudyProgress


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(progress_module.time, "perf_counter", c)
    return c


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_a_log_gets_a_line_per_tenth_and_per_batch_with_runs_rate_and_eta(clock):
    stream = io.StringIO()
    # two batches: "a" costs 3 (its 6 runs), "b" costs 1 (2 runs); 8 runs in all
    bar = StudyProgress(8, {"a": 3.0, "b": 1.0}, stream)
    bar.start("compare: 8 runs in 2 batches")
    clock.t += 10.0
    # a at half its work: 1.5 of 4 = 37.5 % of all, 6000 car-steps in 10 s
    bar.batch("a", "batch a", 0.5, 6000)
    assert bar.fraction() == pytest.approx(0.375)
    assert bar.eta_s() == pytest.approx(10.0 * 0.625 / 0.375)  # elapsed × left / done
    assert bar.car_steps_per_s() == pytest.approx(600.0)
    clock.t += 10.0
    bar.finished("b", "batch b", 2, 4000)  # b done: 1.5 + 1 of 4
    clock.t += 5.0
    bar.finished("a", "batch a", 6)  # a done, its car-steps as it last reported
    bar.batch("a", "batch a", 0.9, 9000)  # a late report of a finished batch: ignored
    lines = stream.getvalue().splitlines()
    assert lines == [
        "compare: 8 runs in 2 batches",
        # one line though three tenths were passed at once
        "38% of all, 0/8 runs, 0.6 k car-steps/s, ~0:17 left",
        "batch b done (62% of all), 2/8 runs, 0.5 k car-steps/s, ~0:12 left",
        "batch a done (100% of all), 8/8 runs, 0.4 k car-steps/s, ~0:00 left",
    ]


def test_a_terminal_gets_one_line_redrawn_at_most_twice_a_second(clock):
    stream = Tty()
    bar = StudyProgress(2, {0: 1.0}, stream, redraw_s=0.5)
    bar.batch(0, "flat at 36 km/h", 0.1, 100)  # drawn (the first)
    clock.t += 0.2
    bar.batch(0, "flat at 36 km/h", 0.2, 200)  # too soon: not drawn
    clock.t += 0.4
    bar.batch(0, "flat at 36 km/h", 0.3, 300)  # drawn
    bar.close()
    text = stream.getvalue()
    assert text.count("\r") == 2 and "\n" not in text.rstrip("\n")
    drawn = [d.rstrip() for d in text.split("\r") if d.strip()]
    assert drawn[0].startswith("0/2 runs") and drawn[0].endswith("flat at 36 km/h 10%")
    assert drawn[1].endswith("flat at 36 km/h 30%") and "estimating" not in drawn[1]
    assert "estimating" in StudyProgress(1, {0: 1.0}, Tty())._status()  # nothing done yet
