"""A batch's record: the raw rows of every recorded step, kept in a temporary file.

:class:`Recorder` holds only the columns the traces use (:mod:`unsprung.car.trace` names
them afterwards). Each column block is one array of shape (cars, rows, columns), so a car's
trace reads its own part of the file and nothing else.

Why a file and not memory: a 10 km/h batch of ten cars records 61 288 steps × 10 cars ×
264 B = 162 MB, which was the largest part of a worker's peak memory. The arrays are
shared memory maps of temporary files (``unsprung-record-*`` in ``$TMPDIR``, their disk
space reserved before the run), unlinked as soon as they are mapped: nothing is left on
disk, whatever happens to the process. Every :data:`RELEASE_ROWS` rows, and after each
trace is built, the pages already written are dropped from the process
(``madvise(MADV_DONTNEED)``): for a shared file mapping that discards no data, the kernel
keeps it in its page cache (and writes it to the file when it needs the memory), and a
later read faults it back in. The process's own memory then holds a few pages per car of
the record instead of all of it.
"""

from __future__ import annotations

import mmap
import os
import tempfile

import numpy as np

from unsprung.car import kernels
from unsprung.errors import InputError

#: Rows between two releases of the written pages (about 1 MB of record per car).
RELEASE_ROWS = 4096


class _MappedArray:
    """A zero-filled array in a shared map of an unlinked temporary file."""

    def __init__(self, shape: tuple[int, ...], dtype) -> None:
        nbytes = max(1, int(np.prod(shape)) * np.dtype(dtype).itemsize)
        fd, path = tempfile.mkstemp(prefix="unsprung-record-")
        try:
            os.unlink(path)  # the map keeps the file; nothing is left behind, whatever happens
            if hasattr(os, "posix_fallocate"):
                # the disk blocks now: a full disk is an error here, not a SIGBUS mid-run
                os.posix_fallocate(fd, 0, nbytes)
            else:  # macOS: a sparse file
                os.ftruncate(fd, nbytes)
            self._map = mmap.mmap(fd, nbytes, flags=mmap.MAP_SHARED)
        except OSError as exc:
            raise InputError(
                f"no room for the batch's record ({nbytes / 1e6:.0f} MB) in "
                f"{os.path.dirname(path)}: {exc.strerror}; set TMPDIR to a directory with room"
            ) from None
        finally:
            os.close(fd)  # the map holds its own reference
        self.array = np.frombuffer(self._map, dtype=dtype, count=int(np.prod(shape)))
        self.array = self.array.reshape(shape)

    def release(self) -> None:
        """Drop the resident pages from this process (the data stays in the file)."""
        if hasattr(self._map, "madvise"):  # not on Windows: the pages just stay resident
            self._map.madvise(mmap.MADV_DONTNEED)


class Recorder:
    """Preallocated rows of every recorded step of a batch, per car.

    Everything is kept in single precision (7 significant digits, beyond any KPI's 4) but
    the forward position ``x``, in double (metres along a road of up to a few kilometres;
    single precision would resolve 0.1 mm there). The tyre load is built from the tyre
    joint's position (centimetres at most, resolved to 4e-9 m) with the 300 kN/m tyre:
    1e-3 N. Arrays are (cars, rows, columns): ``qpos`` every joint position, ``x`` the
    forward position, ``qvel`` (:attr:`vel_index`), ``sensors`` (:attr:`sensor_index`),
    ``ctrl`` (:attr:`ctrl_index`), ``mode`` and ``f_est`` per corner.
    """

    def __init__(self, plant, n_rows: int):
        n, model = plant.n_sim, plant.model
        #: qvel columns: forward speed, suspension rates, tyre rates, wheel spin rates, the
        #: body's angular velocity in its own frame (the free joint's rotational dofs)
        self.vel_index = np.concatenate(
            ([0], plant._v_susp, plant._v_tyre, plant._v_spin, [3, 4, 5])
        ).astype(np.intp)
        #: sensordata columns: the 16 corner z signals, CoG acceleration, wheel-centre heights,
        #: the hubs' forward speeds, the wheel centres' x and y, the seats' accelerometers
        #: (x, y, z per seat; none if the model has no seats)
        self.sensor_index = np.concatenate(
            (
                plant._i_sense[:16],
                [plant._i_cog_acc],
                plant._i_wheel_xy[:, 0] + 2,
                plant._i_hub_vel[:, 0],
                plant._i_wheel_xy[:, 0],
                plant._i_wheel_xy[:, 1],
                plant._i_seat,
            )
        ).astype(np.intp)
        #: ctrl columns: suspension forces, motor torques
        self.ctrl_index = np.concatenate((plant._a_damper, plant._a_motor)).astype(np.intp)
        self._maps = []
        self.qpos = self._array((n, n_rows, model.nq), np.float32)
        self.x = self._array((n, n_rows), np.float64)
        self.qvel = self._array((n, n_rows, self.vel_index.size), np.float32)
        self.sensors = self._array((n, n_rows, self.sensor_index.size), np.float32)
        self.ctrl = self._array((n, n_rows, self.ctrl_index.size), np.float32)
        self.mode = self._array((n, n_rows, 4), np.int8)
        self.f_est = self._array((n, n_rows, 4), np.float32)
        self.rows = 0

    def _array(self, shape: tuple[int, ...], dtype) -> np.ndarray:
        mapped = _MappedArray(shape, dtype)
        self._maps.append(mapped)
        return mapped.array

    def record(self, row: int, plant) -> None:
        """Store the plant's state now as ``row`` (compiled: one call for every car)."""
        kernels.record_row(
            row, plant.qpos, plant.qvel, plant.sensordata, plant.ctrl, plant.mode,
            plant.f_est, self.vel_index, self.sensor_index, self.ctrl_index, self.qpos,
            self.x, self.qvel, self.sensors, self.ctrl, self.mode, self.f_est,
        )  # fmt: skip
        self.rows = row + 1
        if self.rows % RELEASE_ROWS == 0:
            self.release()

    def release(self) -> None:
        """Drop the record's resident pages from the process; nothing recorded is lost."""
        for mapped in self._maps:
            mapped.release()
