"""Content-addressed on-disk cache of road grids and tyre envelopes.

An entry's name is a hash of what determines it — the normalised road spec (or the bytes of
a CRG file), the arrays' role and :data:`CODE_VERSION` — so a changed road or a changed
generator never meets a stale entry; there is nothing to invalidate. Entries are ``.npz``
files written atomically (:func:`unsprung.fileio.atomic_write`) and carry a SHA-256 of their
array, so a truncated or corrupted file is detected, regenerated and overwritten; the
wheel-centre surface grids the simulations read are plain ``.npy`` files memory-mapped by
every process that uses them (:func:`load_mapped`). A cache
that cannot be written (read-only, full) is skipped: the cache only ever saves time.

The directory is ``$UNSPRUNG_CACHE_DIR`` or ``~/.cache/unsprung``, entries under ``roads/``.
It is bounded: after each entry written, the least recently used ones (an entry read is
touched) are removed until the cache holds at most ``$UNSPRUNG_CACHE_MAX_MB`` (default
:data:`DEFAULT_MAX_MB`) — a process that has an entry mapped keeps reading it.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from unsprung.errors import InputError
from unsprung.fileio import atomic_write, ensure_dir

#: Bump when a change to synthesis, features, CRG import or envelope changes their output.
CODE_VERSION = "road-1"
ENV_VAR = "UNSPRUNG_CACHE_DIR"
MAX_ENV_VAR = "UNSPRUNG_CACHE_MAX_MB"
#: The cache's default bound, MB: the default comparison's roads and surfaces take a few
#: hundred MB (342 MB after ``unsprung bench``, README), so this holds them several times
#: over before any entry is rebuilt.
DEFAULT_MAX_MB = 2000.0


def cache_dir() -> Path:
    """The cache directory for roads (not created)."""
    root = os.environ.get(ENV_VAR) or os.path.join(os.path.expanduser("~"), ".cache", "unsprung")
    return Path(root) / "roads"


def digest(*parts: object) -> str:
    """A 32-hex-digit SHA-256 of JSON-serialised parts (bytes are hashed as they are)."""
    h = hashlib.sha256(CODE_VERSION.encode())
    for part in parts:
        h.update(b"\x00")
        h.update(part if isinstance(part, bytes) else json.dumps(part, sort_keys=True).encode())
    return h.hexdigest()[:32]


def _array_digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def load(key: str, shape: tuple[int, ...]) -> np.ndarray | None:
    """The cached array ``key`` if present, intact and of ``shape``; else ``None``."""
    try:
        with np.load(path_of(key), allow_pickle=False) as data:
            array = data["array"]
            stored = str(data["sha256"])
    except Exception:  # missing, truncated, not a zip, wrong members: regenerate
        return None
    if array.shape != tuple(shape) or array.dtype != np.float64:
        return None
    if _array_digest(array) != stored:
        return None
    _touch(path_of(key))
    return array


def store(key: str, array: np.ndarray) -> bool:
    """Write ``array`` under ``key`` atomically; returns whether it was written."""
    array = np.ascontiguousarray(array, dtype=np.float64)
    try:
        ensure_dir(cache_dir())
        with atomic_write(path_of(key), "wb") as fh:
            np.savez(fh, array=array, sha256=np.array(_array_digest(array)))
    except (OSError, InputError):
        return False
    prune(keep=path_of(key))
    return True


def load_mapped(key: str, shape: tuple[int, ...], dtype) -> np.ndarray | None:
    """The entry ``key`` stored by :func:`store_mapped`, memory-mapped read-only, if its
    header gives ``shape`` and ``dtype`` and the file holds all of it; else ``None``.

    Mapped entries are shared by every process that maps them (the page cache holds one
    copy) and only the pages a lookup touches are read. They carry no content hash, since
    checking one would read every page: a truncated file is caught by its size, and an entry
    can be removed with ``unsprung cache clear``.
    """
    try:
        array = np.load(mapped_path_of(key), mmap_mode="r", allow_pickle=False)
    except Exception:  # missing, truncated, not an .npy: regenerate
        return None
    if array.shape != tuple(shape) or array.dtype != np.dtype(dtype):
        return None
    _touch(mapped_path_of(key))
    return array


def store_mapped(key: str, array: np.ndarray) -> bool:
    """Write ``array`` under ``key`` as a plain ``.npy`` atomically (for :func:`load_mapped`)."""
    try:
        ensure_dir(cache_dir())
        with atomic_write(mapped_path_of(key), "wb") as fh:
            np.save(fh, np.ascontiguousarray(array), allow_pickle=False)
    except (OSError, InputError):
        return False
    prune(keep=mapped_path_of(key))
    return True


def max_bytes() -> int:
    """The cache's bound, bytes (``$UNSPRUNG_CACHE_MAX_MB``, else :data:`DEFAULT_MAX_MB`).

    Raises
    ------
    InputError
        If the variable is set to anything but a positive number.
    """
    text = os.environ.get(MAX_ENV_VAR)
    if not text:
        return int(DEFAULT_MAX_MB * 1e6)
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise InputError(f"{MAX_ENV_VAR}={text!r}: must be a positive number of MB")
    return int(value * 1e6)


def prune(keep: Path | None = None) -> int:
    """Remove the least recently used entries until the cache is within :func:`max_bytes`;
    never ``keep`` (the entry just written). Returns the bytes removed."""
    limit = max_bytes()
    sized = []
    for path in entries():
        try:
            sized.append((path, path.stat().st_size))
        except FileNotFoundError:
            continue
    total = sum(n for _, n in sized)
    removed = 0
    for path, n in sized:  # oldest first
        if total <= limit:
            break
        if path == keep:
            continue
        try:
            path.unlink()
        except FileNotFoundError:  # another process removed it
            pass
        total -= n
        removed += n
    return removed


def _touch(path: Path) -> None:
    """Mark an entry as used now (its modification time is the cache's recency)."""
    try:
        os.utime(path)
    except OSError:  # a read-only cache: nothing to keep track of
        pass


def mapped_path_of(key: str) -> Path:
    """Where the mapped entry ``key`` lives (it may not exist)."""
    return cache_dir() / f"{key}.npy"


def path_of(key: str) -> Path:
    """Where the entry ``key`` lives (it may not exist)."""
    return cache_dir() / f"{key}.npz"


def entries() -> list[Path]:
    """The cache's entries (``*.npz`` and mapped ``*.npy`` under :func:`cache_dir`), least
    recently used first."""
    root = cache_dir()
    if not root.is_dir():
        return []
    dated = []
    for path in [*root.glob("*.npz"), *root.glob("*.npy")]:
        try:
            dated.append((path.stat().st_mtime, path))
        except FileNotFoundError:  # another process removed it meanwhile
            continue
    return [path for _, path in sorted(dated)]


def clear() -> tuple[int, int]:
    """Delete every entry; returns (entries, bytes) removed. Nothing else is touched."""
    count = size = 0
    for path in entries():
        try:
            n = path.stat().st_size
            path.unlink()
        except FileNotFoundError:  # another process removed it
            continue
        count, size = count + 1, size + n
    return count, size
