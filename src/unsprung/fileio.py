"""Atomic file output: a result appears under its final name whole, or not at all.

Every writer in the package goes through :func:`atomic_write` (or the helpers built on
it): data goes to a temporary file in the destination directory, is flushed and fsynced,
then renamed over the final name, so an interrupt or a full disk never leaves a partial
file with a final name.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from unsprung.errors import InputError


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def read_text(path: str | os.PathLike, kind: str = "text file") -> str:
    """The UTF-8 text of an input file (a BOM is dropped), or :class:`InputError`.

    The error names the file and, for bytes that are not UTF-8, the line and the offset;
    ``kind`` says what the file should have been ("CSV file", "road file").
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a {kind}") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError(
            f"{path}: line {line}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset"
            f" {exc.start})"
        ) from None


def read_toml(path: str | os.PathLike, kind: str = "TOML file") -> dict:
    """The parsed TOML of an input file, or :class:`InputError` naming the file (and, for
    invalid TOML, tomllib's line and column)."""
    text = read_text(path, kind)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{Path(path)}: invalid TOML: {exc}") from None


def ensure_dir(path: str | os.PathLike) -> Path:
    """Create ``path`` (and parents) as a directory, or raise :class:`InputError`."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{path}: cannot create the output directory: {exc.strerror}") from None
    if not path.is_dir():
        raise InputError(f"{path}: output path exists and is not a directory")
    return path


def require_parent_dir(path: str | os.PathLike) -> Path:
    """``path``, if the directory it is to be written in exists; else :class:`InputError`."""
    path = Path(path)
    if not path.parent.is_dir():
        raise InputError(f"{path}: output directory {path.parent} does not exist")
    return path


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "w", **open_kwargs: Any) -> Iterator[IO]:
    """Open a temporary file beside ``path``; rename it onto ``path`` on success.

    On any exception (including ``KeyboardInterrupt``) the temporary file is removed and
    ``path`` is left as it was.
    """
    path = Path(path)
    if "b" not in mode:
        open_kwargs.setdefault("encoding", "utf-8")
        open_kwargs.setdefault("newline", "")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    # mkstemp makes the file private (0600); give it the mode a plain open() would
    os.chmod(tmp, 0o666 & ~_UMASK)
    try:
        with os.fdopen(fd, mode, **open_kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    with atomic_write(path, "w") as fh:
        fh.write(text)


def write_marked_block(path: str | os.PathLike, marker: str, text: str) -> None:
    """Replace what stands between ``<!-- marker -->`` and ``<!-- /marker -->`` in the page
    ``path`` with ``text`` (atomically): how the scripts write their tables into docs/.

    Raises
    ------
    InputError
        If the page has no such pair of markers.
    """
    import re

    from unsprung.errors import InputError

    pattern = re.compile(
        rf"(<!-- {re.escape(marker)} -->\n)(.*?)(<!-- /{re.escape(marker)} -->)", re.S
    )
    page = Path(path).read_text(encoding="utf-8")
    if not pattern.search(page):
        raise InputError(f"{path}: no <!-- {marker} --> … <!-- /{marker} --> markers")
    write_text(path, pattern.sub(lambda m: m[1] + text + "\n" + m[3], page))


def write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically."""
    with atomic_write(path, "wb") as fh:
        fh.write(data)


def write_json(path: str | os.PathLike, obj: Any) -> None:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")
