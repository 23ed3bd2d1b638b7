"""Reading measured or simulated acceleration records from CSV, with strict validation.

A record is a CSV file with a header row, a time column (s) and one or more acceleration
columns (m/s²). Every problem is reported as an :class:`~unsprung.errors.InputError`
naming the file, the column and, where it applies, the line (1-based, header = line 1).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from unsprung.errors import InputError
from unsprung.fileio import read_text
from unsprung.metrics.weighting import MIN_SAMPLE_RATE_HZ

#: Relative deviation of a time step from the median step still counted as uniform. CSV
#: writers round time stamps; 1 % of a step is far above rounding to 6 significant digits
#: and far below a dropped sample (100 %).
UNIFORM_STEP_TOLERANCE = 0.01

#: Shortest record scored, s: one period of 0.5 Hz, the low edge of the Wk/Wv band. A
#: shorter record cannot hold the vibration the weighting is built for; its dose would be
#: a number without a meaning.
MIN_DURATION_S = 2.0


@dataclass(frozen=True)
class Record:
    """One uniformly sampled signal read from a file, and the rows of it that are scored
    (all, unless it was read with ``scored``: a trace's scored section, the rows before it
    the weightings' run-in)."""

    path: Path
    column: str
    t: np.ndarray
    values: np.ndarray
    fs_hz: float
    scored: slice = field(default_factory=lambda: slice(None))

    @property
    def duration_s(self) -> float:
        """Length of the scored rows ``n / fs``, s (each sample stands for one step), to the
        nanosecond (an fs estimated from time stamps would print 19.999999999999574 for 20 s)."""
        return round(len(range(self.values.size)[self.scored]) / self.fs_hz, 9)


def _read_text(path: Path) -> str:
    text = read_text(path, "CSV file")
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise InputError(f"{path}: line {line}: NUL byte in a text file")
    return text


def _parse_rows(path: Path, text: str) -> tuple[list[str], list[tuple[int, list[str]]]]:
    if not text.strip():
        raise InputError(f"{path}: empty file (expected a header row and data rows)")
    reader = csv.reader(io.StringIO(text))
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    try:
        for row in reader:
            if not row or all(not c.strip() for c in row):
                continue
            if header is None:
                header = [c.strip() for c in row]
                continue
            rows.append((reader.line_num, row))
    except csv.Error as exc:
        raise InputError(f"{path}: line {reader.line_num}: malformed CSV: {exc}") from None
    if header is None:  # every line blank or only separators
        raise InputError(f"{path}: no header row (every line is blank)")
    for line, row in rows:
        if len(row) > len(header) and any(c.strip() for c in row[len(header) :]):
            raise InputError(
                f"{path}: line {line}: {len(row)} fields, the header has {len(header)}"
            )
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise InputError(f"{path}: header: column {dup!r} appears twice")
    if not rows:
        raise InputError(f"{path}: no data rows after the header")
    return header, rows


def _column(path: Path, name: str, index: int, rows: list[tuple[int, list[str]]]) -> np.ndarray:
    out = np.empty(len(rows))
    for k, (line, row) in enumerate(rows):
        if index >= len(row):
            raise InputError(f"{path}: line {line}: column {name!r}: missing value")
        cell = row[index].strip()
        try:
            value = float(cell)
        except ValueError:
            raise InputError(
                f"{path}: line {line}: column {name!r}: not a number: {cell!r}"
            ) from None
        if not math.isfinite(value):
            raise InputError(f"{path}: line {line}: column {name!r}: value is {cell}")
        out[k] = value
    return out


def _sample_rate(path: Path, time_column: str, t: np.ndarray, lines: list[int]) -> float:
    if t.size < 2:
        raise InputError(f"{path}: column {time_column!r}: need at least 2 samples, got {t.size}")
    dt = np.diff(t)
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        k = bad[0] + 1
        raise InputError(
            f"{path}: line {lines[k]}: column {time_column!r}: time {t[k]:g} s does not increase"
            f" (previous {t[k - 1]:g} s)"
        )
    step = float(np.median(dt))
    off = np.flatnonzero(np.abs(dt - step) > UNIFORM_STEP_TOLERANCE * step)
    if off.size:
        k = off[0] + 1
        raise InputError(
            f"{path}: line {lines[k]}: column {time_column!r}: non-uniform sampling, step"
            f" {dt[k - 1]:g} s against the median {step:g} s"
        )
    fs = 1.0 / step
    if fs < MIN_SAMPLE_RATE_HZ:
        raise InputError(
            f"{path}: column {time_column!r}: sample rate {fs:g} Hz is below the"
            f" {MIN_SAMPLE_RATE_HZ:g} Hz that ISO weighting needs"
        )
    if t.size / fs < MIN_DURATION_S:
        raise InputError(
            f"{path}: column {time_column!r}: the record is {t.size / fs:g} s long; at least"
            f" {MIN_DURATION_S:g} s is needed (one period of the 0.5 Hz band edge)"
        )
    return fs


#: Time columns looked for when none is named: a record's ``t``, a trace's ``t_s``.
TIME_COLUMNS = ("t", "t_s")
#: The column that marks a trace's scored section (1 inside, 0 outside).
SCORED_COLUMN = "scored"


def read_record(
    path: str | Path,
    time_column: str | None = None,
    column: str | None = None,
    scored: bool = False,
) -> Record:
    """Read one acceleration column and its time base from a CSV file.

    Parameters
    ----------
    path : str or Path
        CSV file with a header row.
    time_column : str, optional
        Name of the time column, s; default the first of :data:`TIME_COLUMNS` the file has
        (``unsprung run --trace`` writes ``t_s``).
    column : str, optional
        Name of the signal column; default the first column that is not the time column.
    scored : bool
        Score only the rows whose :data:`SCORED_COLUMN` is 1, a trace's scored section, as
        ``unsprung run`` scores it: the record keeps every row (the weightings run in over
        those before) and its ``scored`` slice names them.

    Raises
    ------
    InputError
        Empty file, missing column, a row with more fields than the header, a value that is
        not a finite number, a time column that does not increase or is not uniform, a
        sample rate under 100 Hz, a record shorter than :data:`MIN_DURATION_S`, or with
        ``scored`` no scored column, scored rows that are not one stretch or shorter than
        :data:`MIN_DURATION_S`.
    """
    return next(iter(read_records(path, None if column is None else [column], time_column,
                                  scored).values()))  # fmt: skip


def read_records(
    path: str | Path,
    columns: list[str] | None,
    time_column: str | None = None,
    scored: bool = False,
) -> dict[str, Record]:
    """Read several signal columns of one CSV file on their shared time base: column →
    :class:`Record` (see :func:`read_record`; the file is parsed once). ``columns`` None:
    the first column that is not the time column."""
    path = Path(path)
    header, rows = _parse_rows(path, _read_text(path))
    if time_column is None:
        time_column = next((c for c in TIME_COLUMNS if c in header), TIME_COLUMNS[0])
    if time_column not in header:
        raise InputError(
            f"{path}: header: no time column {time_column!r} (columns: {', '.join(header)})"
        )
    skip = {time_column, SCORED_COLUMN} if scored else {time_column}
    others = [h for h in header if h not in skip]
    if columns is None:
        if not others:
            raise InputError(f"{path}: header: no signal column besides {time_column!r}")
        columns = others[:1]
    for column in columns:
        if column not in header or column in skip:
            raise InputError(
                f"{path}: header: no signal column {column!r} (columns: {', '.join(others)})"
            )
    rows_scored = _scored_rows(path, header, rows) if scored else slice(None)
    t = _column(path, time_column, header.index(time_column), rows)
    values = {c: _column(path, c, header.index(c), rows) for c in columns}  # a bad value first
    fs = _sample_rate(path, time_column, t, [line for line, _ in rows])
    n_scored = len(range(t.size)[rows_scored])
    if n_scored / fs < MIN_DURATION_S:
        raise InputError(
            f"{path}: column {SCORED_COLUMN!r}: the scored rows are {n_scored / fs:g} s long;"
            f" at least {MIN_DURATION_S:g} s is needed (one period of the 0.5 Hz band edge)"
        )
    return {c: Record(path, c, t, v, fs, rows_scored) for c, v in values.items()}


def _scored_rows(path: Path, header: list[str], rows: list) -> slice:
    """The one stretch of rows whose scored column is 1."""
    if SCORED_COLUMN not in header:
        raise InputError(
            f"{path}: header: no {SCORED_COLUMN!r} column to select the scored rows by"
            " (unsprung run --trace writes one)"
        )
    flags = _column(path, SCORED_COLUMN, header.index(SCORED_COLUMN), rows)
    inside = np.flatnonzero(flags == 1.0)
    if inside.size == 0:
        raise InputError(f"{path}: column {SCORED_COLUMN!r}: no row is 1 (nothing is scored)")
    if inside[-1] - inside[0] + 1 != inside.size:
        raise InputError(f"{path}: column {SCORED_COLUMN!r}: the rows at 1 are not one stretch")
    return slice(int(inside[0]), int(inside[-1]) + 1)
