"""The table of a sweep: one row per run, as Parquet and CSV, rewritten whole as rows arrive.

Each write goes to a temporary file renamed over the old one
(:func:`unsprung.fileio.atomic_write`), so an interrupt at any moment leaves the previous
complete table. Rows are keyed by ``run_id``: a row that arrives twice is kept once, and
``--resume`` reads the table back to skip the runs it has.
"""

from __future__ import annotations

import math
from pathlib import Path

from unsprung.errors import InputError
from unsprung.fileio import atomic_write, write_text
from unsprung.tables import csv_text

PARQUET = "runs.parquet"
CSV = "runs.csv"


def sweep_rows(out: Path) -> list[dict]:
    """The rows of a sweep's ``out/runs.parquet`` in arrival order, as the page scripts read
    them; a missing or foreign table is an :class:`InputError` naming it."""
    path = Path(out) / PARQUET
    if not path.is_file():
        raise InputError(f"{path}: no such file (run the sweep first)")
    table = RunTable(out, [])
    table.load()
    return table.ordered()


class RunTable:
    """The rows of ``out/runs.parquet`` and ``out/runs.csv``, by run id, in arrival order."""

    def __init__(self, out: Path, columns: list[str]):
        self.out = Path(out)
        self.columns = list(columns)
        self.rows: dict[str, dict] = {}
        self.order: list[str] | None = None

    def load(self) -> int:
        """Read the existing table (for ``--resume``); the number of rows read."""
        import pyarrow.parquet as pq

        path = self.out / PARQUET
        if not path.exists():
            return 0
        try:
            table = pq.read_table(path)
        except Exception as exc:  # a table not written by us
            raise InputError(f"{path}: not a readable Parquet table: {exc}") from None
        if "run_id" not in table.column_names:
            raise InputError(f"{path}: no run_id column: not a sweep table")
        for row in table.to_pylist():
            self.rows[row["run_id"]] = row
        return len(self.rows)

    def keep(self, order: list[str]) -> None:
        """Keep only the rows of ``order`` (a sweep's run ids) and write them in that order."""
        self.order = list(order)
        self.rows = {k: self.rows[k] for k in self.order if k in self.rows}

    def add(self, rows: list[dict]) -> None:
        for row in rows:
            self.rows[row["run_id"]] = row

    def write(self) -> None:
        """Rewrite both files from the rows (atomically, each)."""
        import pyarrow.parquet as pq

        rows = self.ordered()
        with atomic_write(self.out / PARQUET, "wb") as f:
            pq.write_table(arrow_table(rows, self.columns), f)
        write_text(self.out / CSV, csv_text(self.columns, rows))

    def ordered(self) -> list[dict]:
        """The rows in the sweep's order (arrival order without one)."""
        if self.order is None:
            return list(self.rows.values())
        return [self.rows[k] for k in self.order if k in self.rows]


def _kind(values: list) -> str:
    present = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if present and all(isinstance(v, bool) for v in present):
        return "bool"
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return "int"
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return "float"
    return "str"


def arrow_table(rows: list[dict], columns: list[str]):
    """A ``pyarrow.Table`` of ``rows``: each column bool, int64, float64 or string."""
    import pyarrow as pa

    types = {"bool": pa.bool_(), "int": pa.int64(), "float": pa.float64(), "str": pa.string()}
    arrays, names = [], []
    for name in columns:
        values = [r.get(name) for r in rows]
        kind = _kind(values)
        if kind == "float":
            values = [math.nan if v is None else float(v) for v in values]
        elif kind == "int":  # a failed run's count is NaN: missing, in an integer column
            values = [None if isinstance(v, float) else v for v in values]
        elif kind == "str":
            values = [None if v is None else _text(v) for v in values]
        arrays.append(pa.array(values, type=types[kind]))
        names.append(name)
    return pa.table(arrays, names=names)


def _text(v) -> str:
    return v if isinstance(v, str) else repr(v) if isinstance(v, list | tuple) else str(v)
