"""Recognising an ``.rrd`` file before handing it to the viewer."""

from __future__ import annotations

from pathlib import Path

from unsprung.errors import InputError

#: First bytes of every rerun ``.rrd`` stream: the ``RRF2`` file magic (rerun ≥ 0.18; the
#: four bytes after it are the writer's version, then the encoding options).
RRD_MAGIC = b"RRF2"


def check_rrd(path) -> Path:
    """Return ``path`` if it is a readable rerun recording, else raise :class:`InputError`.

    Only the header is checked (the file exists, is a file and starts with
    :data:`RRD_MAGIC`): enough to turn a wrong path or a renamed text file into one line
    before a viewer is started, without reading a large file.
    """
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if not path.is_file():
        raise InputError(f"{path}: not a file")
    try:
        with open(path, "rb") as fh:
            head = fh.read(len(RRD_MAGIC))
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from None
    if head != RRD_MAGIC:
        what = "empty" if not head else f"starts with {head!r}, not {RRD_MAGIC!r}"
        raise InputError(f"{path}: not a rerun recording (.rrd): {what}")
    return path
