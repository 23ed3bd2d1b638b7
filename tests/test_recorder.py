"""The batch record kept in a temporary file: what is read back, and what stays resident.

A fake plant stands in for :class:`~unsprung.car.plant.FullCarPlant`: the recorder reads
only its arrays and column indices, and the test needs to know every value it wrote.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from unsprung.car import recorder as recorder_module
from unsprung.car.recorder import Recorder

N_CARS, NQ, NV, NSENSOR, NCTRL = 3, 21, 20, 40, 12


def _plant(rng) -> SimpleNamespace:
    return SimpleNamespace(
        n_sim=N_CARS,
        model=SimpleNamespace(nq=NQ),
        _v_susp=np.array([6, 9, 12, 15]),
        _v_tyre=np.array([7, 10, 13, 16]),
        _v_spin=np.array([8, 11, 14, 17]),
        _i_sense=np.arange(2, 22),
        _i_cog_acc=30,
        _i_wheel_xy=np.array([[31, 32], [33, 34], [35, 36], [37, 38]]),
        _i_hub_vel=np.array([[22, 23, 24], [25, 26, 27], [28, 29, 39], [0, 1, 2]]),
        _i_seat=np.array([3, 4, 5, 6, 7, 8]),
        # not the first ctrl columns, so a record of the wrong ones shows
        _a_damper=np.array([3, 1, 2, 0]),
        _a_motor=np.array([8, 9, 11, 10]),
        qpos=np.zeros((N_CARS, NQ)),
        qvel=np.zeros((N_CARS, NV)),
        sensordata=np.zeros((N_CARS, NSENSOR)),
        ctrl=np.zeros((N_CARS, NCTRL)),
        mode=np.zeros((N_CARS, 4), dtype=np.int8),
        f_est=np.zeros((N_CARS, 4)),
    )


def _fill(plant, rng, row: int) -> None:
    plant.qpos[:] = rng.normal(size=plant.qpos.shape)
    plant.qpos[:, 0] = 1000.0 + row * 0.0167 + rng.normal(size=N_CARS) * 1e-6  # x along a road
    plant.qvel[:] = rng.normal(size=plant.qvel.shape)
    plant.sensordata[:] = rng.normal(size=plant.sensordata.shape)
    plant.ctrl[:] = rng.normal(size=plant.ctrl.shape) * 1000
    plant.mode[:] = rng.integers(0, 3, size=plant.mode.shape)
    plant.f_est[:] = rng.uniform(0, 20, size=plant.f_est.shape)


def test_the_record_reads_back_what_was_written_across_releases(monkeypatch):
    # releases every 5 rows: a release that dropped data (a private map, where
    # MADV_DONTNEED discards the pages) or rows written into the wrong car's block would
    # show as zeros or another car's values here
    monkeypatch.setattr(recorder_module, "RELEASE_ROWS", 5)
    rng = np.random.default_rng(7)
    plant = _plant(rng)
    n_rows = 23
    rec = Recorder(plant, n_rows)
    written = []
    for row in range(n_rows):
        _fill(plant, rng, row)
        rec.record(row, plant)
        written.append(
            {
                k: np.array(getattr(plant, k))
                for k in ("qpos", "qvel", "sensordata", "ctrl", "mode", "f_est")
            }
        )
        if row == 11:
            rec.release()  # as build_trace does: reads after it still see every row
    assert rec.rows == n_rows
    for row, w in enumerate(written):
        for car in range(N_CARS):
            # single precision, as documented, for all but x
            np.testing.assert_array_equal(rec.qpos[car, row], w["qpos"][car].astype(np.float32))
            assert rec.x[car, row] == w["qpos"][car, 0]  # x in double: bit for bit
            np.testing.assert_array_equal(
                rec.qvel[car, row], w["qvel"][car, rec.vel_index].astype(np.float32)
            )
            np.testing.assert_array_equal(
                rec.sensors[car, row], w["sensordata"][car, rec.sensor_index].astype(np.float32)
            )
            np.testing.assert_array_equal(
                rec.ctrl[car, row], w["ctrl"][car, rec.ctrl_index].astype(np.float32)
            )
            np.testing.assert_array_equal(rec.mode[car, row], w["mode"][car])
            np.testing.assert_array_equal(rec.f_est[car, row], w["f_est"][car].astype(np.float32))


def _record_rss_kb() -> int:
    """Resident kB of this process's maps of record files (Linux ``/proc/self/smaps``)."""
    total, inside = 0, False
    with open("/proc/self/smaps") as fh:
        for line in fh:
            head = line.split()
            if "-" in head[0] and len(head) >= 5 and ":" in head[3]:  # a mapping's header
                inside = "unsprung-record-" in line
            elif inside and head[0] == "Rss:":
                total += int(head[1])
    return total


def test_written_pages_leave_the_process_every_release_interval():
    # 16 000 rows × 3 cars of 21 float32 positions alone is 4 MB: without the periodic
    # release all of it would be resident at the end; with it, at most one interval
    # (4096 rows, 1 MB over the columns of 3 cars) plus the current pages
    rng = np.random.default_rng(3)
    plant = _plant(rng)
    n_rows = 16_000
    rec = Recorder(plant, n_rows)
    _fill(plant, rng, 0)
    for row in range(n_rows):
        rec.record(row, plant)
    full_kb = n_rows * N_CARS * (NQ * 4 + 8 + 9 * 4 + 21 * 4 + 8 * 4 + 4 + 4 * 4) / 1024
    resident = _record_rss_kb()
    assert resident < 0.35 * full_kb, (resident, full_kb)
    block = np.array(rec.qpos[1])  # reading a car back faults its pages in again ...
    assert _record_rss_kb() > resident
    rec.release()  # ... and a release drops them
    assert _record_rss_kb() < 64
    np.testing.assert_array_equal(block, rec.qpos[1])  # nothing lost


def test_a_full_disk_is_a_one_line_error_before_the_run(monkeypatch):
    # the record's disk space is reserved when it is made: with none left, the error names
    # the directory and the size instead of a SIGBUS when a page is first written mid-run
    import errno
    import os

    from unsprung.errors import InputError

    def full(fd, offset, length):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "posix_fallocate", full)
    with pytest.raises(InputError, match=r"no room for the batch's record \(\d+ MB\) in .*TMPDIR"):
        Recorder(_plant(np.random.default_rng(0)), 200_000)
