"""The benchmark runs and reports every figure; the fast paths agree with the plain ones."""

import csv
import itertools
import math
from pathlib import Path

import numpy as np

from unsprung.car.simulate import SimConfig, simulate_batch
from unsprung.road import load_road
from unsprung.study.bench.measure import run_bench
from unsprung.study.compare import CompareSettings, run_compare

KEYS = {
    "cpus", "plane_us", "road_us", "hfield_probe_us", "full_radius_us", "passive_us",
    "uns_us", "stft_us", "uns_real_time_factor", "stft_per_corner_us_1car",
    "stft_per_corner_us_10car", "peer_s_per_sim_s", "mujoco_s_per_sim_s", "peer_vdv_v",
    "mujoco_vdv_v", "one_run_peak_rss_mb", "ratio_closed_loop_uns_to_bare_road",
    "ratio_closed_loop_uns_to_bare_plane", "ratio_peer_to_mujoco_per_sim_s",
    "first_run_cold_s", "first_run_warm_s", "compile_s",
}  # fmt: skip


def test_the_bench_counts_physics_steps_not_recorded_rows():
    # a run's rows are control steps; MuJoCo's limit is per physics step: a short run's rows
    # times the physics steps a row holds are its simulated time over the physics step
    from unsprung.car.config import SimConfig
    from unsprung.car.simulate import simulate
    from unsprung.road import load_road
    from unsprung.study.bench.limit import physics_steps

    run = simulate(load_road("gerotek_fatigue").window(0.0, 12.0), 60.0, "passive")
    rows = run.trace.t.size
    steps = round(run.trace.t[-1] / SimConfig().timestep)
    assert physics_steps(rows) == steps and steps == 2 * rows  # 0.5 ms under 1 ms


def test_the_sweep_limit_is_timed_in_the_worker_through_each_batch_and_at_its_ends(
    monkeypatch,
):
    # the plugin times the plane step when a task enters and leaves "executing", not on the
    # worker's other transitions (a task is "waiting", "ready", "executing", "memory",
    # "released" in a worker), and at each call of sample() (a batch's progress reports);
    # each timing steps the bare plane car its steps from a rolling start, as the bench's
    # limit does in the main process (the steps are counted, not timed: a test's timings
    # move with the host's load)
    from types import SimpleNamespace

    import unsprung.study.bench.limit as limit
    from unsprung.study.bench.sweep import SAMPLE_WARMUP, PlaneClock, _clock_samples

    stepped = []

    def counted(model, data, n):
        stepped.append((n, float(data.qvel[0])))
        limit_steps(model, data, n)

    limit_steps = limit.mj_steps
    monkeypatch.setattr(limit, "mj_steps", counted)
    clock = PlaneClock(sample_steps=50, edge_steps=400)
    clock.setup(None)
    life = ["waiting", "ready", "executing", "memory", "released"]
    for key in ("a", "b"):
        for start, finish in itertools.pairwise(life):
            clock.transition(key, start, finish)
            if finish == "executing":
                clock.sample()
                clock.sample()
    assert len(clock.edges) == 4 and all(us > 0 for us in clock.edges)
    assert len(clock.samples) == 4 and all(us > 0 for us in clock.samples)
    # a sample: its warm-up from the rolling start, then its timed steps (the ends: theirs)
    rolling = limit.SPEED_KMH / 3.6
    sample = [(SAMPLE_WARMUP, rolling), (50, None)]
    assert [(n, v if n != 50 else None) for n, v in stepped] == (
        [(400, rolling), *sample, *sample, (400, rolling)] * 2
    )
    worker = SimpleNamespace(plugins={PlaneClock.name: clock})
    assert _clock_samples(worker) == (clock.samples, clock.edges)


def test_a_batch_calls_its_workers_sampler_at_each_progress_report(monkeypatch):
    # run_batch chains the worker's sampler (the bench's plane clock) after the progress
    # reporter, at each of the loop's reports; outside a worker there is none
    import unsprung.car.simulate as simulate_module
    import unsprung.study.sweep.batch as batch
    from unsprung.errors import InputError
    from unsprung.study.bench.sweep import bench_sweep_spec
    from unsprung.study.sweep.engine import worker_sampler
    from unsprung.study.sweep.spec import parse_sweep

    assert worker_sampler() is None
    calls = []
    monkeypatch.setattr(batch, "worker_sampler", lambda: lambda: calls.append("sample"))

    def reports_twice(cases, vehicle, cfg, progress, vehicle_params=None):
        progress(0.5, 10)
        progress(1.0, 20)
        raise InputError("stopped after two reports")

    monkeypatch.setattr(simulate_module, "simulate_cases", reports_twice)
    run = dict(parse_sweep(bench_sweep_spec(5), Path("bench.toml")).runs[0])
    rows = batch.run_batch([run], None)
    assert calls == ["sample", "sample"] and rows[0]["status"] == "failed"
    reported = []
    chained = batch._sampled(lambda share, steps: reported.append(share), lambda: calls.append(1))
    chained(0.25, 5)
    assert reported == [0.25] and calls[-1] == 1
    assert batch._sampled(print, None) is print


def test_the_scaling_bench_counts_physics_steps():
    # one car on the scaling bench's 30 m: its car-steps are the physics steps of its
    # simulated time (two a recorded row at the default 0.5 ms), as the limit counts them
    from unsprung.car.config import SimConfig
    from unsprung.car.simulate import simulate
    from unsprung.study.bench.scaling import SPEED_KMH, WINDOW_M, _measure

    row = _measure(1, 1)
    run = simulate(load_road("gerotek_fatigue").window(0.0, WINDOW_M), SPEED_KMH, "passive")
    assert row["car_steps"] == round(run.trace.t[-1] / SimConfig().timestep)
    assert row["car_steps_per_s"] == row["car_steps"] / row["loop_wall_s"]


def test_quick_benchmark_has_every_figure():
    res = run_bench(full=False, rounds=1)
    assert KEYS <= set(res)
    for key in KEYS:
        assert math.isfinite(res[key]) and res[key] > 0, key
    # the scipy peer is a cross-check too: the same car, the same UNS law, a small road
    assert abs(res["peer_vdv_v"] / res["mujoco_vdv_v"] - 1) < 0.05
    # the kernels are compiled once and then loaded from numba's cache: the warm run skips
    # the 4–8 s of compiling (measured: cold 4.7–8.2 s, warm 0.45–0.55 s); a cache not written
    # or not found compiles again in the warm run, leaving compile_s near 0
    assert res["compile_s"] > 0.3 * res["first_run_cold_s"]


def test_worker_processes_give_the_in_process_kpis(tmp_path):
    # two short roads (16 m scored; "flat" is 150 m, most of the test's time before)
    roads = []
    for name, seed, iso in (("r", 3, "D"), ("s", 4, "C")):
        road = tmp_path / f"{name}.toml"
        road.write_text(f'name = "{name}"\ndescription = "{name}"\nlength_m = 16.0\n'
                        f"width_m = 4.0\nseed = {seed}\nlead_in_m = 8.0\ntaper_m = 1.0\n"
                        f'run_out_m = 6.0\n[surface.iso8608]\nclass = "{iso}"\n')  # fmt: skip
        roads.append(str(road))
    tables = []
    for jobs in (1, 2):
        out = tmp_path / f"j{jobs}"
        run_compare(CompareSettings(roads=roads, speeds=[36.0, 72.0],
                                    controllers=["passive", "stft"], out=out, rrd=False,
                                    jobs=jobs))  # fmt: skip
        rows = list(csv.DictReader((out / "kpis.csv").open()))
        tables.append([{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows])
    assert tables[0] == tables[1]


def test_patches_planned_ahead_match_patches_planned_every_step():
    # The fast path plans ten steps of ground patches at once, extrapolating each probe's x
    # at its speed (the rigid tyres: the enveloping tyre plans every step, its base following
    # the deflection). At 10 km/h over two potholes the wheel centres stay within 0.1 mm RMS
    # of the path planned every step (measured 0.0015 mm with the rigid disc) and the KPIs
    # within 0.1 % (measured ≤ 0.005 %). At 60 km/h the wheels fly off the pothole edges,
    # where any perturbation moves the landings: there the doses are held to 1 % (measured
    # ≤ 0.13 %, the centres 0.02 mm RMS apart).
    road = load_road("gerotek_potholes").window(36.0, 16.0)
    (every,) = simulate_batch(
        road, 10.0, ["uns"], config=SimConfig(patch_lookahead=1, tyre="rigid")
    )
    (ahead,) = simulate_batch(
        road, 10.0, ["uns"], config=SimConfig(patch_lookahead=10, tyre="rigid")
    )
    diff = every.trace.wheel_z - ahead.trace.wheel_z
    assert np.sqrt(np.mean(diff**2)) < 1e-4
    for key in ("a_peak", "vdv_v", "vdv_ms", "sigma_fz", "e_c"):
        assert abs(ahead.kpis[key] / every.kpis[key] - 1) < 1e-3, key
    fast = load_road("gerotek_potholes").window(36.0, 26.0)
    (every,) = simulate_batch(
        fast, 60.0, ["uns"], config=SimConfig(patch_lookahead=1, tyre="rigid")
    )
    (ahead,) = simulate_batch(
        fast, 60.0, ["uns"], config=SimConfig(patch_lookahead=10, tyre="rigid")
    )
    for key in ("vdv_v", "vdv_ms", "sigma_fz", "e_c"):
        assert abs(ahead.kpis[key] / every.kpis[key] - 1) < 0.01, key
