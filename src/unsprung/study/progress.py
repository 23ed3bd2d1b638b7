"""Progress of long work: a bar with count and ETA on a terminal, plain lines otherwise.

On a terminal :class:`Progress` draws a tqdm bar; when the output is a file or a pipe (CI,
a log) it prints one line each time the work passes another ``every`` share (10 % by
default) and one at the end, naming what just finished — a log gets a handful of lines,
not a line per step.
"""

from __future__ import annotations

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
