"""Progress of long work: a bar with count and ETA on a terminal, plain lines otherwise.

On a terminal :class:`Progress` draws a tqdm bar; when the output is a file or a pipe (CI,
a log) it prints one line each time the work passes another ``every`` share (10 % by
default) and one at the end, naming what just finished — a log gets a handful of lines,
not a line per step.
"""

from __future__ import annotations

import math
import sys
import time


class Progress:
    """Count ``total`` units of work (runs, cars, tasks) as they complete.

    Parameters
    ----------
    total : float
        The amount of work (any unit; fractions allowed).
    unit : str
        What is counted, for the bar.
    stream : file, optional
        Default ``sys.stderr``.
    every : float
        Share of the work between two lines when not on a terminal.
    """

    def __init__(self, total: float, unit: str = "runs", stream=None, every: float = 0.1):
        self.stream = stream or sys.stderr
        self.total = max(float(total), 1e-12)
        self.unit = unit
        self.every = every
        self.done = 0.0
        self.t0 = time.perf_counter()
        self._next_line = every
        self._bar = None
        if self.stream.isatty():
            from tqdm import tqdm

            self._bar = tqdm(total=total, unit=f" {unit}", file=self.stream, dynamic_ncols=True)

    def update(self, amount: float, label: str = "") -> None:
        """``amount`` more work done; ``label`` names it (e.g. the road and speed)."""
        self.done += amount
        if self._bar is not None:
            self._bar.set_postfix_str(label, refresh=False)
            self._bar.update(amount)
            return
        share = self.done / self.total
        if share + 1e-9 >= self._next_line or self.done >= self.total:
            while self._next_line <= share + 1e-9:
                self._next_line += self.every
            elapsed = time.perf_counter() - self.t0
            eta = elapsed * (1 - share) / share if share > 0 else float("nan")
            text = f"{self.done:g}/{self.total:g} {self.unit} ({share:.0%})"
            print(
                f"{text}, {elapsed:.0f} s, ~{eta:.0f} s left: {label}".rstrip(": "),
                file=self.stream,
                flush=True,
            )

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


class StudyProgress:
    """Progress of a study run in batches: runs done, car-steps per second and an ETA.

    Batches report their share done as they run (in this process or, through Dask's
    events, from the workers): :meth:`batch`; and once finished: :meth:`finished`. The
    share of the work is weighted by each batch's cost (its simulated time), so the ETA
    does not wait for a batch to end. On a terminal one line is redrawn (at most every
    ``redraw_s``); otherwise a line is printed per finished batch, containing ``done (``,
    and one each time the work passes another tenth.
    The methods may be called from another thread (Dask's event loop): a lock guards them.

    Parameters
    ----------
    runs : int
        Runs of the study.
    costs : dict
        Batch key → its cost (any unit, the same for all).
    stream : file, optional
        Default ``sys.stderr``.
    """

    def __init__(self, runs: int, costs: dict, stream=None, redraw_s: float = 0.5):
        import threading

        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.runs, self.costs = runs, dict(costs)
        self.total = max(sum(self.costs.values()), 1e-12)
        self.redraw_s = redraw_s
        self.t0 = time.perf_counter()
        self.runs_done = 0
        self.costs_done = 0.0  # the finished batches' cost
        self.steps_done = 0  # car-steps of the finished batches
        self.share = {}  # batch key → its share done, running batches
        self.steps = {}  # batch key → its car-steps so far, running batches
        self.label = ""
        self._drawn = -math.inf
        self._next_line = 0.1  # off a terminal: the next tenth of the work to print a line at
        self._lock = threading.Lock()

    def start(self, text: str) -> None:
        """The first line: what is about to run."""
        with self._lock:
            print(text, file=self.stream, flush=True)

    def batch(self, key, label: str, share: float, car_steps: int) -> None:
        """A running batch's ``share`` done and its ``car_steps`` so far."""
        with self._lock:
            if key not in self.costs:
                return  # a late event of a finished batch
            self.share[key], self.steps[key], self.label = share, car_steps, label
            now = time.perf_counter()
            if self.tty and now - self._drawn >= self.redraw_s:
                self._drawn = now
                self._draw(f"{label} {share:.0%}")
            elif not self.tty and self.fraction() >= self._next_line:
                # off a terminal (a log): a line each tenth of the work, besides each batch's
                while self._next_line <= self.fraction():
                    self._next_line += 0.1
                print(f"{self.fraction():.0%} of all, {self._status()}", file=self.stream,
                      flush=True)  # fmt: skip

    def finished(self, key, label: str, runs: int, car_steps: int | None = None) -> None:
        """A batch is done: its ``runs`` and its ``car_steps`` (None: as it last reported)."""
        with self._lock:
            self.costs_done += self.costs.pop(key, 0.0)
            self.share.pop(key, None)
            last = self.steps.pop(key, 0)
            car_steps = last if car_steps is None else car_steps
            self.runs_done += runs
            self.steps_done += car_steps
            if self.tty:
                self._draw(f"{label} done")
            else:
                print(f"{label} done ({self.fraction():.0%} of all), {self._status()}",
                      file=self.stream, flush=True)  # fmt: skip

    def fraction(self) -> float:
        """The share of all the work done, batches weighted by cost."""
        running = sum(self.costs[k] * s for k, s in self.share.items() if k in self.costs)
        return min(1.0, (self.costs_done + running) / self.total)

    def eta_s(self) -> float:
        """Seconds left at the rate so far (NaN before any work is done)."""
        share = self.fraction()
        elapsed = time.perf_counter() - self.t0
        return elapsed * (1 - share) / share if share > 0 else math.nan

    def car_steps_per_s(self) -> float:
        elapsed = time.perf_counter() - self.t0
        return (self.steps_done + sum(self.steps.values())) / elapsed if elapsed > 0 else 0.0

    def _status(self) -> str:
        eta = self.eta_s()
        left = f"~{_clock(eta)} left" if math.isfinite(eta) else "estimating"
        rate = self.car_steps_per_s()
        return f"{self.runs_done}/{self.runs} runs, {rate / 1e3:.1f} k car-steps/s, {left}"

    def _draw(self, what: str) -> None:
        line = f"{self._status()} · {what}"
        print(f"\r{line[:118]:118s}", end="", file=self.stream, flush=True)

    def close(self) -> None:
        with self._lock:
            if self.tty:
                print(file=self.stream, flush=True)


def _clock(seconds: float) -> str:
    """``m:ss`` (or ``h:mm:ss``) of ``seconds``."""
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    return f"{h}:{rest // 60:02d}:{rest % 60:02d}" if h else f"{rest // 60}:{rest % 60:02d}"
