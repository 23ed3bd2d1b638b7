"""``unsprung sweep``: specs checked before any run, the engine on a local cluster and on a real
``dask scheduler`` with ``dask worker`` processes, a worker killed mid-sweep, an interrupted
sweep resumed.

Every sweep here drives the car over 20 m of ISO 8608 class C at 60 km/h (about 3.7 k steps
a car), so a run takes well under a second and a test's time goes into the cluster itself.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from unsprung.car.config import SimConfig
from unsprung.car.simulate import simulate
from unsprung.cli import main
from unsprung.metrics.doubt import assess
from unsprung.road.variant import RoadVariant
from unsprung.study.sweep.batch import kpi_columns
from unsprung.study.sweep.run import run_sweep
from unsprung.study.sweep.spec import plan_batches, read_sweep, run_id

ROAD = (
    'name = "short_c"\ndescription = "20 m of ISO C"\nlength_m = 20.0\nwidth_m = 4.0\n'
    "seed = 7\nlead_in_m = 10.0\ntaper_m = 2.0\nrun_out_m = 6.0\n"
    '[surface.iso8608]\nclass = "C"\n'
)
#: Columns that are the same on every machine and run (all but the wall time).
SAME = [c for c in kpi_columns() if c != "wall_time_s"]


#: The sweep machinery's own tests run the 1 ms physics step (half the default's steps):
#: what they test is the sweep, not the step.
STEP_S = 1e-3


def _spec(tmp_path: Path, axes: str, head: str = "") -> Path:
    (tmp_path / "short_c.toml").write_text(ROAD)
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'[sweep]\nname = "t"\n{head}\n[base]\nroad = "short_c.toml"\nspeed_kmh = 60\n'
        f"timestep = {STEP_S!r}\n[axes]\n{axes}\n"
    )
    return spec


def _table(out: Path) -> list[dict]:
    return pq.read_table(out / "runs.parquet").to_pylist()


def _kpis(rows: list[dict]) -> dict[str, tuple]:
    return {r["run_id"]: tuple(r[c] for c in SAME) for r in rows}


# ----------------------------------------------------------------------------- specs


def test_spec_expands_axes_and_drops_gains_a_law_does_not_have(tmp_path):
    spec = _spec(tmp_path, 'controller = ["passive", "sh", "lqr"]\nc_a = [400, 800]\nseed = [1, 2]')
    sweep = read_sweep(spec)
    # passive and LQR have no c_a: 2 seeds each; SH: 2 gains × 2 seeds
    combos = [(r["controller"], r["c_a"], r["seed"]) for r in sweep.runs]
    assert combos == [
        ("passive", None, 1),
        ("passive", None, 2),
        ("sh", 400, 1),
        ("sh", 400, 2),
        ("sh", 800, 1),
        ("sh", 800, 2),
        ("lqr", None, 1),
        ("lqr", None, 2),
    ]
    assert sweep.axes == ("controller", "c_a", "seed")
    assert len({run_id(r) for r in sweep.runs}) == 8


def test_latin_hypercube_covers_each_range_once_per_stratum(tmp_path):
    spec = _spec(tmp_path, 'controller = ["passive"]')
    spec.write_text(spec.read_text() + "[sample]\nsamples = 10\nseed = 3\nk_s = [20000, 40000]\n")
    values = np.array([r["k_s"] for r in read_sweep(spec).runs])
    # a Latin hypercube puts exactly one sample in each of the 10 equal strata of the range
    strata = np.floor((values - 20000) / 2000).astype(int)
    assert sorted(strata) == list(range(10))


def test_batches_share_model_and_speed_and_do_not_depend_on_the_cluster(tmp_path):
    spec = _spec(
        tmp_path, "speed_kmh = [30, 60]\nk_t = [2e5, 3e5]\nseed = [1, 2, 3]", "batch_size = 2"
    )
    runs = list(read_sweep(spec).runs)
    batches = plan_batches(runs, 2)
    assert sum(len(b.runs) for b in batches) == 12
    for b in batches:
        assert len(b.runs) <= 2
        assert len({(r["speed_kmh"], r["k_t"]) for r in b.runs}) == 1
    again = plan_batches(list(reversed(runs)), 2)
    assert {tuple(run_id(r) for r in b.runs) for b in batches} == {
        tuple(run_id(r) for r in b.runs) for b in again
    }


FATIGUE = "[base]\nroad = 'gerotek_fatigue'\nspeed_kmh = 60\n"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("[base]\nroad = 'gerotek_fatigue'\n", "base.speed_kmh is required"),
        (
            FATIGUE + "speed = 3\n",
            "unknown field base.speed",
        ),
        (
            FATIGUE + "[axes]\nseed = 3\n",
            "axes.seed must be a non-empty list",
        ),
        ("[base]\nroad = 'gerotek_fatigue'\nspeed_kmh = 500\n", "speed_kmh = 500"),
        ("[base]\nroad = 'nowhere'\nspeed_kmh = 60\n", "unknown road 'nowhere'"),
        (
            FATIGUE + "[axes]\ncontroller = ['sh', 'skyhook']\n",
            "unknown controller 'skyhook'",
        ),
        (
            FATIGUE + "[axes]\nk_s = [-5]\n",
            "k_s: must be in",
        ),
        # a value the car refuses is named where the spec sets it, not as the vehicle
        (FATIGUE + "[axes]\nm_u = [40, -5]\n", "axes.m_u = -5"),
        (FATIGUE + "m_u = -5\n", "base.m_u = -5"),
        (
            FATIGUE + "'road.surface.roughness.n' = 'steep'\n",
            "surface.roughness.n",
        ),
        (
            "[base]\nroad = 'gerotek_potholes'\nspeed_kmh = 60\n'road.surface.nothing' = 1\n",
            "surface.nothing",
        ),
        (
            FATIGUE + "[sample]\nsamples = 4\nk_s = [3, 1]\n",
            "sample.k_s must be a range",
        ),
        (
            FATIGUE + "psd_convention = 'per-hz'\n",
            "psd_convention must be one of",
        ),
        (
            FATIGUE + "[axes]\nsensing = ['ideal', 'perfect']\n",
            "sensing = 'perfect': SimConfig: sensing must be one of ideal, realistic",
        ),
        (
            FATIGUE + "actuator_lag_s = 1.5\n",
            "actuator_lag_s = 1.5",
        ),
        (
            FATIGUE + "control_rate_hz = 300\n",
            "control_rate_hz = 300: SimConfig: control_rate_hz 300 Hz is not a whole fraction",
        ),
        (
            FATIGUE + "[axes]\ncontroller = ['sh', 'uns']\n'param.alfa' = [0.3]\n",
            "param.alfa: no controller of the sweep (sh, uns) has a parameter 'alfa'",
        ),
        (
            FATIGUE + "[axes]\ncontroller = ['passive', 'lqr']\nc_a = [400]\n",
            "c_a: no controller of the sweep has an active gain",
        ),
        (FATIGUE + "envelope_scale = 9\n", "base.envelope_scale = 9: SimConfig: envelope_scale"),
        (FATIGUE + "[axes]\npsd_a_scale = [1, 0]\n", "axes.psd_a_scale = 0: road gerotek_fatigue"),
        (FATIGUE + "psd_n_offset = 3\n", "base.psd_n_offset = 3: road gerotek_fatigue: n_offset"),
        (
            FATIGUE + "'road.surface.features.*.spacing_m' = 1.5\n",
            "road.surface.features.*.spacing_m: no road of the sweep (gerotek_fatigue) has the",
        ),
        ("[base\nroad = 1\n", "invalid TOML"),
        ("[runs]\n", "unknown table [runs]"),
    ],
)
def test_bad_specs_exit_2_with_one_line_before_any_run(tmp_path, capsys, body, message):
    spec = tmp_path / "bad.toml"
    spec.write_text(body)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("unsprung: error: ") and message in err, err
    assert len(err.splitlines()) == 1
    assert not out.exists()


def test_a_road_field_applies_to_the_roads_that_have_it_and_reaches_their_variants(tmp_path):
    spec = tmp_path / "mixed.toml"
    spec.write_text(
        "[base]\nspeed_kmh = 60\npsd_a_scale = 2.0\npsd_n_offset = -0.25\n[axes]\n"
        "road = ['gerotek_fatigue', 'gerotek_parallel_corrugations']\n"
        "'road.surface.features.*.spacing_m' = [1.5]\n'road.surface.roughness.band_cpm.1' = [8]\n"
    )
    runs = {r["road"]: r for r in read_sweep(spec).runs}
    assert runs["gerotek_fatigue"]["road.surface.features.*.spacing_m"] is None
    assert runs["gerotek_parallel_corrugations"]["road.surface.features.*.spacing_m"] == 1.5
    from unsprung.study.sweep.spec import road_variant

    fatigue = road_variant(runs["gerotek_fatigue"]).spec().roughness
    assert (fatigue.A_m3, fatigue.n) == (pytest.approx(2 * 3.42e-5), pytest.approx(2.65))
    assert tuple(fatigue.band_cpm) == (0.1, 8.0)
    corrugations = road_variant(runs["gerotek_parallel_corrugations"]).spec()
    assert corrugations.features[0]["spacing_m"] == 1.5
    assert corrugations.roughness.A_m3 == pytest.approx(2 * 2.2e-6)


def test_a_table_is_not_overwritten_without_resume(tmp_path, capsys):
    spec = _spec(tmp_path, 'controller = ["passive"]')
    out = tmp_path / "out"
    out.mkdir()
    (out / "runs.parquet").write_bytes(b"mine")
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    assert "--resume" in capsys.readouterr().err
    assert (out / "runs.parquet").read_bytes() == b"mine"


# ----------------------------------------------------------------------------- the engine


def test_two_by_two_sweep_on_a_local_cluster(tmp_path, capsys):
    spec = _spec(tmp_path, 'controller = ["passive", "uns"]\nseed = [7, 8]', "batch_size = 2")
    sweep = read_sweep(spec)
    result = run_sweep(sweep, tmp_path / "out", workers=2)
    # progress off a terminal: lines from inside the batches as the workers report them
    # (not only when a batch ends), then one per batch
    lines = capsys.readouterr().err.splitlines()
    assert any(" of all, 0/4 runs" in line for line in lines), lines
    assert sum(" done (" in line for line in lines) == 2 and "4/4 runs" in lines[-1]
    rows = _table(tmp_path / "out")
    assert [(r["controller"], r["seed"], r["road_seed"]) for r in rows] == [
        ("passive", 7, 7),
        ("passive", 8, 8),
        ("uns", 7, 7),
        ("uns", 8, 8),
    ]
    assert all(r["status"] == "ok" for r in rows) and result.ran == 4 and not result.lost
    # each row is the run it names: the same case run alone in this process (a batch of one
    # car, so only the batch composition differs; 1e-9 allows the last bits of summation)
    road = RoadVariant(str(tmp_path / "short_c.toml"), seed=8).load()
    alone = simulate(road, 60.0, "uns", config=SimConfig().at_timestep(STEP_S)).kpis
    row = rows[3]
    for key in ("vdv_v", "a_peak", "sigma_fz", "e_c", "stop_hits"):
        assert row[key] == pytest.approx(alone[key], rel=1e-9), key
    # every row carries its doubt, graded from its own run checks
    for r in rows:
        assert (r["doubt"], r["doubt_reasons"]) == (assess(r).level, assess(r).reasons_text)
    # another seed is another road: the KPIs differ
    assert rows[0]["vdv_v"] != rows[1]["vdv_v"]
    csv_lines = (tmp_path / "out" / "runs.csv").read_text().splitlines()
    assert len(csv_lines) == 5 and csv_lines[0].startswith("run_id,road,")
    meta = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert meta["runs"] == 4 and meta["axes"] == ["controller", "seed"]


def _cluster(tmp_path: Path, workers: int):
    """A `dask scheduler` on 127.0.0.1 (a port it picks) and `workers` `dask worker`s."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    info = tmp_path / "scheduler.json"
    bin_dir = Path(sys.executable).parent
    scheduler = subprocess.Popen(
        [bin_dir / "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard", "--scheduler-file", info],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while not info.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    address = json.loads(info.read_text())["address"]
    procs = [
        subprocess.Popen(
            [
                bin_dir / "dask",
                "worker",
                address,
                "--nthreads",
                "1",
                "--no-nanny",
                "--no-dashboard",
                "--host",
                "127.0.0.1",
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )  # fmt: skip
        for _ in range(workers)
    ]
    from distributed import Client

    with Client(address, timeout="30s") as client:
        client.wait_for_workers(workers, timeout=60)
    return address, scheduler, procs


def _stop(procs) -> None:
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()


AXES = 'controller = ["passive", "sh", "uns"]\nseed = [7, 8]'


def test_a_sweep_on_a_dask_scheduler_is_bit_identical_to_the_local_one(tmp_path):
    spec = _spec(tmp_path, AXES, "batch_size = 2")
    sweep = read_sweep(spec)
    run_sweep(sweep, tmp_path / "local", workers=1, progress=False)
    address, scheduler, workers = _cluster(tmp_path, 2)
    try:
        rc = main(["sweep", str(spec), "--out", str(tmp_path / "remote"), "--scheduler", address])
    finally:
        _stop([*workers, scheduler])
    assert rc == 0
    local, remote = _table(tmp_path / "local"), _table(tmp_path / "remote")
    assert [r["run_id"] for r in remote] == [r["run_id"] for r in local]
    assert _kpis(remote) == _kpis(local)  # exactly: same batches, same physics


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_row(tmp_path):
    # one car per task, so the kill falls inside a task and Dask must run it again elsewhere
    spec = _spec(tmp_path, AXES, "batch_size = 1")
    sweep = read_sweep(spec)
    run_sweep(sweep, tmp_path / "reference", workers=1, progress=False)
    address, scheduler, workers = _cluster(tmp_path, 2)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "unsprung", "sweep", str(spec), "--out", str(out),
           "--scheduler", address]  # fmt: skip
    try:
        sweep_proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 120
        while not (out / "runs.parquet").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert (out / "runs.parquet").exists(), sweep_proc.communicate()
        first_rows = len(_table(out))
        workers[0].send_signal(signal.SIGKILL)
        stdout, stderr = sweep_proc.communicate(timeout=180)
    finally:
        _stop([*workers, scheduler])
    assert workers[0].returncode == -signal.SIGKILL
    assert first_rows < 6, "the sweep had finished before the kill: no test"
    assert sweep_proc.returncode == 0, stderr
    rows = _table(out)
    ids = [r["run_id"] for r in rows]
    assert len(ids) == len(set(ids)) == 6
    assert _kpis(rows) == _kpis(_table(tmp_path / "reference"))


def test_resume_after_an_interrupt_gives_the_uninterrupted_table(tmp_path):
    spec = _spec(tmp_path, AXES, "batch_size = 1")
    sweep = read_sweep(spec)
    run_sweep(sweep, tmp_path / "whole", workers=1, progress=False)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "unsprung", "sweep", str(spec), "--out", str(out),
           "--workers", "1"]  # fmt: skip
    # Ctrl-C as a terminal delivers it, even under a shell that runs us with SIGINT ignored
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while not (out / "runs.parquet").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)  # Ctrl-C
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert b"--resume" in stderr
    partial = _table(out)  # readable: written whole
    assert 1 <= len(partial) < 6
    assert main(["sweep", str(spec), "--out", str(out), "--resume", "--workers", "1"]) == 0
    resumed, whole = _table(out), _table(tmp_path / "whole")
    assert [r["run_id"] for r in resumed] == [r["run_id"] for r in whole]
    assert _kpis(resumed) == _kpis(whole)
    # the rows from before the interrupt were kept, not run again
    before = {r["run_id"]: r["wall_time_s"] for r in partial}
    assert all(r["wall_time_s"] == before[r["run_id"]] for r in resumed if r["run_id"] in before)


def test_axes_blocks_are_a_union_of_factorials_one_unknown_at_a_time(tmp_path):
    (tmp_path / "short_c.toml").write_text(ROAD)
    spec = tmp_path / "gap.toml"
    spec.write_text(
        '[base]\nroad = "short_c.toml"\ncontroller = "passive"\n'
        "[[axes]]\nspeed_kmh = [10, 60]\n"
        "[[axes]]\nspeed_kmh = [10, 60]\nm_u = [40, 100]\n"
        "[[axes]]\nspeed_kmh = [60]\ntyre = ['rigid', 'enveloping']\n"
    )
    sweep = read_sweep(spec)
    combos = [(r["speed_kmh"], r["m_u"], r["tyre"]) for r in sweep.runs]
    # the baseline once per speed; the 60 km/h enveloping run of block 3 is the baseline
    assert combos == [
        (10, None, "enveloping"),
        (60, None, "enveloping"),
        (10, 40, "enveloping"),
        (10, 100, "enveloping"),
        (60, 40, "enveloping"),
        (60, 100, "enveloping"),
        (60, None, "rigid"),
    ]
    assert sweep.axes == ("speed_kmh", "m_u", "tyre")


def _square_or_fail(x):
    if x == 3:
        raise ValueError("three")
    return x * x


def test_a_task_that_raises_is_returned_and_the_others_complete():
    from unsprung.study.sweep.engine import Task, cluster, run_tasks

    got = {}
    tasks = [Task(_square_or_fail, (x,), f"x={x}", cost=x) for x in range(5)]
    with cluster(workers=1) as client:
        failed = run_tasks(client, tasks, lambda t, r: got.__setitem__(t.label, r))
    assert got == {"x=0": 0, "x=1": 1, "x=2": 4, "x=4": 16}
    assert [(t.label, str(e)) for t, e in failed] == [("x=3", "three")]


def test_progress_off_a_terminal_is_a_line_per_tenth_naming_the_work():
    import io

    from unsprung.study.progress import Progress

    stream = io.StringIO()
    bar = Progress(40, "runs", stream=stream)
    for i in range(20):
        bar.update(2, f"batch {i}")
    lines = stream.getvalue().splitlines()
    # 40 runs in steps of 2: a line at each 10 % (every 4 runs), the last at 100 %
    assert len(lines) == 10
    assert lines[0].startswith("4/40 runs (10%)") and lines[0].endswith("batch 1")
    assert lines[-1].startswith("40/40 runs (100%)")


def test_the_table_keeps_a_failed_runs_missing_counts(tmp_path):
    from unsprung.study.sweep.table import RunTable

    table = RunTable(tmp_path, ["run_id", "stop_hits", "c_a", "band", "status"])
    table.add(
        [
            {"run_id": "a", "stop_hits": 3, "c_a": None, "band": [0.1, 20.0], "status": "ok"},
            {
                "run_id": "b",
                "stop_hits": float("nan"),
                "c_a": 800,
                "band": None,
                "status": "failed",
            },
        ]
    )
    table.write()
    rows = _table(tmp_path)
    assert [r["stop_hits"] for r in rows] == [3, None]
    assert [r["c_a"] for r in rows] == [None, 800] and rows[0]["band"] == "[0.1, 20.0]"
    back = RunTable(tmp_path, table.columns)
    assert back.load() == 2 and back.rows["b"]["status"] == "failed"


def test_a_run_that_cannot_start_fails_alone_and_its_batch_mates_run(tmp_path):
    from unsprung.study.sweep.batch import run_batch

    spec = _spec(tmp_path, 'controller = ["passive", "frs"]\nc_a = [800, 3000]')
    runs = [dict(r) for r in read_sweep(spec).runs]  # passive, FRS at 800 and at 3000 N·s/m
    broken = dict(runs[0], seed=8, **{"road.surface.iso8608.class": "Z"})
    rows = run_batch([*runs, broken], str(spec))
    status = [(r["controller"], r["c_a"], r["status"]) for r in rows]
    assert status == [("passive", None, "ok"), ("frs", 800, "ok"), ("frs", 3000, "failed"),
                      ("passive", None, "failed")]  # fmt: skip
    # FRS's crossovers come from the corner's quarter car under UNS, whose negative hub
    # damping makes that loop unstable at 3000 N·s/m: the law cannot be designed
    assert "unstable" in rows[2]["error"] and "controller 'frs'" in rows[2]["error"]
    assert "surface.iso8608.class" in rows[3]["error"] and math.isnan(rows[3]["vdv_v"])
    assert rows[0]["vdv_v"] > 0 and rows[1]["vdv_v"] > 0


def test_an_unreachable_scheduler_is_one_line_and_nothing_is_written(tmp_path, capsys):
    spec = _spec(tmp_path, 'controller = ["passive"]')
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = tmp_path / "out"
    assert (
        main(["sweep", str(spec), "--out", str(out), "--scheduler", f"tcp://127.0.0.1:{port}"]) == 2
    )
    lines = capsys.readouterr().err.strip().splitlines()
    # the sweep's one-line announcement ("t: 1 runs"), then the error, one line
    assert lines[-1].startswith("unsprung: error: cannot reach the Dask scheduler at tcp://")
    assert len(lines) == 2 and lines[0] == "t: 1 runs"
    assert not out.exists()
