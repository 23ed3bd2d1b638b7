"""The compiled built-in laws (unsprung.control.law_kernels) against their numpy forms.

The reference for each law is its numpy form in unsprung.control.laws (tested against the
thesis's closed forms in test_control.py), evaluated here on the same state; the kernel is
written operation for operation as that form, so the forces must be the same numbers, not
close ones (``np.array_equal``: a +0 and a -0 force count as equal, they push alike).
"""

from dataclasses import replace

import numpy as np
import pytest

from unsprung.control import CornerState, build_controller, law_kernels, laws
from unsprung.control.controllers import ActiveSkyhook
from unsprung.control.law_kernels import law_forces
from unsprung.control.loop import ControllerGroup, assign, compiled_laws
from unsprung.linear.quarter_car import IWM
from unsprung.quarter.inputs import bump
from unsprung.quarter.rig import simulate_quarter_car

# four corners that differ in c_s and c_a, so a law that read corner 0's row for every corner
# (or c_s for c_a) gives other forces
CORNERS = [
    IWM,
    replace(IWM, c_s=IWM.c_s * 1.3, c_a=IWM.c_a * 0.7),
    replace(IWM, c_s=IWM.c_s * 1.2, c_a=IWM.c_a * 0.9),
    replace(IWM, c_s=IWM.c_s * 1.1, c_a=IWM.c_a * 0.8),
]


def _state(n: int, seed: int) -> CornerState:
    """Random corner states with the edge cases the laws branch on: each signal a condition
    reads at zero (zero stroke velocity; zero body velocity, the FRS ratio's limit; a body at
    rest), and, past row 8, a non-finite sensed signal."""
    rng = np.random.default_rng(seed)
    s = CornerState(*(rng.normal(scale=2.0, size=(n, 4)) for _ in range(7)))
    edges = [
        (0, "stroke_dot", 0.0),
        (1, "zs_dot", 0.0),
        (2, "zs_dot", 0.0),
        (2, "zs_ddot", 0.0),
        (3, "zu_dot", 0.0),
        (4, "zu_ddot", 0.0),
        (5, "zs_ddot", 0.0),
        (9, "stroke_dot", np.nan),
        (10, "zs_dot", np.nan),
        (11, "zu_dot", np.inf),
    ]
    for i, field, value in edges:  # fmt: skip
        if i < n:
            getattr(s, field)[i] = value
    return s


def _reference(name: str, ctrl, s: CornerState) -> tuple[np.ndarray, np.ndarray]:
    """The numpy form's force and mode of law ``name`` (built as ``ctrl``) on ``s``."""
    c_a, c_s, p = ctrl.c_a, ctrl.c_s, ctrl.params
    zero_mode = np.zeros(s.zs_dot.shape, dtype=np.int8)
    active = {
        "passive": lambda: np.zeros_like(s.zs_dot),
        "sh": lambda: laws.skyhook(s.zs_dot, c_a),
        "gh": lambda: laws.groundhook(s.zu_dot, c_a),
        "hybrid": lambda: laws.hybrid(s.zs_dot, s.zu_dot, c_a, p.get("alpha")),
        "uns": lambda: laws.uns(s.zu_dot, c_a),
        "lqr": lambda: (
            -(
                ctrl.gains[:, 0] * s.stroke
                + ctrl.gains[:, 1] * s.zs_dot
                + ctrl.gains[:, 2] * s.tyre_defl
                + ctrl.gains[:, 3] * s.zu_dot
            )
        ),
    }
    if name in active:
        return active[name](), zero_mode
    if name.startswith("frs"):
        sh = laws.frs_selects_skyhook(s.zs_dot, s.zs_ddot, ctrl.crossovers)
        f = np.where(sh, laws.skyhook(s.zs_dot, c_a), laws.uns(s.zu_dot, c_a))
        return f, (~sh).astype(np.int8)
    sd = s.stroke_dot
    semi = {
        "sa-sh-2state": lambda: laws.sa_skyhook_2state(s.zs_dot, sd, c_a),
        "sa-sh-linear": lambda: laws.sa_skyhook_linear(s.zs_dot, sd, c_s, c_a, p["alpha"]),
        "sa-sh-add": lambda: laws.sa_skyhook_add(s.zs_ddot, sd, c_a),
        "sa-gh-2state": lambda: laws.sa_groundhook_2state(s.zu_dot, sd, c_a),
        "sa-gh-linear": lambda: laws.sa_groundhook_linear(s.zu_dot, sd, c_s, c_a, p["alpha"]),
        "sa-gh-add": lambda: laws.sa_groundhook_add(s.zu_ddot, sd, c_a),
        "sa-hybrid": lambda: laws.sa_hybrid(s.zs_dot, s.zu_dot, sd, c_a, p["alpha"]),
        "sa-mixed-sh-add": lambda: laws.sa_mixed_sh_add(
            s.zs_dot, s.zs_ddot, sd, c_a, 2 * np.pi * p["f_alpha_hz"]
        ),
    }
    f = semi[name]()
    return f, (f != 0.0).astype(np.int8)


COMPILED = [
    "passive", "sh", "gh", "hybrid", "uns", "lqr", "frs", "frs-qc", "sa-sh-2state",
    "sa-sh-linear", "sa-sh-add", "sa-gh-2state", "sa-gh-linear", "sa-gh-add", "sa-hybrid",
    "sa-mixed-sh-add",
]  # fmt: skip


#: Parameters off their defaults, so that a law that swapped α and 1 − α (the defaults'
#: 0.5 is its own mirror) or ignored a parameter gives other forces.
PARAMS = {
    "hybrid": {"alpha": 0.3},
    "sa-sh-linear": {"alpha": 0.3},
    "sa-gh-linear": {"alpha": 0.8},
    "sa-hybrid": {"alpha": 0.3},
    "sa-mixed-sh-add": {"f_alpha_hz": 3.0},
}


@pytest.mark.parametrize("name", COMPILED)
def test_each_compiled_law_gives_its_numpy_forms_forces_and_modes(name):
    ctrl = build_controller(name, CORNERS, **PARAMS.get(name, {}))
    assert ctrl.compiled() is not None, f"{name} should run compiled"
    s = _state(64, seed=7)
    ctrl.reset(64, 1e-3)
    f = ctrl(s)
    f_ref, mode_ref = _reference(name, ctrl, s)
    # a non-finite signal gives the numpy form's force, NaN where it gives NaN
    assert np.array_equal(f, f_ref, equal_nan=True), (
        f"{name}: largest difference {np.nanmax(np.abs(f - f_ref))}"
    )
    assert np.array_equal(ctrl.mode, mode_ref), name
    # the mode the kernel itself writes (a semi-active controller sets it again from f)
    table = compiled_laws([ControllerGroup(ctrl, slice(0, 64))], 64, 4)
    f_table, mode_table = np.zeros((64, 4)), np.zeros((64, 4), dtype=np.int8)
    table.forces(s, f_table, mode_table)
    assert np.array_equal(f_table, f_ref, equal_nan=True), name
    assert np.array_equal(mode_table, mode_ref), name
    # the laws do not all give zero here (a kernel that wrote nothing would pass above only
    # for passive)
    assert name == "passive" or np.count_nonzero(f) > 32


def test_a_batch_of_every_kind_in_one_table_gives_each_controllers_own_forces():
    # one table of laws whose parameter rows differ in width (LQR's gains, FRS's three
    # crossovers, an FRS with two given ones padded with +inf), two blocks of several cars
    # and a Python law (STFT) in the middle, which the table must leave alone
    specs = ["lqr", "sh", ("frs", {"crossovers_hz": [1.5, 9.0]}), "stft", "frs", "sa-hybrid"]
    ctrls = [build_controller(s, CORNERS) if isinstance(s, str) else build_controller(
        s[0], CORNERS, **s[1]) for s in specs]  # fmt: skip
    groups = assign(ctrls, sims_each=5)
    n = 5 * len(ctrls)
    mode = np.zeros((n, 4), dtype=np.int8)
    for g in groups:
        g.controller.reset(5, 1e-3, mode[g.rows])
    table = compiled_laws(groups, n, 4)
    assert table.params.shape[2] == 7  # LQR's row is the widest: c_a, c_s, alpha, 4 gains
    s = _state(n, seed=11)
    f_c = np.full((n, 4), 123.0)
    python_rows = slice(15, 20)  # STFT's block
    mode[python_rows] = 7
    table.forces(s, f_c, mode)
    got_mode = mode.copy()
    for g in groups:
        if g.controller.compiled() is None:
            assert g.rows == python_rows
            assert np.all(f_c[g.rows] == 123.0), "the table wrote a Python law's rows"
            assert np.all(mode[g.rows] == 7), "the table wrote a Python law's modes"
            continue
        alone = g.controller(s.rows(g.rows))
        assert np.array_equal(f_c[g.rows], alone, equal_nan=True), g.controller.name
        assert np.array_equal(got_mode[g.rows], mode[g.rows]), g.controller.name


def test_each_law_in_the_rig_batch_runs_as_it_runs_alone():
    # the closed loop's one call for the batch (and its Python blocks between) against each
    # law in a batch of its own: the same forces, step for step
    names = ["sh", "stft", "frs", "lqr", "sa-sh-linear", "passive", "sa-mixed-sh-add"]
    road = bump(total_s=0.6, start_s=0.1)
    together, _ = simulate_quarter_car(names, road)
    for i, name in enumerate(names):
        alone, _ = simulate_quarter_car([name], road)
        assert np.array_equal(together.f_c[:, i], alone.f_c[:, 0]), name
        assert np.array_equal(together.mode[:, i], alone.mode[:, 0]), name
    assert np.max(np.abs(together.f_c[:, 0])) > 1.0  # the bump made SH push


def test_a_subclass_of_a_compiled_law_is_called_through_its_own_force():
    class DoubleSkyhook(ActiveSkyhook):
        def force(self, s):
            return 2.0 * super().force(s)

    ctrl = DoubleSkyhook(CORNERS)
    assert ctrl.compiled() is None  # the loop must call it: its force is not the kernel's
    group = ControllerGroup(ctrl, slice(0, 3))
    assert compiled_laws([group], 3, 4) is None
    s = _state(3, seed=3)
    ctrl.reset(3, 1e-3)
    assert np.array_equal(ctrl(s), 2.0 * laws.skyhook(s.zs_dot, ctrl.c_a))
    # and in the closed loop beside the plain law: on the rig, its force is the doubled
    # Skyhook of its own sensed state (the plain law's is not)
    from unsprung.quarter.rig import QuarterCarRig, rig_model

    road = bump(total_s=0.4, start_s=0.1)
    rig = QuarterCarRig(rig_model(IWM, timestep=road.dt), road, 2, IWM.c_a)
    trace = rig.run(assign([DoubleSkyhook([rig.params]), ActiveSkyhook([rig.params])]))
    peak = np.max(np.abs(trace.f_c), axis=0)
    assert peak[1] > 1.0 and peak[0] > 1.5 * peak[1]


def test_an_unknown_law_kind_gives_a_non_finite_force_the_plant_reports():
    s = _state(2, seed=5)
    f_c = np.zeros((2, 4))
    mode = np.zeros((2, 4), dtype=np.int8)
    law_forces(np.array([99, -1]), np.zeros((2, 4, 3)), s.zs_dot, s.zs_ddot, s.zu_dot,
               s.zu_ddot, s.stroke, s.stroke_dot, s.tyre_defl, f_c, mode)  # fmt: skip
    assert np.all(np.isnan(f_c[0])) and np.all(f_c[1] == 0.0)


def test_a_compiled_law_refuses_a_state_of_another_shape_than_it_was_reset_for():
    # the kernel indexes without bounds checks: rows or corners past the controller's own
    # would be read and written out of its arrays
    ctrl = build_controller("sa-sh-2state", CORNERS)
    ctrl.reset(2, 1e-3)
    ctrl(_state(2, seed=1))  # builds its table for two rows
    with pytest.raises(ValueError, match=r"shape \(3, 4\).*reset for \(2, 4\)"):
        ctrl(_state(3, seed=1))
    ctrl.reset(3, 1e-3)  # a reset builds the table anew, for its rows
    s = _state(3, seed=1)
    assert np.array_equal(ctrl(s), laws.sa_skyhook_2state(s.zs_dot, s.stroke_dot, ctrl.c_a))


def test_a_law_kernel_numba_cannot_compile_stops_with_one_line(monkeypatch):
    from numba.core.errors import TypingError

    from unsprung.errors import KernelError

    table = compiled_laws([ControllerGroup(build_controller("sh", CORNERS), slice(0, 2))], 2, 4)

    def fails(*args):
        raise TypingError("Failed in nopython mode pipeline\nmore lines")

    monkeypatch.setattr(law_kernels, "law_forces", fails)
    with pytest.raises(KernelError, match=r"^numba \S+ could not compile .*TypingError: Failed"):
        table.forces(_state(2, seed=2), np.zeros((2, 4)), np.zeros((2, 4), dtype=np.int8))
