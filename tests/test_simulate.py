"""Full-car runs: driving every Gerotek road, determinism, bad input and divergence."""

import json

import numpy as np
import pytest

from unsprung.car.plant import surface_grid
from unsprung.car.simulate import Case, SimConfig, simulate, simulate_batch, simulate_cases
from unsprung.car.tyre import tandem_half_base
from unsprung.cli import main
from unsprung.control.controllers import Controller
from unsprung.errors import InputError, SimulationError
from unsprung.road import Road, load_road

GEROTEK = [
    "gerotek_parallel_corrugations",
    "gerotek_angled_corrugations",
    "gerotek_potholes",
    "gerotek_fatigue",
]

# one worker for the module: its module fixtures are whole simulations, built once
pytestmark = pytest.mark.xdist_group("simulate")


ALL_KEYS = [(name, speed) for name in GEROTEK for speed in (10.0, 60.0)]
#: The runs of ``gerotek_runs`` that its tests without a road and speed parameter read.
READS = {
    "test_batch_and_single_runs_are_identical": [("gerotek_potholes", 60.0)],
    "test_kpis_cover_the_scored_section_only": [("gerotek_fatigue", 60.0)],
    "test_no_comb_in_the_unsprung_spectra_at_10_kmh": [("gerotek_fatigue", 10.0)],
}


def _selected_keys(request) -> list:
    """The (road, speed) runs the selected tests of this module read: all of them in the
    suite, where every test is selected; one or two where a few tests are (the mutation
    runner's selections), so a run of one test does not simulate all thirteen."""
    keys = set()
    for item in request.session.items:
        if item.module is not request.module or "gerotek_runs" not in item.fixturenames:
            continue
        params = getattr(item, "callspec", None)
        params = params.params if params else {}
        if "name" in params and "speed" in params:
            keys.add((params["name"], float(params["speed"])))
        else:  # a reader not listed in READS gets every run
            keys.update(READS.get(item.originalname, ALL_KEYS))
    return [k for k in ALL_KEYS if k in keys]


@pytest.fixture(scope="module")
def gerotek_runs(request):
    # one batch (a run does not depend on its batch: test_determinism.py), so the per-step
    # work outside MuJoCo is paid once, not once per road and speed: passive everywhere, UNS
    # at 60 km/h (the wheels in the air: traction control and the landing under an active
    # law) and on fatigue at 10 km/h (the spectra's test) — a UNS run at 10 km/h is six of
    # a 60 km/h run's steps and adds nothing the others do not check
    keys = _selected_keys(request)
    roads = {name: load_road(name) for name in {n for n, _ in keys}}
    laws = {k: ("passive", "uns") if k[1] == 60.0 or k[0] == "gerotek_fatigue" else ("passive",)
            for k in keys}  # fmt: skip
    cases = [Case(roads[n], v, c) for (n, v) in keys for c in laws[n, v]]
    runs = iter(simulate_cases(cases))
    return {key: [next(runs) for _ in laws[key]] for key in keys}


@pytest.mark.parametrize("name", GEROTEK)
@pytest.mark.parametrize("speed", [10.0, 60.0])
def test_driver_holds_speed_and_line_on_every_gerotek_road(gerotek_runs, name, speed):
    for run in gerotek_runs[name, speed]:
        assert run.ok, run.error  # no NaN, no MuJoCo warning, no wheel airborne > 1 s
        k = run.kpis
        # the driver's speed (1 s average) within ±1 % of the target after the lead-in; an
        # impact on a pothole edge dips the instantaneous speed briefly (reported, not held)
        assert k["speed_mean_kmh"] == pytest.approx(speed, rel=0.01)
        assert k["speed_max_error_1s_kmh"] <= 0.01 * speed
        assert k["lateral_max_m"] <= 0.25
        assert k["sim_time_s"] * speed / 3.6 > 150.0  # scored the whole road
        # traction control: no wheel slips past 5 % for over 1 % of the scored time, even
        # where rear wheels are in the air a third of it (the equal split spun them up to
        # +55 % on the fatigue road at 60 km/h)
        assert k["slip_share_max"] <= 0.01, k["slip_share_max"]
        # the KPI is the worst wheel's share, from the trace's slip column
        spinning = np.abs(run.trace.slip[run.trace.scored]) > 0.05
        assert k["slip_share_max"] == pytest.approx(spinning.mean(axis=0).max(), abs=1e-12)


@pytest.mark.parametrize("name", GEROTEK)
@pytest.mark.parametrize("speed", [10.0, 60.0])
def test_the_trace_carries_no_load_in_the_air_and_never_a_negative_one(gerotek_runs, name, speed):
    """Each recorded row against the enveloping tyre's surface itself: the mean of the cam
    surface C at the wheel centre's recorded x ± half the tandem base its recorded deflection
    gives. A loaded tyre's wheel centre is on it (within 0.2 mm: the ground patch is its
    secant over a step, and the contact's own penetration); a wheel centre above it carries
    exactly nothing; no load is negative."""
    road = load_road(name)
    for run in gerotek_runs[name, speed]:
        tr, info = run.trace, run.info
        grid = surface_grid(road, info.wheel_radius, "enveloping")
        half = tandem_half_base(tr.deflection, info.wheel_radius)
        cams = [grid.sample(tr.wheel_x + side * half, tr.wheel_y)[0] for side in (-1, 1)]
        above = tr.wheel_z - 0.5 * (cams[0] + cams[1])
        loaded = tr.f_z > 0.0
        assert tr.f_z.min() >= 0.0
        assert np.abs(above[loaded]).max() < 2e-4, np.abs(above[loaded]).max()
        assert np.all(tr.f_z[above > 2e-4] == 0.0)  # in the air: exactly zero
        assert np.all(above[~loaded] > -5e-5)  # no load only where the wheel is not inside
        assert np.all(np.isfinite(tr.slip)) and np.all(np.isfinite(tr.f_x))


def test_batch_and_single_runs_are_identical(gerotek_runs):
    batch = gerotek_runs["gerotek_potholes", 60.0][1]
    single = simulate("gerotek_potholes", 60.0, "uns")
    assert single.kpis.keys() == batch.kpis.keys()
    for key, value in single.kpis.items():
        if key != "wall_time_s":
            assert value == batch.kpis[key], key
    np.testing.assert_array_equal(single.trace.a_z, batch.trace.a_z)


def test_kpis_cover_the_scored_section_only(gerotek_runs):
    run = gerotek_runs["gerotek_fatigue", 60.0][0]
    tr, info, road = run.trace, run.info, load_road("gerotek_fatigue")
    sl = tr.scored
    front = tr.pos[sl, 0] + info.front_axle_x
    rear = tr.pos[sl, 0] + info.rear_axle_x
    assert front[0] >= road.scored_start_m and front[0] < road.scored_start_m + 0.05
    assert rear[-1] <= road.scored_end_m and rear[-1] > road.scored_end_m - 0.05


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--speed", "0"], "outside"),
        (["--speed", "-10"], "outside"),
        (["--speed", "250"], "outside"),
        (["--speed", "fast"], "not a number"),
        (["--road", "no_such_road"], "no_such_road"),
        (["--controller", "skyhook"], "skyhook"),
        (["--vehicle", "tank"], "tank"),
        (["--timestep", "0.01"], "outside"),
        (["--timestep", "soon"], "not a number"),
        (["--trace", "/no/such/dir/t.csv"], "/no/such/dir"),
    ],
)
def test_run_cli_bad_input_is_one_line_exit_2(capsys, argv, needle):
    base = {"--road": "flat", "--speed": "10", "--controller": "passive"}
    args = dict(base)
    args.update(dict(zip(argv[::2], argv[1::2], strict=True)))
    flat = [a for kv in args.items() for a in kv]
    assert main(["run", *flat]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_run_cli_writes_its_trace_at_the_control_rate(tmp_path, capsys):
    """``--trace`` at ``--timestep 0.0005``: a row every control step, 1 ms (the finer step
    refines the physics under the same control step), the interface's columns, and its a_z
    reaches the run's a_peak, its loads are never negative."""
    path = tmp_path / "trace.csv"
    argv = ["run", "--road", "gerotek_potholes", "--speed", "30", "--timestep", "0.0005"]
    assert main([*argv, "--trace", str(path), "--json"]) == 0
    kpis = json.loads(capsys.readouterr().out)
    header = path.read_text().splitlines()[0].split(",")
    wheels = [f"{q}_{c}_{u}" for q, u in (("fz", "n"), ("stroke", "m"), ("fc", "n"))
              for c in ("fl", "fr", "rl", "rr")]  # fmt: skip
    assert header[:14] == ["t_s", "az_cog_mps2", *wheels]
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(np.diff(data[:, 0]), 0.001, rtol=1e-6)
    assert np.abs(data[:, 1]).max() >= kpis["a_peak"] * (1 - 1e-6)
    assert data[:, 2:6].min() >= 0.0
    assert {"stop_hits", "overtravel_max_m", "liftoff_rl"} <= kpis.keys()
    assert {"slip_share_max", "bottoming_hits", "tyre_deflection_max_m"} <= kpis.keys()
    assert {p.format(c) for p in ("fx_{}_n", "slip_{}", "deflection_{}_m")
            for c in ("fl", "fr", "rl", "rr")} <= set(header)  # fmt: skip
    scored = data[:, header.index("scored")]
    assert set(np.unique(scored)) == {0.0, 1.0}  # the lead-in and run-out are not scored


def test_api_rejects_bad_speed():
    with pytest.raises(InputError, match="outside"):
        simulate("flat", 0.0)


class _NotANumber(Controller):
    name = "nan"

    def force(self, s):
        return np.full_like(s.zs_dot, np.nan)


def _cliff_road(drop_m=0.4, at_m=30.0):
    """A flat road that steps down by ``drop_m`` at ``at_m`` (over 10 cm)."""
    x = np.arange(0.0, 60.0001, 0.02)
    y = np.arange(-2.0, 2.0001, 0.02)
    profile = -drop_m * np.clip((x - at_m) / 0.1, 0.0, 1.0)
    z = np.broadcast_to(profile, (y.size, x.size)).copy()
    return Road("cliff", "a step down", x, y, z, 20.0, 20.0, 50.0)


def test_wheel_in_the_air_too_long_is_a_simulation_error():
    # off a 0.4 m step at 10 m/s the front wheels fly for ~0.3 s; with the limit set to
    # 0.1 s that is a failure, at 1 s (the default) it is not
    road = _cliff_road()
    with pytest.raises(SimulationError, match=r"wheel f[lr] off the ground for over 0.1 s") as info:
        simulate(road, 36.0, config=SimConfig(max_liftoff_s=0.1))
    # the car starts with its front axle at 3.8 m (lead-in from 1 m + wheelbase) and meets
    # the step at 30 m after 2.62 s
    assert info.value.time_s is not None and 2.62 < info.value.time_s < 3.0
    assert simulate(road, 36.0).ok


def test_a_flight_between_two_checks_is_still_caught():
    # checks 1 s apart: the front wheels' 0.24 s flight off the step (2.62-2.86 s) lies
    # between the checks at 2 and 3 s, and the clock kept every control step still has it
    road = _cliff_road()
    with pytest.raises(SimulationError, match=r"wheel f[lr] off the ground for over 0.1 s") as info:
        simulate(road, 36.0, config=SimConfig(max_liftoff_s=0.1, check_every=1000))
    assert info.value.time_s == pytest.approx(3.0, abs=0.002)


def _longest_run(flags: np.ndarray) -> int:
    """The longest stretch of consecutive True entries."""
    best = cur = 0
    for f in flags:
        cur = cur + 1 if f else 0
        best = max(best, cur)
    return best


def test_a_wheel_skipping_from_crest_to_crest_is_not_a_wheel_in_the_air():
    # 0.835 m corrugations at 60 km/h: 20 Hz, twice the lift-off check's 10 Hz. The rear
    # wheels skip from crest to crest, in the air a quarter of the time but never for long;
    # a check that sampled the load once per 0.1 s would see them in the air at every sample
    from unsprung.road.variant import RoadVariant

    variant = RoadVariant("gerotek_parallel_corrugations", 3,
                          overrides=(("surface.features.*.spacing_m", 0.835),))  # fmt: skip
    (run,) = simulate_batch(variant.load(), 60.0, ["passive"], "iwm")
    assert run.error is None
    tr = run.trace
    rows_per_s = round(1.0 / tr.dt)
    for c in range(4):
        # the trace, every 1 ms: no wheel off the ground for even 0.1 s at a stretch
        assert _longest_run(tr.liftoff[:, c]) < 0.1 * rows_per_s
    # the power of this case: the trace sampled once per check reads a rear wheel in the
    # air for well over the 1 s limit (measured 6–7 s)
    per_check = tr.liftoff[rows_per_s // 10 - 1 :: rows_per_s // 10]
    assert max(_longest_run(per_check[:, c]) for c in (2, 3)) > 20


def test_nan_force_is_a_simulation_error():
    with pytest.raises(SimulationError, match="non-finite force at corner fl") as info:
        simulate("flat", 36.0, _NotANumber)
    assert info.value.time_s is not None


def test_leaving_the_road_is_a_simulation_error():
    cfg = SimConfig(lateral_control=False, initial_yaw_rad=0.05)
    with pytest.raises(SimulationError, match="left the road") as info:
        simulate("flat", 36.0, "passive", config=cfg)
    # at 10 m/s and 0.05 rad the car drifts 0.5 m/s; a wheel reaches the edge after ~2.3 s
    assert 1.5 < info.value.time_s < 4.0


def test_failed_run_in_a_batch_does_not_stop_the_others():
    runs = simulate_batch("flat", 36.0, ["passive", _NotANumber, "sh"])
    assert runs[0].ok and runs[2].ok and not runs[1].ok
    assert "non-finite force" in str(runs[1].error)
    assert runs[0].kpis and runs[2].kpis and not runs[1].kpis


def _worst_notch(signal_, fs_hz, band_hz=(5.0, 40.0), span_hz=2.0):
    """The deepest notch of a Welch PSD (Hann, 2 s segments: 0.5 Hz bins): at each bin in
    the band, the lower of the two sides' highest values within ``span_hz``, over the bin's."""
    from scipy import signal

    f, p = signal.welch(signal_ - signal_.mean(), fs=fs_hz, nperseg=int(2 * fs_hz))
    n = int(round(span_hz / (f[1] - f[0])))
    depth = [
        min(p[i - n : i].max(), p[i + 1 : i + n + 1].max()) / p[i]
        for i in np.flatnonzero((f >= band_hz[0]) & (f <= band_hz[1]))
    ]
    return max(depth)


def test_no_comb_in_the_unsprung_spectra_at_10_kmh(gerotek_runs):
    """A contact patch that averages the road over a fixed length cancels the wavelengths
    that fit it: the fixed footprint's mean put nulls 14–19 × below their neighbours at 12.5
    and 25 Hz at 10 km/h. The tandem's base follows the load, so its null at v / 2l_s moves:
    no notch deeper than 2 × between 5 and 40 Hz, on any wheel, passive or UNS."""
    for run in gerotek_runs["gerotek_fatigue", 10.0]:
        tr = run.trace
        zu_ddot = np.gradient(tr.zu_dot[tr.scored], tr.dt, axis=0)
        for c in range(4):
            assert _worst_notch(zu_ddot[:, c], 1.0 / tr.dt) <= 2.0, (run.controller, c)


def test_progress_counts_each_cars_steps_until_its_own_end():
    # two cars on the flat road at 72 and 108 km/h: the faster one ends a third sooner. The
    # progress's car-steps count each car's steps only while it runs, so the last report is
    # the runs' own step count (one recorded row per step), not twice the longer run's
    seen = []
    runs = simulate_cases(
        [Case("flat", 72.0, "passive"), Case("flat", 108.0, "passive")],
        progress=lambda share, car_steps: seen.append((share, car_steps)),
    )
    shares, steps = zip(*seen, strict=True)
    assert len(seen) >= 40 and np.all(np.diff(shares) > 0) and np.all(np.diff(steps) > 0)
    longer = max(r.steps for r in runs)
    assert runs[0].steps > 1.3 * runs[1].steps  # the two really end apart
    # the last report is within the loop's last reporting interval of the end
    assert sum(r.steps for r in runs) - steps[-1] <= 2 * longer / 50
    assert steps[-1] < 2 * longer * shares[-1] - 0.3 * runs[1].steps
