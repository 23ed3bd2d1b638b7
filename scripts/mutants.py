"""Mutation testing of unsprung: plant known bugs in a copy, check that the test suite notices.

What it is
----------
A small, self-contained mutation-testing runner (standard library only; the tests run in
``pytest`` subprocesses). :data:`MUTANTS` is a hand-written list of targeted bugs — sign
errors, a wrong signal, a wrong constant, an off-by-one, a dropped term — in the control
laws, full-car sensing and tyre load, the ISO 2631-1 weightings, the KPIs, road synthesis
and ISO 8608 constants, CRG reading and the quarter car. Each mutant names the test files
(or test node ids) that ought to kill it. It is *not* part of CI: it measures how much the
tests pin down, it does not gate a merge.

How it works
------------
1. The repository's files — ``git ls-files`` plus untracked files that are not ignored —
   are copied once into a snapshot in a temporary directory (so the mutants and their
   baseline see one state of a working tree that may be changing under us).
2. Every mutant's ``old`` snippet must occur exactly once in its file, or the runner stops
   before running anything (so a mutant does not rot silently when the code changes).
3. Baseline: in an unmutated copy the runner checks that ``import unsprung`` comes from the
   copy's ``src/`` (``PYTHONPATH=<copy>/src`` is put first; the editable install's finder
   then only supplies the data packages ``unsprung.models`` / ``unsprung.roads``, which map
   to the checkout's ``models/`` and ``roads/`` — no mutant edits those), and runs the
   union of the test selections once, on ``--jobs`` pytest-xdist workers. If a test fails
   the runner aborts: a mutant only counts as killed if the unmutated copy passes the tests
   that kill it.
4. Each mutant gets a fresh copy with its one edit applied, then one process checks that
   the mutated module is the one Python imports there and runs
   ``pytest -x -q -p no:cacheprovider <its tests>`` with cwd = the copy. That process is
   forked from its lane's server (:class:`LaneServer`), which has imported the third-party
   stack once (:data:`PRELOAD`: numpy, scipy, MuJoCo, numba, matplotlib, pytest …, 2 s of
   every run's start otherwise) and never unsprung, which each run imports from its copy;
   ``--no-preload`` runs each in a fresh interpreter instead.
   Subprocesses the tests spawn (``python -m unsprung``, the ``unsprung`` script) inherit
   ``PYTHONPATH`` and so run the mutated code too. The copies of one parallel lane are
   made at one path (the baseline's at the first lane's), and numba's kernel cache is kept
   outside them (``NUMBA_CACHE_DIR``): a copy keeps its files' modification times, so it
   loads the kernels the lane's last copy compiled, and a mutated file, whose time and
   size the edit changes, is compiled anew.

Road grids are cached on disk by the content of the road spec, not by the code, so the
runner never lets a test touch ``~/.cache/unsprung``: every pytest run gets
``UNSPRUNG_CACHE_DIR`` pointing into the runner's temporary directory — one shared cache
(warmed by the baseline) for mutants outside ``src/unsprung/road/``, an empty one for
mutants of the road code (which would otherwise read grids built by the unmutated code, or
leave wrong grids behind).

Usage
-----
::

    python scripts/mutants.py [--jobs 2] [--timeout 600] [--only ID [ID ...]] [--list]

One line per mutant as it finishes (``killed   <id>  <first failed test>  <seconds>``,
or ``SURVIVED <id>  <description>``), then ``killed K of N (P %)``. Exit status 0 if every
mutant was killed, 1 if one survived (or could not be run), 2 on a setup error (a snippet
not found or not unique, a missing test file, a failing baseline). A run that times out
counts as killed and says ``timeout``. With ``--jobs`` > 1 the BLAS/OpenMP thread counts
default to 1 per run so parallel runs do not oversubscribe the cores.

Adding a mutant
---------------
Append a :class:`Mutant` to :data:`MUTANTS`: a unique ``id``, a one-line ``description``
of the bug, the ``path`` of the source file relative to the repository, the exact ``old``
text (make it long enough to occur once) and its ``new`` replacement, and the smallest set
of ``tests`` (files, or node ids ``tests/x.py::test_y``) that should kill it — fast files
first (``-x`` stops at the first failure); avoid the slow ``test_bench``,
``test_determinism``, ``test_faults`` and ``test_compare`` unless only they can kill it.
Check it with ``python scripts/mutants.py --list`` and run it with ``--only ID``.
"""

from __future__ import annotations

import argparse
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: Mutants of files under this directory get an empty road cache of their own.
ROAD_CODE = "src/unsprung/road/"
PYTEST = ("-m", "pytest", "-x", "-q", "-p", "no:cacheprovider")
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


@dataclass(frozen=True)
class Mutant:
    """One planted bug: replace ``old`` (which must occur once in ``path``) by ``new``."""

    id: str
    description: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


# test files, fast ones first in each selection
CONTROL = "tests/test_control.py"
LAW_TABLES = "tests/test_law_tables.py"
FULL_CAR = "tests/test_full_car_signals.py"
TYRE = "tests/test_tyre_and_stops.py"
TYRE_ENVELOPE = "tests/test_tyre_envelope.py"
QC_RIG = "tests/test_qc_rig.py"
QUARTER = "tests/test_quarter_car.py"
VEHICLE = "tests/test_vehicle.py"
RECORD = "tests/test_record.py"
SIMULATE = "tests/test_simulate.py"
# one road and speed of test_simulate's Gerotek tests: its fixture then simulates only the
# runs they read, not all thirteen (tests/test_simulate.py, _selected_keys)
GEROTEK_TRACE = f"{SIMULATE}::test_the_trace_carries_no_load_in_the_air_and_never_a_negative_one"
GEROTEK_DRIVER = f"{SIMULATE}::test_driver_holds_speed_and_line_on_every_gerotek_road"
COMPARE = "tests/test_compare.py"
WEIGHTING = "tests/test_weighting.py"
KPI = "tests/test_kpi.py"
CLI_METRICS = "tests/test_cli_metrics.py"
SYNTH = "tests/test_road_synth.py"
SPEC = "tests/test_road_spec.py"
ROAD_CLI = "tests/test_road_cli.py"
CRG = "tests/test_road_crg.py"
ENSEMBLE = "tests/test_ensemble.py"
REPORT = "tests/test_report.py"
SWEEP = "tests/test_sweep.py"
VARIANT = "tests/test_road_variant.py"
DOUBT = "tests/test_doubt.py"
PROGRESS = "tests/test_progress.py"
IRI = "tests/test_iri.py"
JOINT_FIT = "src/unsprung/study/joint_fit.py"
JOINT_FIT_TESTS = "tests/test_joint_fit.py"
SWEEP_ROAD_FIELD = (
    "tests/test_sweep.py::test_a_road_field_applies_to_the_roads_that_have_it_and_reaches"
    "_their_variants"
)
ISO2631 = "tests/test_iso2631.py"
#: A short run over a pothole with the enveloping tyre (8 s where the Gerotek runs take 45).
TANDEM_POTHOLE = "tests/test_tyre_envelope.py::test_wheel_centres_ride_the_tandem_over_a_pothole"

LAWS = "src/unsprung/control/laws.py"
LAW_KERNELS = "src/unsprung/control/law_kernels.py"
LOOP_PY = "src/unsprung/control/loop.py"
LAW_KERNEL_TESTS = "tests/test_law_kernels.py"
CONTROLLERS = "src/unsprung/control/controllers.py"
REGISTRY = "src/unsprung/control/registry.py"
PLANT = "src/unsprung/car/plant.py"
KERNELS = "src/unsprung/car/kernels.py"
TRACE = "src/unsprung/car/trace.py"
VEHICLE_PY = "src/unsprung/car/vehicle.py"
WEIGHTING_PY = "src/unsprung/metrics/weighting.py"
KPI_PY = "src/unsprung/metrics/kpi.py"
METRICS_CMD = "src/unsprung/commands/metrics.py"
SYNTH_PY = "src/unsprung/road/synth.py"
SPEC_PY = "src/unsprung/road/spec.py"
SPECTRUM_PY = "src/unsprung/road/spectrum.py"
CRG_PY = "src/unsprung/road/crg.py"
QC_PY = "src/unsprung/linear/quarter_car.py"
ENSEMBLE_PY = "src/unsprung/study/ensemble.py"
REPORT_PY = "src/unsprung/study/report/summary.py"
SWEEPSPEC_PY = "src/unsprung/study/sweep/spec.py"
VARIANT_PY = "src/unsprung/road/variant.py"
TAKEAWAYS_PY = "src/unsprung/study/report/takeaways.py"
PROGRESS_PY = "src/unsprung/study/progress.py"
FIGURES_PY = "src/unsprung/study/report/figures.py"
IRI_PY = "src/unsprung/road/iri.py"
ISO2631_PY = "src/unsprung/metrics/iso2631.py"
SHOCKS_PY = "src/unsprung/metrics/iso2631_5.py"
ABSORBED_PY = "src/unsprung/metrics/absorbed_power.py"
SHOCKS = "tests/test_ride_shocks.py"

MUTANTS: list[Mutant] = [
    # --- the compiled control step ----------------------------------------------------------
    Mutant(
        "kernel-forces-not-clipped",
        "the actuator's command is applied unclipped (no saturation)",
        KERNELS,
        "v = min(max(f[i, c], f_lo[c]), f_hi[c])",
        "v = f[i, c]",
        ("tests/test_faults.py::test_saturated_actuators_are_clipped_and_reported",),
    ),
    Mutant(
        "kernel-non-finite-force-missed",
        "a non-finite force is not noticed (the car is not failed, the NaN reaches MuJoCo)",
        KERNELS,
        "            if not math.isfinite(f[i, c]):\n",
        "            if False:\n",
        ("tests/test_faults.py::test_nan_from_a_sensor_fails_that_car_with_a_clear_reason",),
    ),
    Mutant(
        "kernel-record-ctrl-columns",
        "the record keeps the first ctrl columns, not the suspension forces and motor torques",
        KERNELS,
        "out_ctrl[i, row, j] = ctrl[i, ctrl_cols[j]]",
        "out_ctrl[i, row, j] = ctrl[i, j]",
        ("tests/test_recorder.py",),
    ),
    Mutant(
        "kernel-record-mode-dropped",
        "the switching mode is not recorded (every row 0)",
        KERNELS,
        "            out_mode[i, row, c] = mode[i, c]\n",
        "",
        ("tests/test_recorder.py",),
    ),
    Mutant(
        "seated-at-1mm",
        "a tread counts as settled after a 1 mm move (one pass where a landing needs several)",
        PLANT,
        "SEATED_M = 1e-9",
        "SEATED_M = 1e-3",
        (f"{GEROTEK_TRACE}[10.0-gerotek_potholes]",),
    ),
    # --- the compiled laws ---------------------------------------------------------------------
    Mutant(
        "law-kernel-corner-0-row",
        "every corner runs with the first corner's parameters (c_a, c_s, gains, crossovers)",
        LAW_KERNELS,
        "k, params[i, c], zs_dot[i, c]",
        "k, params[i, 0], zs_dot[i, c]",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-frs-mode-inverted",
        "the compiled FRS records SH where it applies UNS and back",
        LAW_KERNELS,
        "return -c_a * (zs_dot if sh else zu_dot), 0 if sh else 1",
        "return -c_a * (zs_dot if sh else zu_dot), 1 if sh else 0",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-semi-active-mode-kept",
        "a compiled semi-active law leaves its mode as it was (never c_max)",
        LAW_KERNELS,
        "return f, 1 if f != 0.0 else 0",
        "return f, -1",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-lqr-gains-swapped",
        "the compiled LQR applies the body-velocity gain to the stroke and back",
        LAW_KERNELS,
        "-(k0 * stroke + k1 * zs_dot + k2 * tyre_defl + k3 * zu_dot)",
        "-(k1 * stroke + k0 * zs_dot + k2 * tyre_defl + k3 * zu_dot)",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-clip-not-capped",
        "the semi-active hybrid's damping is not capped at c_max (more than the damper has)",
        LAW_KERNELS,
        "return -_minimum(_maximum(c_ctrl, 0.0), c_a) * stroke_dot",
        "return -_maximum(c_ctrl, 0.0) * stroke_dot",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-frs-pads-count",
        "a +inf pad counts as a crossover the vibration is faster than",
        LAW_KERNELS,
        "        if acc2 > p[j] * vel2:",
        "        if not acc2 <= p[j] * vel2:",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "kernel-force-shape-unchecked",
        "a compiled law called on a state of another shape than it was reset for runs anyway"
        " (the kernel reads and writes past its arrays)",
        CONTROLLERS,
        "if s.zs_dot.shape != self.mode.shape:",
        "if False:",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-hybrid-alpha-mirrored",
        "the compiled active hybrid weights Skyhook by 1 - alpha and the hub by alpha",
        LAW_KERNELS,
        "return -c_a * (alpha * zs_dot - (1.0 - alpha) * zu_dot), -1",
        "return -c_a * ((1.0 - alpha) * zs_dot - alpha * zu_dot), -1",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-gh-add-at-rest",
        "the compiled Groundhook ADD switches to c_max with the hub's acceleration at zero",
        LAW_KERNELS,
        "f = -(c_a if -zu_ddot * stroke_dot > 0 else 0.0) * stroke_dot",
        "f = -(c_a if -zu_ddot * stroke_dot >= 0 else 0.0) * stroke_dot",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "law-kernel-compile-error-unwrapped",
        "a law kernel numba cannot compile raises numba's own error, not the one line",
        LAW_KERNELS,
        "raise kernel_compile_error(exc) from exc",
        "raise",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "compiled-law-inherited",
        "a subclass of a compiled law runs the kernel, not its own force",
        CONTROLLERS,
        'return type(self).__dict__.get("kernel_law") is not None',
        "return self.kernel_law is not None",
        (LAW_KERNEL_TESTS,),
    ),
    Mutant(
        "loop-compiled-laws-unsensed",
        "the loop's compiled laws read a state the plant never fills",
        LOOP_PY,
        "    sensed = plant.state  # the plant fills it in place",
        "    sensed = CornerState.zeros(plant.n_sim, plant.n_corner)",
        (LAW_KERNEL_TESTS,),
    ),
    # --- control laws, controllers, registry --------------------------------------------------
    Mutant(
        "laws-skyhook-sign",
        "active Skyhook pushes with the body velocity: F = +c_a zs' (sign error)",
        LAWS,
        "return -c_a * zs_dot",
        "return c_a * zs_dot",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "laws-hybrid-alpha-swapped",
        "active hybrid weights skyhook by (1-a) and groundhook by a",
        LAWS,
        "-c_a * (alpha * zs_dot - (1.0 - alpha) * zu_dot)",
        "-c_a * ((1.0 - alpha) * zs_dot - alpha * zu_dot)",
        (LAW_KERNEL_TESTS, CONTROL, LAW_TABLES),
    ),
    Mutant(
        "laws-sa-gh-2state-condition",
        "semi-active groundhook 2-state switches on zu'(zs'-zu') > 0 (eq. 3.13 inverted)",
        LAWS,
        "two_state(-zu_dot * stroke_dot > 0, stroke_dot, c_a)",
        "two_state(zu_dot * stroke_dot > 0, stroke_dot, c_a)",
        (LAW_KERNEL_TESTS, LAW_TABLES, CONTROL),
    ),
    Mutant(
        "laws-sa-linear-csky",
        "semi-active linear laws scale the ideal term by c_a instead of c_max (eq. 3.8)",
        LAWS,
        "alpha * c_max + (1 - alpha) * c_max * ratio",
        "alpha * c_max + (1 - alpha) * c_a * ratio",
        (LAW_KERNEL_TESTS, LAW_TABLES, CONTROL),
    ),
    Mutant(
        "laws-sa-hybrid-sigma-gh-sign",
        "semi-active hybrid: sigma_gh = -zu' instead of zu' (eqs. 3.16-3.19)",
        LAWS,
        "sigma_gh = np.where(-zu_dot * stroke_dot > 0, zu_dot, 0.0)",
        "sigma_gh = np.where(-zu_dot * stroke_dot > 0, -zu_dot, 0.0)",
        (LAW_KERNEL_TESTS, LAW_TABLES, CONTROL),
    ),
    Mutant(
        "laws-clipped-no-cap",
        "clipped damper law drops the c_a saturation (damping above c_max)",
        LAWS,
        "np.minimum(np.maximum(c_ctrl, 0.0), c_a)",
        "np.maximum(c_ctrl, 0.0)",
        (LAW_KERNEL_TESTS, f"{CONTROL}::test_semi_active_laws_never_add_energy"),
    ),
    Mutant(
        "laws-band-edges-swapped",
        "band logic: odd crossovers inclusive, even ones strict (eq. 4.5 edges swapped)",
        LAWS,
        "odd ^= (f_hz >= fc) if i % 2 else (f_hz > fc)",
        "odd ^= (f_hz > fc) if i % 2 else (f_hz >= fc)",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "laws-frs-hz-not-rad",
        "FRS compares (zs''/zs')^2 with crossovers in Hz, not rad/s (2*pi dropped)",
        LAWS,
        "omega2 = (2 * np.pi * np.asarray(crossovers, dtype=float)) ** 2",
        "omega2 = np.asarray(crossovers, dtype=float) ** 2",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "ctrl-frs-hz-not-rad",
        "the FRS controller squares its crossovers in Hz, not rad/s (2*pi dropped)",
        CONTROLLERS,
        "self._omega2 = (2 * np.pi * self.crossovers) ** 2",
        "self._omega2 = self.crossovers**2",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "laws-frs-parity-or",
        "the FRS band logic counts 'faster than any crossover' instead of the parity",
        LAWS,
        "return ~np.logical_xor.reduce(faster, axis=-1)",
        "return ~np.logical_or.reduce(faster, axis=-1)",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "ctrl-mixed-velocities-swapped",
        "the mixed SH/UNS force takes the hub velocity where SH is selected, the body's where UNS",
        CONTROLLERS,
        "return self._neg_c_a * np.where(use_sh, s.zs_dot, s.zu_dot)",
        "return self._neg_c_a * np.where(use_sh, s.zu_dot, s.zs_dot)",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "ctrl-sa-sh-add-velocity",
        "Skyhook ADD controller feeds the body velocity where eq. 3.9 needs its acceleration",
        LAW_KERNELS,
        "f = -(c_a if zs_ddot * stroke_dot > 0 else 0.0) * stroke_dot",
        "f = -(c_a if zs_dot * stroke_dot > 0 else 0.0) * stroke_dot",
        (LAW_TABLES, CONTROL),
    ),
    Mutant(
        "ctrl-sa-gh-add-body-acc",
        "Groundhook ADD controller feeds the body acceleration instead of the hub's (eq. 3.15)",
        LAW_KERNELS,
        "f = -(c_a if -zu_ddot * stroke_dot > 0 else 0.0) * stroke_dot",
        "f = -(c_a if -zs_ddot * stroke_dot > 0 else 0.0) * stroke_dot",
        (LAW_TABLES, CONTROL),
    ),
    Mutant(
        "ctrl-sa-mixed-hz-as-rad",
        "mixed Skyhook-ADD uses f_alpha in Hz as a rad/s selector frequency",
        CONTROLLERS,
        'return 2 * np.pi * self.params["f_alpha_hz"], None',
        'return self.params["f_alpha_hz"], None',
        (LAW_TABLES, CONTROL),
    ),
    Mutant(
        "ctrl-lqr-state-order",
        "LQR multiplies the zs' gain by zu' and the zu' gain by zs' (state order)",
        LAW_KERNELS,
        "-(k0 * stroke + k1 * zs_dot + k2 * tyre_defl + k3 * zu_dot)",
        "-(k0 * stroke + k1 * zu_dot + k2 * tyre_defl + k3 * zs_dot)",
        (f"{QC_RIG}::test_lqr_on_the_rig_has_the_closed_form_cost",),
    ),
    Mutant(
        "ctrl-mixed-mode-inverted",
        "mixed SH/UNS controllers record mode SH where they apply UNS and vice versa",
        CONTROLLERS,
        "use_sh = self.select_skyhook(s)\n        self.mode[...] = ~use_sh",
        "use_sh = self.select_skyhook(s)\n        self.mode[...] = use_sh",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "ctrl-crossovers-padded-zero",
        "a corner with fewer crossovers is padded with 0 Hz instead of +inf",
        CONTROLLERS,
        "table = np.full((len(corners), k), np.inf)",
        "table = np.full((len(corners), k), 0.0)",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "registry-overrides-ignored",
        "build_controller ignores the parameters it is given (defaults always)",
        REGISTRY,
        "params.update(overrides)",
        "pass  # overrides dropped",
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "registry-gh-is-uns",
        "the CLI name 'gh' builds the UNS controller (copy-paste in the registry)",
        REGISTRY,
        'LawSpec("gh", c.ActiveGroundhook,',
        'LawSpec("gh", c.UnsprungNegativeSkyhook,',
        (CONTROL, LAW_TABLES),
    ),
    Mutant(
        "registry-frs-qc-own-crossovers",
        "frs-qc uses each corner's own crossovers instead of the IWM quarter car's",
        REGISTRY,
        "FRS with the IWM quarter car's three crossovers on every corner (as the thesis)\",\n"
        '            ("zs_dot", "zs_ddot", "zu_dot"),\n'
        '            {"crossovers_hz": _QC_CROSS},',
        "FRS with the IWM quarter car's three crossovers on every corner (as the thesis)\",\n"
        '            ("zs_dot", "zs_ddot", "zu_dot"),\n'
        '            {"crossovers_hz": _CROSS},',
        (CONTROL, LAW_TABLES),
    ),
    # --- full-car sensing, tyre load, trace ---------------------------------------------------
    Mutant(
        "plant-stroke-dot-sign",
        "full car senses the stroke velocity with the wrong sign (zu' - zs')",
        KERNELS,
        "                elif j >= 4:\n",
        "                elif j == 4 or j == 6:\n",
        (FULL_CAR, VEHICLE),
    ),
    Mutant(
        "plant-hub-acc-gravity",
        "full car's sensed hub acceleration keeps gravity (only the body's is corrected)",
        KERNELS,
        "                if j == 1 or j == 3:\n",
        "                if j == 1:\n",
        (FULL_CAR, VEHICLE),
    ),
    Mutant(
        "plant-sense-y-component",
        "full car senses the lateral (y) component of the corner velocities/accelerations",
        PLANT,
        "self._i_sense = np.array([s.adr[0] + 2 for s in sensor] + joints, dtype=np.intp)",
        "self._i_sense = np.array([s.adr[0] + 1 for s in sensor] + joints, dtype=np.intp)",
        (FULL_CAR, VEHICLE),
    ),
    Mutant(
        "vehicle-tyre-load-dynamic-125",
        "dynamic tyre load 25 % too large (sigma_Fz 25 % high) in the tyre-load kernel",
        KERNELS,
        "max(((cst[c, 0] + cst[c, 1] * q) + cst[c, 2] * q_rate) + rim, 0.0)",
        "max((cst[c, 0] + 1.25 * (cst[c, 1] * q + cst[c, 2] * q_rate)) + rim, 0.0)",
        (FULL_CAR, VEHICLE),
    ),
    Mutant(
        "vehicle-tyre-load-no-damper",
        "tyre load drops the tyre damper force c_t * q'",
        KERNELS,
        "max(((cst[c, 0] + cst[c, 1] * q) + cst[c, 2] * q_rate) + rim, 0.0)",
        "max((cst[c, 0] + cst[c, 1] * q) + rim, 0.0)",
        (FULL_CAR, VEHICLE),
    ),
    Mutant(
        "vehicle-tyre-load-negative",
        "tyre load not clamped at zero: a wheel in the air pulls on the ground",
        KERNELS,
        "max(((cst[c, 0] + cst[c, 1] * q) + cst[c, 2] * q_rate) + rim, 0.0)",
        "((cst[c, 0] + cst[c, 1] * q) + cst[c, 2] * q_rate) + rim",
        (f"{TYRE}::test_tyre_load_is_never_negative_and_the_stops_are_counted",),
    ),
    Mutant(
        "plant-treads-not-seated",
        "treads above their patch are left to fall freely for a step (the old contact)",
        KERNELS,
        "        if not (gap > 0.0 or gap < -seat_depth):\n            continue\n",
        "        if True:\n            continue\n",
        (FULL_CAR, TYRE),
    ),
    Mutant(
        "trace-stop-hits-count-samples",
        "stop hits count every sample at a stop, not each engagement",
        TRACE,
        "np.count_nonzero(engaged[1:] & ~engaged[:-1])",
        "np.count_nonzero(engaged[1:])",
        (TYRE,),
    ),
    Mutant(
        "cam-not-averaged-across-width",
        "the cams across the tyre's width are not averaged (one cam on the centre row)",
        "src/unsprung/road/envelope.py",
        "    if half:\n        from scipy import ndimage",
        "    if False:\n        from scipy import ndimage",
        (TYRE_ENVELOPE,),
    ),
    Mutant(
        "cam-size",
        "the cam's semi-axis along the road is the wheel radius (not 1.471 R)",
        "src/unsprung/car/tyre.py",
        "CAM_LENGTH = 1.471",
        "CAM_LENGTH = 1.0",
        (TYRE_ENVELOPE,),
    ),
    Mutant(
        "cam-exponent-ellipse",
        "the cam is an ellipse (exponent 2, not 1.5174)",
        "src/unsprung/car/tyre.py",
        "CAM_ORDER = 1.5174",
        "CAM_ORDER = 2.0",
        (TYRE_ENVELOPE,),
    ),
    Mutant(
        "tandem-base-ignored",
        "the ground patches read the single cam (no tandem: a base of 0)",
        KERNELS,
        "half_base = cam_shift * (radius * (q_ra2 * rho + q_ra1 * math.sqrt(rho)))",
        "half_base = 0.0 * cam_shift * (radius * (q_ra2 * rho + q_ra1 * math.sqrt(rho)))",
        (TANDEM_POTHOLE, f"{GEROTEK_DRIVER}[10.0-gerotek_potholes]"),
    ),
    Mutant(
        "tandem-base-static",
        "the tandem base is the static one, whatever the load (a fixed comb)",
        KERNELS,
        "rho = max(qpos[i, q_tyre[c]] - hang_q[c], 0.0) / radius",
        "rho = (0.0 * qpos[i, q_tyre[c]] - hang_q[c]) / radius",
        (TANDEM_POTHOLE, f"{GEROTEK_TRACE}[10.0-gerotek_parallel_corrugations]"),
    ),
    Mutant(
        "tandem-one-pass",
        "a seated tread keeps the base it was seated with (no second plan)",
        "src/unsprung/car/plant.py",
        "TANDEM_PASSES = 8",
        "TANDEM_PASSES = 1",
        (f"{GEROTEK_TRACE}[10.0-gerotek_potholes]",),
    ),
    Mutant(
        "envelope-disc-no-width",
        "the disc envelope ignores the tyre's width (a knife-edge wheel)",
        "src/unsprung/road/envelope.py",
        "    src = dilate_segment_y(z - ref, width, dy)",
        "    src = z - ref",
        (f"{TYRE_ENVELOPE}::test_the_rigid_disc_climbs_a_step_on_its_arc_across_its_width",),
    ),
    Mutant(
        "tyre-enveloping-is-rigid",
        "--tyre enveloping builds the rigid disc's surface",
        "src/unsprung/car/tyre.py",
        "        return road.cam_envelope(*cam_axes(radius, envelope_scale), TYRE_WIDTH_M)"
        " + radius",
        '        return road.envelope(radius, TYRE_WIDTH_M, shape="disc") + radius',
        (TYRE_ENVELOPE,),
    ),
    Mutant(
        "road-profile-scale-ignored",
        "fit_to = profile leaves the random layer unscaled (features on top of Table 2.3)",
        "src/unsprung/road/build.py",
        "            layer *= profile_scale(",
        "            layer *= 1.0 or profile_scale(",
        (SYNTH,),
    ),
    Mutant(
        "linear-roll-no-gravity",
        "the 7-DOF car's roll stiffness lacks gravity's overturning moment",
        "src/unsprung/car/linear.py",
        "    k[2, 2] -= info.sprung_mass * info.gravity * h_roll",
        "    k[2, 2] -= 0.0",
        (f"{VEHICLE}::test_roll_frequency_matches_the_7dof_car_with_the_same_roll_axis",),
    ),
    Mutant(
        "vehicle-qc-ms-keeps-tread",
        "corner quarter car's m_s counts the tread and wheel as sprung mass",
        VEHICLE_PY,
        "m_s = (self.f_z0 - (self.m_u + self.m_below) * self.gravity) / self.gravity",
        "m_s = (self.f_z0 - self.m_u * self.gravity) / self.gravity",
        (f"{VEHICLE}::test_corner_quarter_cars_share_out_the_sprung_mass",),
    ),
    Mutant(
        "vehicle-f_z0-no-below-mass",
        "static tyre load read back without the mass below the tyre spring",
        VEHICLE_PY,
        "f_z0=-k_t * tyre_ref + m_below * g,",
        "f_z0=-k_t * tyre_ref,",
        (VEHICLE,),
    ),
    Mutant(
        "vehicle-axle-load-swapped",
        "static axle loads swapped: front carries the rear share (b and a swapped)",
        VEHICLE_PY,
        "f_z0 = total * g * (b_total if front else a_total) / wheelbase / 2",
        "f_z0 = total * g * (a_total if front else b_total) / wheelbase / 2",
        (VEHICLE,),
    ),
    Mutant(
        "trace-stroke-dot-sign",
        "trace's stroke_dot has the wrong sign (joint rate not negated)",
        TRACE,
        "stroke_dot=-double(vel, slice(1, 5)),",
        "stroke_dot=double(vel, slice(1, 5)),",
        (FULL_CAR, VEHICLE, RECORD),
    ),
    Mutant(
        "trace-tyre-load-susp-rates",
        "trace's tyre load uses the suspension rates for the tyre damper term",
        TRACE,
        "f_z = info.tyre_load(tyre_q, double(vel, slice(5, 9)))",
        "f_z = info.tyre_load(tyre_q, double(vel, slice(1, 5)))",
        (FULL_CAR, VEHICLE, RECORD),
    ),
    Mutant(
        "trace-a_z-keeps-gravity",
        "trace's CoG a_z is the accelerometer reading with gravity left in",
        TRACE,
        "a_z=double(sd, 16) - g,",
        "a_z=double(sd, 16),",
        (FULL_CAR, VEHICLE, RECORD),
    ),
    Mutant(
        "trace-zu_ddot-keeps-gravity",
        "trace's hub acceleration zu_ddot keeps gravity",
        TRACE,
        "zu_ddot=double(sd, slice(12, 16)) - g,",
        "zu_ddot=double(sd, slice(12, 16)),",
        (FULL_CAR, VEHICLE, RECORD),
    ),
    Mutant(
        "kpis-comfort-at-corner",
        "run_kpis scores comfort on the front-left corner's body acceleration, not the CoG",
        TRACE,
        "out = kpi.ride_comfort(tr.a_z, fs, weighting, scored=sl)",
        "out = kpi.ride_comfort(tr.zs_ddot[:, 0], fs, weighting, scored=sl)",
        (FULL_CAR,),
    ),
    Mutant(
        "kpis-sigma-fz-whole-trace",
        "run_kpis computes sigma_Fz over the whole trace, lead-in and run-out included",
        TRACE,
        "sig = kpi.sigma_fz(tr.f_z[sl], run.info.f_z0)",
        "sig = kpi.sigma_fz(tr.f_z, run.info.f_z0)",
        (FULL_CAR,),
    ),
    # --- weightings ---------------------------------------------------------------------------
    Mutant(
        "wv-numerator-typo",
        "Zuo-Nayfeh Wv numerator s^2 coefficient 11363 instead of 11336 (transposed digits)",
        WEIGHTING_PY,
        "(87.72, 1138.0, 11336.0, 5453.0, 5509.0)",
        "(87.72, 1138.0, 11363.0, 5453.0, 5509.0)",
        (WEIGHTING, CLI_METRICS),
    ),
    Mutant(
        "wv-denominator-typo",
        "Zuo-Nayfeh Wv denominator s^3 coefficient 2594.83 instead of 2549.83",
        WEIGHTING_PY,
        "(1.0, 92.6854, 2549.83, 25969.0, 81057.0, 79783.0)",
        "(1.0, 92.6854, 2594.83, 25969.0, 81057.0, 79783.0)",
        (WEIGHTING, CLI_METRICS),
    ),
    Mutant(
        "wms-denominator-typo",
        "Zuo-Nayfeh Wms denominator s coefficient 18.25 instead of 18.52",
        WEIGHTING_PY,
        "(1.0, 7.757, 19.06, 28.37, 18.52, 7.23)",
        "(1.0, 7.757, 19.06, 28.37, 18.25, 7.23)",
        (WEIGHTING, KPI),
    ),
    Mutant(
        "wk-av-transition-no-zero",
        "exact Wk's acceleration-velocity transition loses its (1 + s/w3) numerator",
        WEIGHTING_PY,
        "num.append(np.array([w4**2 / w3, w4**2]))",
        "num.append(np.array([w4**2]))",
        (WEIGHTING,),
    ),
    Mutant(
        "wf-upward-step-swapped",
        "exact Wf's upward step has f5 and f6 swapped (0.10 / 0.0625 Hz)",
        WEIGHTING_PY,
        "0.0625,\n    0.80,\n    0.10,\n",
        "0.10,\n    0.80,\n    0.0625,\n",
        (WEIGHTING,),
    ),
    Mutant(
        "weighting-no-padding",
        "frequency-domain weighting without zero padding (circular wrap-around)",
        WEIGHTING_PY,
        "pad = int(math.ceil(w.settling_time() * fs_hz))",
        "pad = 0",
        (WEIGHTING,),
    ),
    Mutant(
        "families-iso-sickness-wms",
        "the 'iso' family weights motion sickness with Zuo-Nayfeh Wms instead of exact Wf",
        WEIGHTING_PY,
        '"iso": (WK, WF)',
        '"iso": (WK, WMS)',
        (CLI_METRICS, KPI),
    ),
    # --- KPIs ---------------------------------------------------------------------------------
    Mutant(
        "kpi-ms-doses-from-wv",
        "vdv_ms and msdv computed from the Wv-weighted signal, not the motion-sickness one",
        KPI_PY,
        '"vdv_ms": float(vdv(a_ms, fs_hz)),\n        "msdv": float(msdv(a_ms, fs_hz)),',
        '"vdv_ms": float(vdv(a_v, fs_hz)),\n        "msdv": float(msdv(a_v, fs_hz)),',
        (KPI, CLI_METRICS),
    ),
    Mutant(
        "kpi-weighting-iso-ignored",
        "ride_comfort ignores --weighting iso and always uses the Zuo-Nayfeh family",
        KPI_PY,
        "w_comfort, w_sick = FAMILIES[weighting]",
        'w_comfort, w_sick = FAMILIES["zuo-nayfeh"]',
        (KPI, CLI_METRICS),
    ),
    Mutant(
        "cli-metrics-weighting-dropped",
        "`unsprung metrics --weighting iso` scores with the default weighting",
        METRICS_CMD,
        "ride_comfort(record.values, record.fs_hz, args.weighting, scored=record.scored)",
        "ride_comfort(record.values, record.fs_hz, scored=record.scored)",
        (CLI_METRICS,),
    ),
    Mutant(
        "kpi-vdv-time-normalised",
        "VDV as (mean a_w^4)^1/4, time-normalised (eq. 2.15 integrates, dt = 1/fs)",
        KPI_PY,
        "return (np.sum(a_w**4, axis=axis) / fs_hz) ** 0.25",
        "return np.mean(a_w**4, axis=axis) ** 0.25",
        (KPI,),
    ),
    Mutant(
        "kpi-sigma-fz-mean-static-load",
        "sigma_Fz measures every wheel's load from the mean static load, not its own",
        KPI_PY,
        "np.mean(((f_z - f_z0) / f_z0) ** 2, axis=0)",
        "np.mean(((f_z - np.mean(f_z0)) / f_z0) ** 2, axis=0)",
        (KPI,),
    ),
    Mutant(
        "kpi-performance-index-magnitude",
        "performance index integrates |H| instead of |H|^2 (eqs. 2.9-2.11)",
        KPI_PY,
        "mag2 = np.abs(np.asarray(h)) ** 2",
        "mag2 = np.abs(np.asarray(h))",
        (KPI,),
    ),
    # --- road synthesis, ISO 8608, spectra, CRG -----------------------------------------------
    Mutant(
        "synth-amplitude-two-sided",
        "synthesis amplitude from G*dphi without the /2 (one- vs two-sided PSD)",
        SYNTH_PY,
        "amp = np.sqrt(power_law_psd(k, A, n) * dphi_x / 2.0)",
        "amp = np.sqrt(power_law_psd(k, A, n) * dphi_x)",
        (SYNTH,),
    ),
    Mutant(
        "synth-lateral-exponent",
        "lateral sharing integrates kappa^-(n+2) instead of kappa^-(n+1) (wrong exponent)",
        SYNTH_PY,
        "F = special.betainc(0.5, n / 2.0, t * t / (1.0 + t * t))",
        "F = special.betainc(0.5, (n + 1) / 2.0, t * t / (1.0 + t * t))",
        (SYNTH,),
    ),
    Mutant(
        "iso8608-phi0-one",
        "ISO 8608 reference spatial frequency 1 cycle/m instead of 0.1",
        SPEC_PY,
        "ISO8608_PHI0_CPM = 0.1",
        "ISO8608_PHI0_CPM = 1.0",
        (SYNTH, SPEC, ROAD_CLI),
    ),
    Mutant(
        "iso8608-class-c-typo",
        "ISO 8608 class C mean G(phi0) 265e-6 instead of 256e-6 m^3",
        SPEC_PY,
        '"C": 256e-6,',
        '"C": 265e-6,',
        (SYNTH,),
    ),
    Mutant(
        "spectrum-coherence-one-segment",
        "track coherence from a single Welch segment (reads 1 everywhere)",
        SPECTRUM_PY,
        "nper = min(welch_segment(n, dx_m, band_lo_cpm), max(8, n // 4))",
        "nper = welch_segment(n, dx_m, band_lo_cpm)",
        (SYNTH, ROAD_CLI),
    ),
    Mutant(
        "crg-refine-floor",
        "CRG refinement factor rounded down: a coarse grid stays coarser than requested",
        CRG_PY,
        "k = max(1, math.ceil(step / max_step - 1e-9))",
        "k = max(1, math.floor(step / max_step))",
        (CRG,),
    ),
    Mutant(
        "crg-window-end-exclusive",
        "CRG window drops a node that lies exactly on its upper edge (off by one)",
        CRG_PY,
        "i1 = int(np.floor((hi - axis[0]) / step + 1e-6))",
        "i1 = int(np.floor((hi - axis[0]) / step - 1e-6))",
        (CRG,),
    ),
    Mutant(
        "crg-v-mirrored",
        "CRG rows reversed: the road is mirrored left-right (v direction lost)",
        CRG_PY,
        "z = z.T  # (nv, nu)",
        "z = z.T[::-1]  # (nv, nu)",
        (CRG,),
    ),
    # --- linear quarter car -------------------------------------------------------------------
    Mutant(
        "qc-uns-feedback-sign",
        "quarter-car state space adds g_u to the sprung-mass coupling instead of subtracting",
        QC_PY,
        "(c_s - g_u) / m_s],",
        "(c_s + g_u) / m_s],",
        (QUARTER,),
    ),
    Mutant(
        "qc-tyre-defl-absolute",
        "frequency response's tyre deflection is z_u, not z_u - z_r",
        QC_PY,
        "FrequencyResponse(f, s**2 * z_s, z_s, s**2 * z_u, z_u - 1.0)",
        "FrequencyResponse(f, s**2 * z_s, z_s, s**2 * z_u, z_u)",
        (QUARTER,),
    ),
    Mutant(
        "qc-no-tyre-damping-input",
        "quarter-car state space drops the road-velocity input c_t/m_u (tyre damping)",
        QC_PY,
        "e = np.array([0.0, 0.0, 0.0, c_t / m_u])",
        "e = np.zeros(4)",
        (QUARTER, QC_RIG),
    ),
    Mutant(
        "qc-gh-gain-sign",
        "linear groundhook gain g_u = +c_a (it is UNS then)",
        QC_PY,
        '"gh": (0.0, -c_a),',
        '"gh": (0.0, c_a),',
        (f"{QC_RIG}::test_rig_matches_analytic_frequency_response[gh]",),
    ),
    Mutant(
        "qc-body-resonance-no-tyre",
        "body resonance of eq. 3.1 without the tyre spring in series: sqrt(k_s/m_s)",
        QC_PY,
        "w_s = math.sqrt(qc.k_s * qc.k_t / (qc.k_s + qc.k_t) / qc.m_s)",
        "w_s = math.sqrt(qc.k_s / qc.m_s)",
        (QUARTER,),
    ),
    # --- sweeps, seed ensembles, the report ---------------------------------------------------
    Mutant(
        "ensemble-normal-not-t",
        "seed intervals use the normal 1.96 instead of Student's t (too narrow for few seeds)",
        ENSEMBLE_PY,
        "half = float(t.ppf(0.975, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))",
        "half = float(1.96 * x.std(ddof=1) / math.sqrt(x.size))",
        (ENSEMBLE,),
    ),
    Mutant(
        "ensemble-verdict-sides-swapped",
        "a finding whose interval lies below 1 counts as reproduced when the thesis says worse",
        ENSEMBLE_PY,
        "return REPRODUCED if thesis_better else CONTRADICTED",
        "return CONTRADICTED if thesis_better else REPRODUCED",
        (ENSEMBLE,),
    ),
    Mutant(
        "report-doubt-front-wheels-only",
        "the lift-off check looks at the front wheels only (the rear ones lift first)",
        "src/unsprung/metrics/doubt.py",
        "return [self.key.format(wheel=w) for w in CORNER_SUFFIXES]",
        "return [self.key.format(wheel=w) for w in CORNER_SUFFIXES[:2]]",
        (DOUBT,),
    ),
    Mutant(
        "sweep-c_a-not-passed",
        "a sweep's c_a never reaches the controller: every gain runs at the default 800",
        SWEEPSPEC_PY,
        '        params["c_a"] = float(run["c_a"])',
        "        pass",
        (f"{SWEEP}::test_a_run_that_cannot_start_fails_alone_and_its_batch_mates_run",),
    ),
    Mutant(
        "variant-radpm-exponent",
        "per rad/m PSD read with (2π)^(n-1) instead of (2π)^(1-n)",
        VARIANT_PY,
        '"one-sided-radpm": lambda n: (2 * math.pi) ** (1.0 - n),',
        '"one-sided-radpm": lambda n: (2 * math.pi) ** (n - 1.0),',
        (VARIANT,),
    ),
    # --- sensors from the state, single-precision surface grids, recordings ------------------
    Mutant(
        "kinematics-slide-cross-sign",
        "the hub's offset below the chassis takes its slide travel with the wrong sign (ω × e_z·s)",
        KERNELS,
        "hz = s + hub_r[c, 2]",
        "hz = -s + hub_r[c, 2]",
        ("tests/test_kinematics.py",),
    ),
    Mutant(
        "kinematics-no-slide-rate",
        "the hub velocity from the state leaves out the suspension's slide rate",
        KERNELS,
        "(hub + wr[r, 5] * s_rate)",
        "(hub + 0.0 * s_rate)",
        ("tests/test_kinematics.py", FULL_CAR),
    ),
    Mutant(
        "kinematics-skew-transposed",
        "the angular-velocity cross product is built transposed (−ω × r)",
        KERNELS,
        "            wr[r, 0] = wr[r, 4] * oz - wr[r, 5] * oy\n"
        "            wr[r, 1] = -wr[r, 3] * oz + wr[r, 5] * ox\n"
        "            wr[r, 2] = wr[r, 3] * oy - wr[r, 4] * ox\n",
        "            wr[r, 0] = -(wr[r, 4] * oz - wr[r, 5] * oy)\n"
        "            wr[r, 1] = -(-wr[r, 3] * oz + wr[r, 5] * ox)\n"
        "            wr[r, 2] = -(wr[r, 3] * oy - wr[r, 4] * ox)\n",
        ("tests/test_kinematics.py",),
    ),
    Mutant(
        "kinematics-rotation-sign",
        "the chassis rotation's R_02 entry takes 2xz − 2wy (the transposed entry's sign)",
        KERNELS,
        "wr[0, 5] = 2.0 * (w * y) + 2.0 * (x * z)",
        "wr[0, 5] = -2.0 * (w * y) + 2.0 * (x * z)",
        ("tests/test_kinematics.py",),
    ),
    Mutant(
        "kinematics-wheel-without-tread",
        "the wheel centre is put at the hub, without the tread's travel below it",
        KERNELS,
        "wz = (s + t) + hub_r[c, 2]",
        "wz = (s + 0.0 * t) + hub_r[c, 2]",
        ("tests/test_kinematics.py",),
    ),
    Mutant(
        "contact-normal-y-sign",
        "the patches' unit normals are written with the lateral slope's sign flipped",
        KERNELS,
        "        -g_y * inv,\n",
        "        g_y * inv,\n",
        ("tests/test_vehicle_contact.py::test_patch_normals_and_a_plan_at_one_lateral_position",),
    ),
    Mutant(
        "plant-sensors-not-refreshed",
        "the plant steps without the forward stages and forgets to recompute the sensors",
        PLANT,
        "        self.batch.step(ids, stage=self._step_stage)\n        self._refresh_sensors()",
        "        self.batch.step(ids, stage=self._step_stage)",
        (FULL_CAR,),
    ),
    Mutant(
        "contact-grid-offset-dropped",
        "the patches are put at the single-precision grid's heights without its offset",
        KERNELS,
        "        return h + g[5], sy * (0.5 / g[4]), 0.0\n",
        "        return h, sy * (0.5 / g[4]), 0.0\n",
        (
            "tests/test_vehicle_contact.py::test_wheel_centres_follow_full_radius_wheels_within_1mm_rms",
        ),
    ),
    Mutant(
        "contact-tandem-offset-dropped",
        "the enveloping tyre's patches are put at the grid's heights without its offset",
        KERNELS,
        "return 0.5 * ((ha + g[5]) + (hb + g[5])), ",
        "return 0.5 * (ha + hb), ",
        (f"{TYRE_ENVELOPE}::test_wheel_centres_ride_the_tandem_over_a_pothole[1.0]",),
    ),
    Mutant(
        "law-names-case-sensitive",
        "a law typed in capitals, as the tables print it, is refused",
        REGISTRY,
        "    if name.lower() in folded:\n",
        "    if False:\n",
        (CONTROL,),
    ),
    Mutant(
        "law-name-no-suggestion",
        "a misspelt law gets the list of names but no suggestion of the nearest",
        REGISTRY,
        'hint = f" (did you mean {folded[close[0]]!r}?)" if close else ""',
        'hint = ""',
        (CONTROL,),
    ),
    Mutant(
        "sweep-vehicle-error-unnamed",
        "a vehicle parameter the car refuses is reported as the vehicle, not where it is set",
        "src/unsprung/study/sweep/spec.py",
        "                        fail(key, value, alone)\n",
        "                        pass\n",
        ("tests/test_sweep.py::test_bad_specs_exit_2_with_one_line_before_any_run",),
    ),
    Mutant(
        "sweep-axes-origin-dropped",
        "an axis's bad value is named as the field alone, not as axes.<field>",
        "src/unsprung/study/sweep/spec.py",
        '    out.update({k: f"axes.{k}" for g in grids for k in g})\n',
        "",
        ("tests/test_sweep.py::test_bad_specs_exit_2_with_one_line_before_any_run",),
    ),
    Mutant(
        "cache-read-not-touched",
        "an entry read is not marked as used, so the bound drops it by its age alone",
        "src/unsprung/road/cache.py",
        "    _touch(path_of(key))\n",
        "",
        ("tests/test_road_cache.py",),
    ),
    Mutant(
        "cache-prunes-the-new-entry",
        "the bound may remove the entry just written",
        "src/unsprung/road/cache.py",
        "        if path == keep:\n            continue\n",
        "",
        ("tests/test_road_cache.py",),
    ),
    Mutant(
        "scenario-nominal-label",
        "the scripts' table calls passive by the thesis's label, Nominal",
        "src/unsprung/study/scenario.py",
        "name = DISPLAY.get(label, label)",
        "name = label",
        (REPORT,),
    ),
    Mutant(
        "replay-viewer-port-unchecked",
        "a taken --web-port reaches the viewer, which prints its raw error",
        "src/unsprung/commands/replay.py",
        '        require_free_port(args.bind, args.web_port, "--web-port")\n',
        "        pass\n",
        (RECORD,),
    ),
    Mutant(
        "metrics-scored-ignored",
        "metrics --scored scores the whole trace, lead-in and run-out included",
        "src/unsprung/metrics/records.py",
        "    rows_scored = _scored_rows(path, header, rows) if scored else slice(None)\n",
        "    rows_scored = slice(None)\n",
        (f"{CLI_METRICS}::test_a_run_trace_scores_as_the_run_did",),
    ),
    Mutant(
        "metrics-time-column-not-found",
        "metrics looks for a column t only, not for a trace's t_s",
        "src/unsprung/metrics/records.py",
        'TIME_COLUMNS = ("t", "t_s")',
        'TIME_COLUMNS = ("t",)',
        (f"{CLI_METRICS}::test_a_run_trace_scores_as_the_run_did",),
    ),
    Mutant(
        "plot-columns-endpoints",
        "the time histories keep each column's first and last sample, not its extremes",
        "src/unsprung/study/report/signals.py",
        "out[name] = np.stack((first, second), axis=1).ravel()",
        "out[name] = np.stack((runs[:, 0], runs[:, -1]), axis=1).ravel()",
        (REPORT,),
    ),
    Mutant(
        "plot-columns-order",
        "a column's least and greatest values are drawn in the wrong order when the peak leads",
        "src/unsprung/study/report/signals.py",
        "first = np.where(lo <= hi, runs.min(axis=1), runs.max(axis=1))",
        "first = np.where(lo >= hi, runs.min(axis=1), runs.max(axis=1))",
        (REPORT,),
    ),
    Mutant(
        "kernel-tread-rate-kept",
        "a seated tread keeps its velocity instead of the patch's (it carries on into the road)",
        KERNELS,
        "        qvel[i, v_tyre[c]] = rate\n",
        "        qvel[i, v_tyre[c]] = qvel[i, v_tyre[c]]\n",
        (FULL_CAR, TYRE),
    ),
    Mutant(
        "kernel-plan-not-extrapolated",
        "a plan of several steps puts every step's patch where the probe is now",
        KERNELS,
        "coef, g[i], x + (k * timestep) * vx, y, timestep * vx, half_base,",
        "coef, g[i], x, y, timestep * vx, half_base,",
        ("tests/test_bench.py::test_patches_planned_ahead_match_patches_planned_every_step",),
    ),
    Mutant(
        "record-signals-full-rate-times",
        "the 500 Hz signals are sent with every second value but every time stamp",
        "src/unsprung/record/signals.py",
        'rec, f"signals/{entity}", tr.t[rows], getattr(tr, field)[rows])',
        'rec, f"signals/{entity}", tr.t[: rows.size], getattr(tr, field)[rows])',
        (RECORD,),
    ),
    Mutant(
        "sensing-no-acc-high-pass",
        "realistic sensing integrates the biased acceleration without high-passing it",
        "src/unsprung/car/sensing.py",
        "self.velocity += self.dt * self._acc_hp",
        "self.velocity += self.dt * acc",
        ("tests/test_sensing.py",),
    ),
    Mutant(
        "sensing-lag-euler-step",
        "the actuator lag steps by Δt/τ (forward Euler) instead of the exact 1 − e^(−Δt/τ)",
        "src/unsprung/car/sensing.py",
        "self.alpha = -math.expm1(-dt / tau)",
        "self.alpha = dt / tau",
        ("tests/test_sensing.py",),
    ),
    Mutant(
        "three-mode-gh-is-uns",
        "the three-mode law applies UNS, not Groundhook, in its wheel-hop band",
        "src/unsprung/control/controllers.py",
        "return np.where(in_band, laws.groundhook(s.zu_dot, self.c_a), sh_or_uns)",
        "return np.where(in_band, laws.uns(s.zu_dot, self.c_a), sh_or_uns)",
        ("tests/test_three_mode.py",),
    ),
    Mutant(
        "blend-no-alternation",
        "the blend adds its high-passes instead of alternating their signs",
        "src/unsprung/control/controllers.py",
        "self._sign = np.where(np.arange(k) % 2 == 0, 1.0, -1.0)",
        "self._sign = np.ones(k)",
        ("tests/test_three_mode.py",),
    ),
    Mutant(
        "lp-estimate-half-ratio",
        "the linear-prediction estimate forgets the 2 in cos ωΔ = ⟨x(x₊ + x₋)⟩ / 2⟨x²⟩",
        "src/unsprung/control/estimators.py",
        "cos = np.divide(self._num, 2 * self._den,",
        "cos = np.divide(self._num, self._den,",
        ("tests/test_three_mode.py",),
    ),
    Mutant(
        "control-rate-ignored-compiled",
        "the loop computes the compiled laws every step whatever their control rate",
        "src/unsprung/control/loop.py",
        "if compiled is not None and k % hold == 0:",
        "if compiled is not None:",
        (
            "tests/test_sensing.py::test_the_law_holds_its_force_between_updates_at_its_control_rate",
        ),
    ),
    Mutant(
        "control-rate-ignored",
        "the loop calls the laws it calls one block at a time every step whatever their"
        " control rate",
        "src/unsprung/control/loop.py",
        "for block in blocks if k % hold == 0 else ():",
        "for block in blocks:",
        (
            "tests/test_sensing.py::test_the_law_holds_its_force_between_updates_at_its_control_rate",
        ),
    ),
    Mutant(
        "h2-filter-reads-the-tyre",
        "the H2 law feeds its comfort filter the tyre deflection and its road-holding filter"
        " the acceleration",
        "src/unsprung/control/controllers.py",
        "u = np.stack((s.zs_ddot, s.tyre_defl), axis=-1)",
        "u = np.stack((s.tyre_defl, s.zs_ddot), axis=-1)",
        ("tests/test_h2.py::test_h2_on_the_rig_matches_its_closed_loop",),
    ),
    Mutant(
        "h2-no-holding-weight",
        "the H2 design drops the road-holding term from its state weight",
        "src/unsprung/control/h2.py",
        "q = q_c * np.outer(p.c_c, p.c_c) + q_rh * np.outer(p.c_rh, p.c_rh)",
        "q = q_c * np.outer(p.c_c, p.c_c)",
        ("tests/test_h2.py::test_the_h2_gain_is_the_minimum_of_its_cost",),
    ),
    Mutant(
        "h2-filter-hold-without-dt",
        "the weighting filters' hold forgets the period on the input matrix",
        "src/unsprung/control/h2.py",
        "block[:n, n:] = b * dt",
        "block[:n, n:] = b",
        ("tests/test_h2.py::test_discrete_filters_are_the_exact_hold_of_the_continuous_ones",),
    ),
    Mutant(
        "h2-uns-reference-sign",
        "the H2 indices take UNS's force reference with the wrong sign (Groundhook's)",
        "src/unsprung/control/h2.py",
        "uns_gain[3] = qc.c_a  # F = −c_a ż_u",
        "uns_gain[3] = -qc.c_a  # F = −c_a ż_u",
        ("tests/test_h2.py::test_h2_powers_are_the_frequency_domain_integrals",),
    ),
    # --- road preview ------------------------------------------------------------------------
    Mutant(
        "preview-feedforward-sign",
        "h2-preview adds its feedforward with the wrong sign",
        "src/unsprung/control/preview_laws.py",
        "return f + self._road.dot(self._weights)",
        "return f - self._road.dot(self._weights)",
        ("tests/test_preview.py::test_the_law_on_a_linear_quarter_car_meets_its_closed_form",),
    ),
    Mutant(
        "preview-chain-one-period-old",
        "the delay chain reads each height one period older than it is",
        "src/unsprung/control/road_ahead.py",
        "age = self.lengths[..., None] - j + lag",
        "age = self.lengths[..., None] - j + lag + 1",
        ("tests/test_preview.py::test_ideal_and_sensor_chains_are_the_road_ahead",),
    ),
    Mutant(
        "preview-sensor-latency-ignored",
        "the sensor's readings are used before they arrive (the latency left out of the chain)",
        "src/unsprung/control/road_ahead.py",
        "age = self.lengths[..., None] - j + lag",
        "age = self.lengths[..., None] - j",
        ("tests/test_preview.py::test_ideal_and_sensor_chains_are_the_road_ahead",),
    ),
    Mutant(
        "preview-length-not-speed-scaled",
        "the chain's periods are the preview length over the period, not over the distance"
        " a period covers at the car's speed",
        "src/unsprung/control/road_ahead.py",
        "n = np.rint(np.asarray(preview_m, float) / (np.asarray(speed, float) * dt)).astype(int)",
        "n = np.rint(np.asarray(preview_m, float) / dt).astype(int)",
        (
            "tests/test_preview.py::test_wheelbase_chain_is_the_front_corners_road_a_wheelbase_later",
        ),
    ),
    Mutant(
        "preview-ring-not-speed-scaled",
        "the ring reads its far point the chain's periods ahead in metres, not at the speed",
        "src/unsprung/control/road_ahead.py",
        "self._push(self.view.wheel_x() + self._ages * step)",
        "self._push(self.view.wheel_x() + self._ages * self.dt)",
        ("tests/test_preview.py::test_ideal_and_sensor_chains_are_the_road_ahead",),
    ),
    Mutant(
        "preview-wheelbase-reads-the-past",
        "the rear corners read the fronts' road behind them instead of ahead",
        "src/unsprung/control/road_ahead.py",
        "age = (gap[..., None] - j * (self.speed",
        "age = (gap[..., None] + j * (self.speed",
        (
            "tests/test_preview.py::test_wheelbase_chain_is_the_front_corners_road_a_wheelbase_later",
        ),
    ),
    Mutant(
        "preview-sensor-cells-per-corner",
        "each corner's sensor cells get their own errors (front and rear of a side disagree)",
        "src/unsprung/control/road_ahead.py",
        "side = np.array([0, 1, 0, 1])  # fl, rl share the left track; fr, rr the right",
        "side = np.array([0, 1, 2, 3])  # fl, rl share the left track; fr, rr the right",
        ("tests/test_preview.py::test_sensor_errors_are_per_cell_and_shared_by_a_side",),
    ),
    Mutant(
        "preview-weights-reversed",
        "the chain's weights are laid on it in reverse (the far end weighed as the near)",
        "src/unsprung/control/preview.py",
        "    weights[:n] += h\n    weights[1:] -= h",
        "    weights[:n] -= h\n    weights[1:] += h",
        ("tests/test_preview.py::test_chain_weights_are_the_continuous_feedforward",),
    ),
    Mutant(
        "preview-cost-infinite-horizon",
        "the preview's cost reduction takes the whole future whatever the preview",
        "src/unsprung/control/preview.py",
        "w_tau = w_inf - decay @ w_inf @ decay.T",
        "w_tau = w_inf",
        ("tests/test_preview.py::test_the_cost_falls_with_the_preview_to_the_noncausal_limit",),
    ),
    Mutant(
        "preview-powers-forget-the-approach",
        "the output powers drop the motion the feedforward gives before the impulse arrives",
        "src/unsprung/control/preview.py",
        "x0 += z[steps, :n]",
        "x0 += 0.0 * z[steps, :n]",
        ("tests/test_preview.py::test_preview_powers_add_up_to_the_cost_formula",),
    ),
    Mutant(
        "preview-constraint-without-preview",
        "the road-holding constraint is solved for the law without its feedforward",
        "src/unsprung/control/h2.py",
        'return h2_indices(qc, design, preview_s)["holding"] - holding_ratio',
        'return h2_indices(qc, design)["holding"] - holding_ratio',
        ("tests/test_preview.py::test_the_constrained_preview_design_holds_its_constraints",),
    ),
    Mutant(
        "preview-sensor-no-latency",
        "the look-ahead sensor has no latency (reads L ahead, used at once)",
        "src/unsprung/control/road_ahead.py",
        "self._lag = int(round(self.sensor.latency_s / dt))",
        "self._lag = 0",
        ("tests/test_preview.py::test_ideal_and_sensor_chains_are_the_road_ahead",),
    ),
    Mutant(
        "preview-wheelbase-target-speed",
        "the wheelbase delay is taken at the target speed, not the speed driven",
        "src/unsprung/control/road_ahead.py",
        "per_period = (xf[..., -1] - xf[..., 0]) / (w - 1)",
        "per_period = self.speed[:, None] * self.dt",
        (
            "tests/test_preview.py::test_wheelbase_chain_is_the_front_corners_road_a_wheelbase_later",
        ),
    ),
    Mutant(
        "preview-wheelbase-deflection-sign",
        "the fronts' road is hub height plus tyre deflection",
        "src/unsprung/control/road_ahead.py",
        "self._hub - state.tyre_defl[:, :2]",
        "self._hub + state.tyre_defl[:, :2]",
        (
            "tests/test_preview.py::test_wheelbase_chain_is_the_front_corners_road_a_wheelbase_later",
        ),
    ),
    Mutant(
        "preview-every-car-at-the-first-speed",
        "h2-preview designs every car of a block for the first car's preview time",
        "src/unsprung/control/preview_laws.py",
        "n = int(road.lengths[i, c])",
        "n = int(road.lengths[0, c])",
        ("tests/test_preview.py::test_a_block_of_cars_at_two_speeds_is_each_car_alone",),
    ),
    Mutant(
        "sh-preview-feedforward-sign",
        "sh-preview adds the road the suspension passes instead of cancelling it",
        "src/unsprung/control/preview_laws.py",
        "feed = -gain * (self.c_s * velocity + self.k_s * (end - self._slow))",
        "feed = gain * (self.c_s * velocity + self.k_s * (end - self._slow))",
        ("tests/test_preview.py::test_sh_preview_cancels_a_road_its_wheels_follow",),
    ),
    Mutant(
        "report-preview-sentence-always",
        "the report's discussion says preview laws ran whatever ran",
        "src/unsprung/study/report/discussion.py",
        "preview = [c for c in controllers if c in PREVIEW_LAWS]",
        "preview = list(PREVIEW_LAWS)",
        ("tests/test_report.py::test_the_discussion_says_a_preview_law_reads_the_road_ahead",),
    ),
    Mutant(
        "road-roughness-unbounded",
        "a road may state any roughness coefficient (its heights overflow to inf)",
        "src/unsprung/road/spec.py",
        'A = t.number("A_m3", positive=True, maximum=ROUGHNESS_MAX_M3)',
        'A = t.number("A_m3", positive=True)',
        ("tests/test_road_spec.py",),
    ),
    Mutant(
        "road-index-unbounded-below",
        "a road may state any positive road index (n = 2.2e-308 gives NaN heights)",
        "src/unsprung/road/spec.py",
        'n = t.number("n", minimum=ROUGHNESS_MIN_N, maximum=6.0)',
        'n = t.number("n", positive=True, maximum=6.0)',
        ("tests/test_road_spec.py",),
    ),
    Mutant(
        "comfort-weighted-from-scored-rows",
        "the motion-sickness weighting starts at rest on the scored rows (its start-up rings)",
        KPI_PY,
        "a_ms = apply_weighting(a_z, fs_hz, w_sick)[rows]",
        "a_ms = apply_weighting(a_z[rows], fs_hz, w_sick)",
        (KPI,),
    ),
    Mutant(
        "seat-scores-its-run-in",
        "a seat's values cover the whole record, run-in included, whatever rows are scored",
        "src/unsprung/metrics/iso2631.py",
        "rows = scored or slice(None)",
        "rows = slice(None)",
        ("tests/test_iso2631.py",),
    ),
    Mutant(
        "absorbed-power-scores-its-run-in",
        "the absorbed power's mean takes in the filter's run-in before the scored rows",
        "src/unsprung/metrics/absorbed_power.py",
        "filtered = apply_weighting(a_ft, fs_hz, ABSORBED_POWER_VERTICAL)[scored or slice(None)]",
        "filtered = apply_weighting(a_ft, fs_hz, ABSORBED_POWER_VERTICAL)",
        ("tests/test_ride_shocks.py",),
    ),
    Mutant(
        "record-forgets-its-scored-rows",
        "metrics --scored reads a trace's scored rows but scores every row",
        "src/unsprung/metrics/records.py",
        "return {c: Record(path, c, t, v, fs, rows_scored) for c, v in values.items()}",
        "return {c: Record(path, c, t, v, fs) for c, v in values.items()}",
        (CLI_METRICS,),
    ),
    Mutant(
        "acceleration-age-a-control-step",
        "the trace says its accelerations are a control step old, not a physics step",
        TRACE,
        "acc_age_s=cfg.timestep,",
        "acc_age_s=cfg.control_dt,",
        (FULL_CAR,),
    ),
    Mutant(
        "control-every-physics-step",
        "the default control step is the 0.5 ms physics step, not 1 ms",
        "src/unsprung/car/config.py",
        "control_every: int = 2  # physics steps a control step",
        "control_every: int = 1  # physics steps a control step",
        (CLI_METRICS,),
    ),
    Mutant(
        "bench-counts-recorded-rows",
        "the bench counts a run's recorded rows (control steps) as its physics steps",
        "src/unsprung/study/bench/limit.py",
        "return rows * SimConfig().control_every",
        "return rows",
        ("tests/test_bench.py::test_the_bench_counts_physics_steps_not_recorded_rows",),
    ),
    Mutant(
        "scaling-counts-recorded-rows",
        "the scaling bench counts its runs' recorded rows (control steps) as physics steps",
        "src/unsprung/study/bench/scaling.py",
        'steps = physics_steps(sum(r["steps"] for r in results))',
        'steps = sum(r["steps"] for r in results)',
        ("tests/test_bench.py::test_the_scaling_bench_counts_physics_steps",),
    ),
    Mutant(
        "plane-clock-on-every-transition",
        "the sweep's plane clock times the step on every task transition, not only as a task"
        " starts and ends executing",
        "src/unsprung/study/bench/sweep.py",
        'if "executing" in (start, finish):',
        "if True:",
        (
            "tests/test_bench.py::test_the_sweep_limit_is_timed_in_the_worker_through_each_batch_and_at_its_ends",
        ),
    ),
    Mutant(
        "plane-clock-samples-at-the-edges",
        "the plane clock's samples through a batch time the edge's steps",
        "src/unsprung/study/bench/sweep.py",
        "mj_steps(self.model, data, self.sample_steps)",
        "mj_steps(self.model, data, self.edge_steps)",
        (
            "tests/test_bench.py::test_the_sweep_limit_is_timed_in_the_worker_through_each_batch_and_at_its_ends",
        ),
    ),
    Mutant(
        "plane-clock-sample-cold",
        "the plane clock's samples through a batch time their steps with no warm-up",
        "src/unsprung/study/bench/sweep.py",
        "        mj_steps(self.model, data, SAMPLE_WARMUP)\n",
        "",
        (
            "tests/test_bench.py::test_the_sweep_limit_is_timed_in_the_worker_through_each_batch_and_at_its_ends",
        ),
    ),
    Mutant(
        "batch-sampler-dropped",
        "a batch never calls its worker's sampler (the sweep's limit timed only at its ends)",
        "src/unsprung/study/sweep/batch.py",
        "report = _sampled(worker_reporter(*progress) if progress else None, worker_sampler())",
        "report = worker_reporter(*progress) if progress else None",
        ("tests/test_bench.py::test_a_batch_calls_its_workers_sampler_at_each_progress_report",),
    ),
    Mutant(
        "plane-clock-times-no-steps",
        "the plane clock times one step, not its steps",
        "src/unsprung/study/bench/sweep.py",
        "return plane_step_us(steps, 1, self.model)",
        "return plane_step_us(1, 1, self.model)",
        (
            "tests/test_bench.py::test_the_sweep_limit_is_timed_in_the_worker_through_each_batch_and_at_its_ends",
        ),
    ),
    Mutant(
        "f-c-rms-not-squared",
        "the RMS control force is the mean force",
        "src/unsprung/car/trace.py",
        "f_rms = np.sqrt(np.mean(tr.f_c[sl] ** 2, axis=0))",
        "f_rms = np.abs(np.mean(tr.f_c[sl], axis=0))",
        ("tests/test_cli_metrics.py",),
    ),
    # --- the record in temporary files, figures collected ----------------------------------
    Mutant(
        "record-private-map",
        "the record's files are mapped private: a release of the written pages discards them",
        "src/unsprung/car/recorder.py",
        "flags=mmap.MAP_SHARED",
        "flags=mmap.MAP_PRIVATE",
        ("tests/test_recorder.py",),
    ),
    Mutant(
        "record-never-released",
        "the record's written pages are never dropped from the process while it runs",
        "src/unsprung/car/recorder.py",
        "if self.rows % RELEASE_ROWS == 0:",
        "if False:",
        ("tests/test_recorder.py",),
    ),
    Mutant(
        "record-x-in-single",
        "the forward position is recorded in single precision like the rest",
        "src/unsprung/car/recorder.py",
        "self.x = self._array((n, n_rows), np.float64)",
        "self.x = self._array((n, n_rows), np.float32)",
        ("tests/test_recorder.py",),
    ),
    Mutant(
        "trace-reads-another-car",
        "a car's trace reads the next car's block of the record",
        "src/unsprung/car/trace.py",
        "qpos, x = rec.qpos[i, :n], rec.x[i, :n]",
        "qpos, x = rec.qpos[(i + 1) % rec.qpos.shape[0], :n], rec.x[i, :n]",
        ("tests/test_determinism.py::test_identical_across_thread_counts_and_batch_compositions",),
    ),
    Mutant(
        "figures-not-collected",
        "drawn figures are left to the automatic cycle collector",
        "src/unsprung/study/report/figures.py",
        "            gc.collect(1)\n            gc.collect(1)\n",
        "            pass\n",
        ("tests/test_report.py",),
    ),
    Mutant(
        "figures-drawn-with-collector-on",
        "the automatic collector runs while a figure is drawn (its objects age past the young"
        " generations the figure code collects)",
        "src/unsprung/study/report/figures.py",
        "        automatic = gc.isenabled()\n        gc.disable()\n",
        "        automatic = gc.isenabled()\n",
        (
            "tests/test_report.py::test_a_drawn_figure_leaves_nothing_behind_for_the_cycle_collector",
        ),
    ),
    # --- one home each: run results, the quantities table, CSV, study differences ----------
    Mutant(
        "diff-relative-to-first",
        "a difference between two studies is taken relative to the first study's value",
        "src/unsprung/study/columns.py",
        "rel = abs(x - y) / max(abs(x), abs(y))",
        "rel = abs(x - y) / abs(x)",
        ("tests/test_tables.py",),
    ),
    Mutant(
        "diff-counts-timings",
        "wall and simulated times count as KPI differences",
        "src/unsprung/study/columns.py",
        "if key in TIMING_KEYS or not isinstance(x, int | float)",
        "if not isinstance(x, int | float)",
        ("tests/test_tables.py",),
    ),
    Mutant(
        "doubt-nan-share",
        "a failed run's NaN lift-off share counts as a doubt",
        "src/unsprung/metrics/doubt.py",
        "if not v > rule.minor_above:  # NaN included",
        "if v <= rule.minor_above:  # NaN included",
        (DOUBT,),
    ),
    Mutant(
        "result-failed-without-time",
        "a failed run's row loses the time it took",
        "src/unsprung/study/columns.py",
        'values["wall_time_s"] = run.wall_time_s',
        "pass",
        ("tests/test_tables.py",),
    ),
    Mutant(
        "quantity-any-suffix",
        "any quantity with a corner suffix takes that quantity's unit (a_peak_fl in m/s²)",
        "src/unsprung/metrics/quantities.py",
        'return q.unit if q is not None and q.per_wheel and corner in CORNER_SUFFIXES else ""',
        'return q.unit if q is not None and corner in CORNER_SUFFIXES else ""',
        ("tests/test_kpi.py",),
    ),
    Mutant(
        "csv-floats-unformatted",
        "CSV floats are written at full repr precision instead of the table's digits",
        "src/unsprung/tables.py",
        "format(v, fmt) if isinstance(v, float) else v",
        "v",
        ("tests/test_tables.py",),
    ),
    Mutant(
        "csv-mapping-as-sequence",
        "a row that is a mapping (a run's result) is written as its keys",
        "src/unsprung/tables.py",
        "if isinstance(row, Mapping) else row",
        "if isinstance(row, dict) else row",
        ("tests/test_tables.py",),
    ),
    # --- rough roads: touchdown, traction control, rim, the seated record --------------------
    Mutant(
        "seat-from-above-only",
        "a tread that lands inside its patch is left there (its load lags the landing a step)",
        KERNELS,
        "if not (gap > 0.0 or gap < -seat_depth):",
        "if not (gap > 0.0):",
        (FULL_CAR,),
    ),
    Mutant(
        "record-before-seating",
        "the patches and treads of a step are set before it, so the state recorded is unseated",
        "src/unsprung/car/plant.py",
        "        self.batch.step(ids, stage=self._step_stage)\n        self._refresh_sensors()\n"
        "        self.update_patches()",
        "        self.update_patches()\n        self.batch.step(ids, stage=self._step_stage)\n"
        "        self._refresh_sensors()",
        (f"{GEROTEK_TRACE}[10.0-gerotek_parallel_corrugations]",),
    ),
    Mutant(
        "slip-loop-sign",
        "the slip loop pushes a spinning wheel faster instead of back to its rolling speed",
        KERNELS,
        "torque = share - k_spin[c] * (omega - rolling)",
        "torque = share + k_spin[c] * (omega - rolling)",
        (FULL_CAR,),
    ),
    Mutant(
        "traction-equal-split",
        "the demand is shared equally, whatever each tyre's load (a wheel in the air too)",
        KERNELS,
        "share = drive_torque[i] * (f_z[c] / total) if total > 0.0 else drive_torque[i] * 0.0",
        "share = drive_torque[i] * 0.25",
        (FULL_CAR,),
    ),
    Mutant(
        "rim-onset-from-static",
        "the rim's bottoming deflection is counted from static, not from the free tyre",
        "src/unsprung/car/vehicle.py",
        'rim.springlength[1] = spec.numeric("rim_deflection_m").data[0] - f_z0 / tyre.stiffness[0]',
        'rim.springlength[1] = spec.numeric("rim_deflection_m").data[0]',
        (TYRE,),
    ),
    Mutant(
        "rim-force-below-onset",
        "the rim's cubic acts before the rim is reached (negative below it)",
        KERNELS,
        "x = max(q - cst[c, 3], 0.0)",
        "x = q - cst[c, 3]",
        (FULL_CAR,),
    ),
    Mutant(
        "airborne-load-not-zeroed",
        "a hanging tread's load is left at its rounding, not zero",
        KERNELS,
        "    if q <= cst[c, 7]:\n        return 0.0\n",
        "",
        (f"{TYRE}::test_a_hanging_tread_carries_exactly_nothing_even_as_recorded",),
    ),
    Mutant(
        "slip-share-any-wheel-mean",
        "slip_share_max averages the wheels instead of taking the worst",
        "src/unsprung/car/trace.py",
        "slip_share_max=float(np.max(np.mean(np.abs(tr.slip[sl]) > SLIP_LIMIT, axis=0))),",
        "slip_share_max=float(np.mean(np.abs(tr.slip[sl]) > SLIP_LIMIT)),",
        (f"{GEROTEK_DRIVER}[10.0-gerotek_potholes]",),
    ),
    Mutant(
        "doubt-liftoff-minor-at-major",
        "a wheel in the air is no doubt at all until it is a major one (minor threshold 5 %)",
        "src/unsprung/metrics/doubt.py",
        'DoubtRule("liftoff_{wheel}", minor_above=0.005,',
        'DoubtRule("liftoff_{wheel}", minor_above=0.05,',
        (DOUBT,),
    ),
    Mutant(
        "doubt-two-stop-hits-major",
        "two stop hits make a major doubt (the threshold one lower)",
        "src/unsprung/metrics/doubt.py",
        'DoubtRule("stop_hits", minor_above=0.0, major_above=2.0,',
        'DoubtRule("stop_hits", minor_above=0.0, major_above=1.0,',
        (DOUBT,),
    ),
    Mutant(
        "doubt-threshold-inclusive",
        "a value at a threshold passes it (no stop hit is already a minor doubt)",
        "src/unsprung/metrics/doubt.py",
        "if not v > rule.minor_above:",
        "if not v >= rule.minor_above:",
        (DOUBT,),
    ),
    Mutant(
        "doubt-ratio-not-inherited",
        "a ratio to passive carries only the law's own doubt, not the passive run's",
        "src/unsprung/metrics/doubt.py",
        "return worst(own, inherited)",
        "return own",
        (DOUBT,),
    ),
    Mutant(
        "doubt-seed-mean-first-seeds",
        "a seed mean keeps its first seed's doubt instead of its own",
        ENSEMBLE_PY,
        'if "doubt" in row:  # the mean\'s own doubt',
        "if False:  # the mean's own doubt",
        (DOUBT,),
    ),
    Mutant(
        "findings-apart-on-minor-doubt",
        "a minor doubt sets a run's findings apart too (as any stop hit did)",
        REPORT_PY,
        'f["doubtful"] = any(doubt_of(r).major for r in runs)',
        'f["doubtful"] = any(doubt_of(r).reasons for r in runs)',
        (REPORT,),
    ),
    Mutant(
        "run-warning-silent",
        "run prints no warning for a doubtful run",
        "src/unsprung/commands/run.py",
        "    if doubt.reasons:  # on stderr",
        "    if False:  # on stderr",
        (CLI_METRICS,),
    ),
    Mutant(
        "takeaway-seeds-lower-by-mean",
        "with seeds a law counts as lower where its mean is, whatever its interval",
        TAKEAWAYS_PY,
        "lower = sum(iv.high < 1.0 for iv in ivs)",
        "lower = sum(iv.mean < 1.0 for iv in ivs)",
        (REPORT,),
    ),
    Mutant(
        "takeaway-percent-of-ratio",
        "a change is printed as the ratio in per cent, not its difference from 1",
        TAKEAWAYS_PY,
        "p = round(100 * (ratio - 1.0))",
        "p = round(100 * ratio)",
        (REPORT,),
    ),
    Mutant(
        "takeaway-thesis-all-as-sound",
        "the takeaway counts the findings of doubtful runs as reproduced on sound ones",
        TAKEAWAYS_PY,
        'agree = sum(f["verdict"] == REPRODUCED for f in sound)',
        'agree = sum(f["verdict"] == REPRODUCED for f in found)',
        (REPORT,),
    ),
    Mutant(
        "progress-batches-uncosted",
        "the share of all the work counts every batch alike, whatever its cost",
        PROGRESS_PY,
        "running = sum(self.costs[k] * s for k, s in self.share.items() if k in self.costs)",
        "running = sum(s for k, s in self.share.items() if k in self.costs)",
        (PROGRESS,),
    ),
    Mutant(
        "progress-finished-steps-dropped",
        "a finished batch that did not say its car-steps counts none",
        PROGRESS_PY,
        "car_steps = last if car_steps is None else car_steps",
        "car_steps = 0 if car_steps is None else car_steps",
        (PROGRESS,),
    ),
    Mutant(
        "progress-workers-silent",
        "a sweep's workers report nothing from inside their batches",
        "src/unsprung/study/sweep/batch.py",
        "_sampled(worker_reporter(*progress) if progress else None, worker_sampler())",
        "_sampled(None, worker_sampler())",
        (f"{SWEEP}::test_two_by_two_sweep_on_a_local_cluster",),
    ),
    Mutant(
        "progress-car-steps-past-the-end",
        "a car's steps are counted on after it has ended",
        "src/unsprung/car/simulate.py",
        "progress(share, int(np.minimum(round(share * n_max), n_control).sum()))",
        "progress(share, int(round(share * n_max) * n_control.size))",
        (f"{SIMULATE}::test_progress_counts_each_cars_steps_until_its_own_end",),
    ),
    Mutant(
        "figure-text-too-small",
        "figure text sized 2 px under the least the report can show legibly",
        "src/unsprung/study/report/style.py",
        "def text_pt(width_in: float, px: float = MIN_TEXT_PX + 0.5) -> float:",
        "def text_pt(width_in: float, px: float = MIN_TEXT_PX - 2.0) -> float:",
        (REPORT,),
    ),
    Mutant(
        "heat-map-fixed-font",
        "the heat map's numbers and labels at a fixed 7 pt, whatever the figure's width",
        FIGURES_PY,
        "    width = 12.0\n    font = text_pt(width)\n    size = (width,",
        "    width = 12.0\n    font = 7.0\n    size = (width,",
        (REPORT,),
    ),
    Mutant(
        "spectra-linear-frequency",
        "the spectra on a linear frequency axis",
        FIGURES_PY,
        "ax.loglog(f[keep], s[key][keep], color=colours[c], lw=0.9)",
        "ax.semilogy(f[keep], s[key][keep], color=colours[c], lw=0.9)",
        (REPORT,),
    ),
    Mutant(
        "anchor-underscores",
        "headings' anchors join words with underscores (GitHub's join with hyphens)",
        "src/unsprung/study/report/html.py",
        'return text.replace(" ", "-")',
        'return text.replace(" ", "_")',
        (REPORT,),
    ),
    Mutant(
        "scored-time-one-step-short",
        "the scored time is one step short of its rows",
        TRACE,
        "sim_time_s=round(n * tr.dt, 9),",
        "sim_time_s=round((n - 1) * tr.dt, 9),",
        (f"{CLI_METRICS}::test_a_run_agrees_with_quantities_computed_here_from_its_inputs",),
    ),
    Mutant(
        "scored-ends-at-front-axle",
        "the scored section ends when the front axle leaves it, not the rear",
        TRACE,
        "end = int(np.searchsorted(rear, road.scored_end_m))",
        "end = int(np.searchsorted(front, road.scored_end_m))",
        (f"{CLI_METRICS}::test_a_run_agrees_with_quantities_computed_here_from_its_inputs",),
    ),
    Mutant(
        "iri-golden-car-k1",
        "the golden car's tyre rate k1 = 635 s⁻² (digits swapped; ASTM E1926 has 653)",
        IRI_PY,
        'GOLDEN_CAR = {"k1": 653.0,',
        'GOLDEN_CAR = {"k1": 635.0,',
        (IRI,),
    ),
    Mutant(
        "iri-unsmoothed",
        "the IRI skips the 0.25 m moving average",
        IRI_PY,
        "def iri(profile: np.ndarray, dx_m: float, smooth: bool = True) -> float:",
        "def iri(profile: np.ndarray, dx_m: float, smooth: bool = False) -> float:",
        (IRI,),
    ),
    Mutant(
        "iri-starts-at-rest",
        "the golden car starts at rest, not moving with the first 11 m's slope",
        IRI_PY,
        "x0 = np.array([y[0], slope * speed_mps, y[0], slope * speed_mps])",
        "x0 = np.array([y[0], 0.0, y[0], 0.0])",
        (IRI,),
    ),
    Mutant(
        "iri-input-rate-dropped",
        "the profile is held constant over a step (its rate between samples dropped)",
        IRI_PY,
        "acc = gamma_y[i] * y[k] + gamma_rate[i] * rate",
        "acc = gamma_y[i] * y[k]",
        (IRI,),
    ),
    Mutant(
        "iso8608-class-one-low",
        "the ISO 8608 class is the one below (a floor where the bound needs a ceiling)",
        IRI_PY,
        "index = max(0, math.ceil(math.log(g0_m3 / 32e-6, 4)))",
        "index = max(0, math.floor(math.log(g0_m3 / 32e-6, 4)))",
        (IRI,),
    ),
    Mutant(
        "wd-transition-at-1hz",
        "Wd's acceleration-velocity transition at 1 Hz (We's) instead of 2 Hz",
        WEIGHTING_PY,
        '"ISO 2631-1 Wd (horizontal, seated)", 0.4, 100.0, 2.0, 2.0, 0.63)',
        '"ISO 2631-1 Wd (horizontal, seated)", 0.4, 100.0, 1.0, 1.0, 0.63)',
        (ISO2631,),
    ),
    Mutant(
        "we-q4",
        "We's transition Q4 0.71 instead of the standard's 0.63",
        WEIGHTING_PY,
        '"ISO 2631-1 We (rotational, seated)", 0.4, 100.0, 1.0, 1.0, 0.63)',
        '"ISO 2631-1 We (rotational, seated)", 0.4, 100.0, 1.0, 1.0, 0.71)',
        (ISO2631,),
    ),
    Mutant(
        "k-pitch-as-roll",
        "pitch's comfort factor 0.63 m/rad (roll's) instead of 0.4",
        ISO2631_PY,
        '"pitch": Axis("pitch", WE, 0.40, None, "rad/s²"),',
        '"pitch": Axis("pitch", WE, 0.63, None, "rad/s²"),',
        (ISO2631,),
    ),
    Mutant(
        "k-health-x-one",
        "the health factor of x is 1 instead of 1.4",
        ISO2631_PY,
        '"x": Axis("x", WD, 1.0, 1.4, "m/s²"),',
        '"x": Axis("x", WD, 1.0, 1.0, "m/s²"),',
        (ISO2631,),
    ),
    Mutant(
        "mtvv-window-4s",
        "the running RMS integrates over 4 s instead of 1 s",
        ISO2631_PY,
        "MTVV_WINDOW_S = 1.0",
        "MTVV_WINDOW_S = 4.0",
        (ISO2631,),
    ),
    Mutant(
        "mtvv-ratio-limit-lax",
        "the MTVV/aw limit of the basic method is 5 instead of 1.5",
        ISO2631_PY,
        "MTVV_RATIO_LIMIT = 1.5",
        "MTVV_RATIO_LIMIT = 5.0",
        (ISO2631,),
    ),
    Mutant(
        "iso-method-every-axis-decides",
        "a negligible axis's bursts decide the method (no share of the dominant axis needed)",
        ISO2631_PY,
        "DECIDING_SHARE = 0.25",
        "DECIDING_SHARE = 0.0",
        (ISO2631,),
    ),
    Mutant(
        "absorbed-power-in-metres",
        "the absorbed power of the acceleration in m/s², not the ft/s² its coefficients are for",
        ABSORBED_PY,
        "FT_PER_M = 1.0 / 0.3048",
        "FT_PER_M = 1.0",
        (SHOCKS,),
    ),
    Mutant(
        "absorbed-power-resonance-damping",
        "the absorbed-power filter's resonance damped by 12 s⁻¹ where Lee & Pradko's is 24",
        ABSORBED_PY,
        "[1.0, 24.0, 750.0]",
        "[1.0, 12.0, 750.0]",
        (SHOCKS,),
    ),
    Mutant(
        "shock-horizontal-zeta",
        "the horizontal spine model damped at ζ = 0.2 (the standard: 0.22)",
        SHOCKS_PY,
        "HORIZONTAL_ZETA = 0.22",
        "HORIZONTAL_ZETA = 0.2",
        (SHOCKS,),
    ),
    Mutant(
        "shock-horizontal-zoh",
        "the horizontal spine model discretised with a zero-order hold (not the standard's)",
        SHOCKS_PY,
        'method="foh"',
        'method="zoh"',
        (SHOCKS,),
    ),
    Mutant(
        "shock-rnn-weight-typo",
        "one of the network's weights mistyped (w_5,1 0.00201 as 0.00210)",
        SHOCKS_PY,
        "(0.00201, 0.00579, 0.00330,",
        "(0.00210, 0.00579, 0.00330,",
        (SHOCKS,),
    ),
    Mutant(
        "shock-rnn-input-not-delayed",
        "the network reads the input at t … t−7, not t−1 … t−8",
        SHOCKS_PY,
        "s += w[4 + k, j] * u[t - 1 - k]",
        "s += w[4 + k, j] * u[t - k]",
        (SHOCKS,),
    ),
    Mutant(
        "shock-rnn-output-bias-dropped",
        "the network's output bias W_8 dropped",
        SHOCKS_PY,
        "        out = w_out[7]\n",
        "        out = 0.0\n",
        (SHOCKS,),
    ),
    Mutant(
        "shock-z-both-signs",
        "the vertical dose counts tensile peaks too (the standard: compressive only)",
        SHOCKS_PY,
        "peaks = response_peaks(vertical_response(a_160), compression_only=True)",
        "peaks = response_peaks(vertical_response(a_160), compression_only=False)",
        (SHOCKS, f"{ISO2631}::test_metrics_scores_a_measured_seat_record_in_several_axes"),
    ),
    Mutant(
        "shock-z-peaks-of-the-seat",
        "the vertical dose from the seat's own peaks, not the spine's response (as a known"
        " implementation does)",
        SHOCKS_PY,
        "peaks = response_peaks(vertical_response(a_160), compression_only=True)",
        "peaks = response_peaks(a_160, compression_only=True)",
        (SHOCKS,),
    ),
    Mutant(
        "shock-x-peaks-of-the-seat",
        "the horizontal doses from the seat's own peaks, not the spine's response",
        SHOCKS_PY,
        "peaks = response_peaks(horizontal_response(a_160), compression_only=False)",
        "peaks = response_peaks(a_160, compression_only=False)",
        (SHOCKS,),
    ),
    Mutant(
        "shock-gravity-accepted",
        "a vertical record with gravity in is scored as if it were a sustained push",
        SHOCKS_PY,
        "GRAVITY_LEFT_IN_MPS2 = 2.0",
        "GRAVITY_LEFT_IN_MPS2 = 20.0",
        (SHOCKS,),
    ),
    Mutant(
        "shock-peaks-first-stretch-lost",
        "the stretch before the first zero crossing gives no peak",
        SHOCKS_PY,
        "starts = np.concatenate(([0], edges))",
        "starts = edges",
        (SHOCKS,),
    ),
    Mutant(
        "shock-mz-is-my",
        "the vertical dose's multiplier m_z = 0.035 (m_y's) where the standard has 0.032",
        SHOCKS_PY,
        '"z": 0.032}',
        '"z": 0.035}',
        (SHOCKS,),
    ),
    Mutant(
        "shock-daily-fourth-root",
        "the daily dose scaled by (t_d/t_m)^¼ (a VDV's root) instead of the dose's ⅙",
        SHOCKS_PY,
        "daily[axis] = dose[axis] * (daily_s / duration) ** (1.0 / 6.0)",
        "daily[axis] = dose[axis] * (daily_s / duration) ** (1.0 / 4.0)",
        (SHOCKS,),
    ),
    Mutant(
        "shock-r-without-static-stress",
        "R without the upper body's static stress c",
        SHOCKS_PY,
        "STATIC_STRESS_MPA = 0.25",
        "STATIC_STRESS_MPA = 0.0",
        (SHOCKS,),
    ),
    Mutant(
        "shock-r-strength-age-i",
        "the vertebrae's strength from the start age alone (b, not b + i)",
        SHOCKS_PY,
        "strength = 6.75 - 0.066 * (start_age + i)",
        "strength = 6.75 - 0.066 * start_age",
        (SHOCKS,),
    ),
    Mutant(
        "seat-shock-gravity-refused",
        "a simulated seat's large mean taken for gravity left in (the run fails)",
        TRACE,
        'shock_dose({a: signals[a] for a in ("x", "y", "z")}, fs, about_rest=True)',
        'shock_dose({a: signals[a] for a in ("x", "y", "z")}, fs, about_rest=False)',
        ("tests/test_faults.py::test_saturated_actuators_are_clipped_and_reported",),
    ),
    Mutant(
        "seat-shock-dose-of-y-for-z",
        "the seats' vertical shock dose reported from the lateral axis",
        TRACE,
        '"shock_dz": shocks.dose["z"],',
        '"shock_dz": shocks.dose["y"],',
        (f"{FULL_CAR}::test_the_seats_accelerometers_are_the_rigid_bodys_kinematics",),
    ),
    Mutant(
        "seat-gravity-left-in",
        "the seats' accelerometers keep their static reading (gravity) in",
        TRACE,
        "    return raw - raw[0]\n",
        "    return raw\n",
        (f"{FULL_CAR}::test_the_seats_accelerometers_are_the_rigid_bodys_kinematics",),
    ),
    Mutant(
        "seat-roll-pitch-swapped",
        "the seat's roll and pitch take each other's angular acceleration",
        TRACE,
        '"roll": angular[:, 0],\n                   "pitch": angular[:, 1]}',
        '"roll": angular[:, 1],\n                   "pitch": angular[:, 0]}',
        (f"{FULL_CAR}::test_the_seats_accelerometers_are_the_rigid_bodys_kinematics",),
    ),
    Mutant(
        "passive-gap-arithmetic-mean",
        "the passive gap's mean is arithmetic, not geometric, over the scenarios' ratios",
        TAKEAWAYS_PY,
        "mean = math.exp(sum(map(math.log, values)) / len(values))",
        "mean = sum(values) / len(values)",
        (REPORT,),
    ),
    Mutant(
        "findings-json-thesis-ratio-inverted",
        "results.json's findings give the thesis's ratio upside down",
        REPORT_PY,
        '"thesis_ratio": f["thesis_ratio"], "ratio": iv.mean,',
        '"thesis_ratio": 1 / f["thesis_ratio"], "ratio": iv.mean,',
        (REPORT,),
    ),
    Mutant(
        "frs-variant-swap-ignored",
        "frs-variant's swap_modes does nothing",
        CONTROLLERS,
        '        if self.params.get("swap_modes"):\n            use_sh = ~use_sh\n',
        "",
        (CONTROL,),
    ),
    Mutant(
        "frs-variant-hold-every-step",
        "frs-variant's sample-and-hold takes a new sample every step",
        CONTROLLERS,
        "if self._since_hold >= 1.0 / rate - 1e-12:",
        "if True:",
        (CONTROL,),
    ),
    Mutant(
        "frs-variant-lowpass-rate",
        "frs-variant's low-pass coefficient uses the cut-off in rad/s as Hz (2π too fast)",
        CONTROLLERS,
        "a = 1.0 - math.exp(-2 * math.pi * cutoff * self.dt_control)",
        "a = 1.0 - math.exp(-4 * math.pi**2 * cutoff * self.dt_control)",
        (CONTROL,),
    ),
    Mutant(
        "variant-a-scale-ignored",
        "a road variant's a_scale leaves the random layer's A as the file has it",
        "src/unsprung/road/variant.py",
        'rough["A_m3"] = rough["A_m3"] * factor(rough["n"]) * self.a_scale',
        'rough["A_m3"] = rough["A_m3"] * factor(rough["n"])',
        (VARIANT,),
    ),
    Mutant(
        "variant-n-offset-sign",
        "a road variant's slope offset is subtracted from n",
        "src/unsprung/road/variant.py",
        'rough["n"] = rough["n"] + self.n_offset',
        'rough["n"] = rough["n"] - self.n_offset',
        (VARIANT,),
    ),
    Mutant(
        "variant-list-entry-first",
        "a list field's entry by index sets the list's first entry",
        "src/unsprung/road/variant.py",
        "t[int(last)] = replace_value(entry, value)",
        "t[0] = replace_value(entry, value)",
        (VARIANT,),
    ),
    Mutant(
        "sweep-road-field-on-every-road",
        "a sweep's road field stays on the rows of roads without it",
        "src/unsprung/study/sweep/spec.py",
        """            if key not in kept:
                out[f"road.{key}"] = None""",
        """            if False:
                out[f"road.{key}"] = None""",
        (SWEEP_ROAD_FIELD,),
    ),
    Mutant(
        "sweep-tilt-not-passed",
        "a sweep run's psd_n_offset does not reach its road variant",
        "src/unsprung/study/sweep/spec.py",
        'float(run["psd_a_scale"]), float(run["psd_n_offset"]),',
        'float(run["psd_a_scale"]), 0.0,',
        (SWEEP_ROAD_FIELD,),
    ),
    Mutant(
        "cam-envelope-scale-ignored",
        "the enveloping length leaves the cam's semi-axis along the road as Schmeitz fitted it",
        "src/unsprung/car/tyre.py",
        "return CAM_LENGTH * radius * envelope_scale, CAM_HEIGHT * radius, CAM_ORDER",
        "return CAM_LENGTH * radius, CAM_HEIGHT * radius, CAM_ORDER",
        (f"{TYRE_ENVELOPE}::test_wheel_centres_ride_the_tandem_over_a_pothole",),
    ),
    Mutant(
        "tandem-envelope-scale-ignored",
        "the enveloping length leaves the plant's tandem base as Schmeitz fitted it",
        "src/unsprung/car/plant.py",
        "CAM_SHIFT * self.cfg.envelope_scale, Q_RA1, Q_RA2, sensors.v_tyre,",
        "CAM_SHIFT, Q_RA1, Q_RA2, sensors.v_tyre,",
        (f"{TYRE_ENVELOPE}::test_wheel_centres_ride_the_tandem_over_a_pothole",),
    ),
    Mutant(
        "calibration-tilt-not-applied",
        "compare --calibration leaves the roads' A as the files have them",
        "src/unsprung/study/compare.py",
        'changes["a_scale"] = float(cal.get("psd_a_scale", 1.0))',
        'changes["a_scale"] = 1.0',
        (f"{ENSEMBLE}::test_a_calibration_changes_roads_and_car_as_its_file_says",),
    ),
    Mutant(
        "calibration-envelope-not-applied",
        "compare --calibration leaves the tyre's enveloping length at Schmeitz's",
        "src/unsprung/study/compare.py",
        'tyre = {k: cal[k] for k in ("tyre", "envelope_scale") if k in cal}',
        'tyre = {k: cal[k] for k in ("tyre",) if k in cal}',
        (f"{ENSEMBLE}::test_a_calibration_changes_roads_and_car_as_its_file_says",),
    ),
    Mutant(
        "joint-fit-unit-log-ignored",
        "a factor's unit coordinate is linear in it, not in its log",
        JOINT_FIT,
        "f = np.log if self.log else np.asarray",
        "f = np.asarray",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "joint-fit-loo-uncorrected",
        "the surrogates' leave-one-out error is the plain residual (no 1 - h correction)",
        JOINT_FIT,
        "resid = (y[ok, k] - basis @ beta) / (1.0 - np.diag(hat))",
        "resid = y[ok, k] - basis @ beta",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "joint-fit-no-quadratic",
        "the surrogates drop their squared terms",
        JOINT_FIT,
        "return np.hstack([np.ones((u.shape[0], 1)), u, u**2])",
        "return np.hstack([np.ones((u.shape[0], 1)), u, 0 * u])",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "joint-fit-effect-slope",
        "an unknown's effect at the fit leaves out the squared term's slope 2 gamma u",
        JOINT_FIT,
        "return self.coef[:, 1 : 1 + d] + 2.0 * self.coef[:, 1 + d :] * u",
        "return self.coef[:, 1 : 1 + d] + self.coef[:, 1 + d :] * u",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "joint-fit-reach-ignored",
        "every unknown reaches every output's surrogate",
        JOINT_FIT,
        "cols = np.flatnonzero(reach[k])",
        "cols = np.arange(d)",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "joint-fit-profile-not-fixed",
        "a profile leaves the unknown it holds free",
        JOINT_FIT,
        "[minimise(surrogates, outputs, {i: float(v)}, seed).e_predicted for v in levels]",
        "[minimise(surrogates, outputs, {}, seed).e_predicted for v in levels]",
        (JOINT_FIT_TESTS,),
    ),
    Mutant(
        "calibration-study-reach-everywhere",
        "the calibration page lets a corrugation spacing reach every road's outputs",
        JOINT_FIT,
        "reach[mine, i] = True",
        "reach[:, i] = True",
        ("tests/test_calibration_study.py",),
    ),
    Mutant(
        "calibration-study-seed-mean-of-logs",
        "the calibration page averages the seeds' logs instead of their ratios",
        JOINT_FIT,
        "return np.log(np.mean(np.exp(self.y_seeds), axis=0))",
        "return np.mean(self.y_seeds, axis=0)",
        ("tests/test_calibration_study.py",),
    ),
    Mutant(
        "liftoff-clock-sampled",
        "the lift-off check reads the clock at its own instant, not the longest since the last",
        "src/unsprung/car/kernels.py",
        "longest[i, c] = max(longest[i, c], airborne[i, c])",
        "longest[i, c] = airborne[i, c]",
        ("tests/test_simulate.py::test_a_flight_between_two_checks_is_still_caught",),
    ),
    Mutant(
        "liftoff-clock-not-reset",
        "a wheel's lift-off clock is not set back to 0 when it carries load again",
        "src/unsprung/car/kernels.py",
        "airborne[i, c] = airborne[i, c] + dt if f_z < threshold[c] else 0.0",
        "airborne[i, c] = airborne[i, c] + dt if f_z < threshold[c] else airborne[i, c]",
        (
            "tests/test_simulate.py::test_a_wheel_skipping_from_crest_to_crest_is_not_a_wheel_in_the_air",
        ),
    ),
    Mutant(
        "calibration-refine-speed-outputs",
        "the refinement's E at a speed reads every output",
        JOINT_FIT,
        'out[f"{speed} km/h"] = error(data.y[:, data.at(speed)])',
        'out[f"{speed} km/h"] = error(data.y)',
        ("tests/test_calibration_refine.py",),
    ),
    Mutant(
        "calibration-refine-failed-sample-chosen",
        "the refinement ranks a sample with a failed run by its remaining outputs",
        JOINT_FIT,
        "key=lambda j: (math.isnan(e[j]), e[j])",
        "key=lambda j: (False, e[j])",
        ("tests/test_calibration_refine.py",),
    ),
    Mutant(
        "calibration-refine-base-dropped",
        "the refined setting leaves out the spec's road changes",
        "src/unsprung/study/calibration.py",
        'if key.startswith("road."):',
        'if key.startswith("road.") and False:',
        ("tests/test_calibration_refine.py",),
    ),
    Mutant(
        "control-step-at-the-physics-rate",
        "a finer physics step runs the control step (laws, record) at the physics rate",
        "src/unsprung/car/config.py",
        "control_every = max(1, round(period / timestep))",
        "control_every = self.control_every",
        ("tests/test_tyre_and_stops.py::test_a_finer_step_keeps_the_control_step_in_time",),
    ),
]


class SetupError(Exception):
    """A problem with the runner's inputs; nothing was run."""


# --- copies -----------------------------------------------------------------------------------


def repo_files() -> list[str]:
    """Tracked files plus untracked ones that are not ignored, relative to the repository."""
    out: set[str] = set()
    for extra in ((), ("--others", "--exclude-standard")):
        proc = subprocess.run(
            ["git", "-C", str(REPO), "ls-files", "-z", *extra],
            capture_output=True,
            check=False,
        )
        if proc.returncode != 0:
            raise SetupError(f"git ls-files failed: {proc.stderr.decode(errors='replace')}")
        out.update(p for p in proc.stdout.decode().split("\0") if p)
    return sorted(out)


def copy_files(src_root: Path, dest_root: Path, files: list[str]) -> None:
    for rel in files:
        src = src_root / rel
        if not src.is_symlink() and not src.is_file():
            continue  # tracked but deleted in the working tree
        dest = dest_root / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest, follow_symlinks=False)


def make_workdir(parent: Path, snapshot: Path, files: list[str]) -> Path:
    """A fresh copy of the snapshot under ``parent``; its root."""
    parent.mkdir(parents=True)
    root = parent / REPO.name
    copy_files(snapshot, root, files)
    return root


def module_of(path: str) -> str:
    parts = Path(path).with_suffix("").parts
    if parts[0] != "src":
        raise SetupError(f"{path}: only files under src/ can be mutated")
    parts = parts[1:]
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


# --- subprocesses -----------------------------------------------------------------------------

_live: set[subprocess.Popen] = set()
_live_lock = threading.Lock()
_print_lock = threading.Lock()
_stopping = threading.Event()


def say(line: str) -> None:
    with _print_lock:
        print(line, flush=True)


def child_env(root: Path, cache_dir: Path, jobs: int, keep: Path) -> dict[str, str]:
    """The environment of a run in the copy ``root``: its ``src/`` first on the path, the
    road cache ``cache_dir``, and numba's kernels cached in the runner's temporary
    directory ``keep`` (beside, not inside, the copies), so a lane's next copy loads what
    the last one compiled (8–10 s a run saved where a car runs): numba checks each entry
    against its source file's size and modification time, which the copies keep and a
    mutant's edit changes. (Python's bytecode is not redirected so: a
    ``PYTHONPYCACHEPREFIX`` moves every installed package's bytecode too, and measured
    2 s slower a run.)
    """
    env = dict(os.environ)
    old = env.get("PYTHONPATH")
    env["PYTHONPATH"] = str(root / "src") + (os.pathsep + old if old else "")
    env["UNSPRUNG_CACHE_DIR"] = str(cache_dir)
    env["NUMBA_CACHE_DIR"] = str(keep / "numba-cache")
    if jobs > 1:
        for var in THREAD_VARS:
            env.setdefault(var, "1")
    return env


def run(cmd: list[str], cwd: Path, env: dict[str, str], timeout: float | None):
    """Run ``cmd`` in its own process group; ``(returncode or None on timeout, output)``."""
    proc = subprocess.Popen(
        cmd,
        cwd=cwd,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        errors="replace",
        start_new_session=True,
    )
    with _live_lock:
        _live.add(proc)
        if _stopping.is_set():
            kill_group(proc)
    try:
        try:
            out, _ = proc.communicate(timeout=timeout)
            return proc.returncode, out
        except subprocess.TimeoutExpired:
            kill_group(proc)
            out, _ = proc.communicate()
            return None, out
    finally:
        with _live_lock:
            _live.discard(proc)


#: What a lane's server imports once before it forks each of its mutants' runs: the
#: third-party stack the tests import, about 2 s of every run's start otherwise (scipy.signal
#: alone 0.9 s). unsprung itself is never imported there: each run imports it from its copy.
PRELOAD = ("numpy", "scipy.signal", "scipy.fft", "scipy.linalg", "scipy.interpolate",
           "scipy.optimize", "scipy.stats", "mujoco", "numba", "matplotlib.pyplot", "pytest",
           "hypothesis", "tqdm", "distributed")  # fmt: skip

#: The lane server: preload, then per request line (JSON: cwd, env, path, code, out) fork a
#: run in a process group of its own (``setsid``), its output to ``out``, and answer its pid,
#: then its exit status.
#: It refuses (first line ``{"threads": n}``) if the preload left threads running: a fork
#: copies only the calling thread, and a lock another thread held would stay locked.
SERVER = r"""
import importlib, json, os, sys, traceback
for name in sys.argv[1].split(","):
    importlib.import_module(name)
threads = len(os.listdir("/proc/self/task"))
ours = sorted(m for m in sys.modules if m == "unsprung" or m.startswith("unsprung."))
print(json.dumps({"threads": threads, "unsprung": ours}), flush=True)
if threads > 1 or ours:
    sys.exit(0)
for line in sys.stdin:
    req = json.loads(line)
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            os.setsid()
            out = os.open(req["out"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(out, 1)
            os.dup2(out, 2)
            os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
            os.chdir(req["cwd"])
            os.environ.clear()
            os.environ.update(req["env"])
            sys.path[:0] = req["path"]
            sys.path_importer_cache.clear()
            importlib.invalidate_caches()
            sys.argv = ["-c"]
            try:
                exec(compile(req["code"], "<mutant>", "exec"), {"__name__": "__main__"})
                code = 0
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
            except BaseException:
                traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    print(json.dumps({"pid": pid}), flush=True)
    _, status = os.waitpid(pid, 0)
    print(json.dumps({"status": os.waitstatus_to_exitcode(status)}), flush=True)
"""


class LaneServer:
    """A lane's :data:`SERVER`: its mutants' runs fork from one process that has imported
    :data:`PRELOAD`, so each run starts with the third-party stack loaded and imports only
    unsprung (from its copy) and the tests. ``ok`` is False if the server refused."""

    def __init__(self, env: dict[str, str]):
        self.proc = subprocess.Popen(
            [sys.executable, "-c", SERVER, ",".join(PRELOAD)], env=env, stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, text=True, start_new_session=True,
        )  # fmt: skip
        with _live_lock:
            _live.add(self.proc)
        self.state = self._read(None) or {}
        self.ok = self.state.get("threads") == 1 and not self.state.get("unsprung")

    def _read(self, timeout: float | None) -> dict | None:
        """The server's next line as JSON; None at its end or past ``timeout``."""
        import json
        import select

        if timeout is not None:
            ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
            if not ready:
                return None
        line = self.proc.stdout.readline()
        return json.loads(line) if line else None

    def run(self, code: str, root: Path, env: dict[str, str], timeout: float | None):
        """Run ``code`` in a fork, cwd ``root``, environment ``env`` (its ``PYTHONPATH``
        first on the path); ``(returncode or None on timeout, output)`` as :func:`run`."""
        import json

        out = root.parent / "run-output.txt"
        path = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
        request = {"cwd": str(root), "env": env, "path": path, "code": code, "out": str(out)}
        self.proc.stdin.write(json.dumps(request) + "\n")
        self.proc.stdin.flush()
        pid = self._read(None)["pid"]
        with _live_lock:
            _forked.add(pid)
        try:
            answer = None if _stopping.is_set() else self._read(timeout)
            if answer is None:
                _kill_pid_group(pid)
                answer, rc = self._read(None), None
            else:
                rc = answer["status"]
        finally:
            with _live_lock:
                _forked.discard(pid)
        return rc, out.read_text(encoding="utf-8", errors="replace")

    def close(self) -> None:
        kill_group(self.proc)
        self.proc.wait()
        with _live_lock:
            _live.discard(self.proc)


_forked: set[int] = set()


def _kill_pid_group(pid: int) -> None:
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def stop_everything() -> None:
    """Kill every process group started and not yet reaped; start no more."""
    with _live_lock:
        _stopping.set()
        for pid in list(_forked):
            _kill_pid_group(pid)
        for proc in list(_live):
            kill_group(proc)


def parallel(fn, items, jobs: int):
    """Yield ``fn(item)`` as each finishes, ``jobs`` at a time; on any exception (Ctrl-C
    included) cancel what has not started and kill what runs."""
    pool = ThreadPoolExecutor(max_workers=jobs)
    try:
        futures = [pool.submit(fn, item) for item in items]
        for fut in as_completed(futures):
            yield fut.result()
    except BaseException:
        stop_everything()
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def pytest_cmd(tests: tuple[str, ...], basetemp: Path) -> list[str]:
    return [sys.executable, *PYTEST, f"--basetemp={basetemp}", *tests]


#: Exit status of a mutant's run whose mutated module is not the one Python imports.
NOT_MUTATED = 97


def mutant_code(m: Mutant, root: Path, basetemp: Path) -> str:
    """pytest on the mutant's tests, in a process that first checks that ``import`` loads
    the mutated file of the copy (exit :data:`NOT_MUTATED` with the file it loads if not);
    a mutant that breaks the import itself is left to the tests to report."""
    expected = str((root / m.path).resolve())
    code = (
        "import importlib, pathlib, sys\n"
        "try:\n"
        f"    loaded = importlib.import_module({module_of(m.path)!r}).__file__\n"
        "except Exception:\n"
        "    loaded = None\n"
        f"if loaded is not None and pathlib.Path(loaded).resolve() != pathlib.Path({expected!r}):\n"
        f"    print('imported from', loaded); sys.exit({NOT_MUTATED})\n"
        "import pytest\n"
        f"sys.exit(pytest.main({[*PYTEST[2:], f'--basetemp={basetemp}', *m.tests]!r}))\n"
    )
    return code


_FAILED = re.compile(r"^(FAILED|ERROR) (.+?)(?: - .*)?$")


def first_failure(output: str, returncode: int) -> str:
    for line in output.splitlines():
        m = _FAILED.match(line.strip())
        if m:
            return m.group(2) if m.group(1) == "FAILED" else f"ERROR {m.group(2)}"
    return f"pytest exit status {returncode}"


def summary(output: str) -> str:
    """pytest's closing counts (``12 passed, 1 skipped``), so skipped tests show."""
    for line in reversed(output.splitlines()):
        if re.search(r"\d+ (passed|failed|skipped|error)", line):
            return re.sub(r"\s+in [\d.]+s.*$", "", line.strip("= "))
    return "no summary"


def tail(text: str, n: int = 30) -> str:
    return "\n".join("    " + line for line in text.rstrip().splitlines()[-n:])


# --- checks -----------------------------------------------------------------------------------


def validate(mutants: list[Mutant], snapshot: Path) -> None:
    problems = []
    seen: set[str] = set()
    edits: dict[tuple[str, str, str], str] = {}
    for m in mutants:
        if m.id in seen:
            problems.append(f"{m.id}: duplicate id")
        seen.add(m.id)
        twin = edits.setdefault((m.path, m.old, m.new), m.id)
        if twin != m.id:
            problems.append(f"{m.id}: the same edit as {twin}")
        path = snapshot / m.path
        if not path.is_file():
            problems.append(f"{m.id}: no file {m.path}")
            continue
        try:
            module_of(m.path)
        except SetupError as exc:
            problems.append(f"{m.id}: {exc}")
        count = path.read_text(encoding="utf-8").count(m.old)
        if count != 1:
            where = "does not occur" if count == 0 else f"occurs {count} times"
            problems.append(f"{m.id}: the old snippet {where} in {m.path}: {m.old!r}")
        if m.old == m.new:
            problems.append(f"{m.id}: old and new are the same")
        if not m.tests:
            problems.append(f"{m.id}: no tests named")
        for t in m.tests:
            if not (snapshot / t.split("::")[0]).is_file():
                problems.append(f"{m.id}: no test file {t.split('::')[0]}")
    if problems:
        raise SetupError("bad mutants:\n  " + "\n  ".join(problems))


def check_imports(root: Path, env: dict[str, str]) -> None:
    """The copy's package is the one imported; report where the data packages resolve."""
    code = (
        "import unsprung, unsprung.models, unsprung.roads\n"
        "from unsprung.resources import models_dir, roads_dir\n"
        "print(unsprung.__file__); print(models_dir()); print(roads_dir())\n"
        "print((models_dir() / 'iwm_car.xml').is_file(), (roads_dir() / 'flat.toml').is_file())"
    )
    code_rc, out = run([sys.executable, "-c", code], root, env, 120)
    lines = out.strip().splitlines()
    if code_rc != 0 or len(lines) < 4:
        raise SetupError(f"cannot import unsprung in the copy:\n{tail(out)}")
    pkg, models, roads, found = lines[-4:]
    src = (root / "src").resolve()
    if not Path(pkg).resolve().is_relative_to(src):
        raise SetupError(
            f"the copy imports unsprung from {pkg}, not from {src}: PYTHONPATH does not win"
            " over the installed package, so mutants would not be tested"
        )
    if found != "True True":
        raise SetupError(f"models/roads do not resolve in the copy ({models}, {roads})")

    def where(p: str) -> str:
        return "the copy" if Path(p).resolve().is_relative_to(root.resolve()) else p

    say(f"baseline imports: unsprung from the copy; models: {where(models)}; roads: {where(roads)}")


# --- baseline and mutants ---------------------------------------------------------------------


@dataclass
class Result:
    mutant: Mutant
    status: str  # killed, timeout, survived, error
    detail: str
    seconds: float


def union(selections: list[tuple[str, ...]]) -> list[str]:
    """Every test file and node id of ``selections`` once (a node id not when its file is
    there whole), in order."""
    items = list(dict.fromkeys(t for sel in selections for t in sel))
    whole = {t for t in items if "::" not in t}
    return [t for t in items if "::" not in t or t.split("::")[0] not in whole]


def _case_ids(report: Path, root: Path) -> tuple[dict[str, float], list[str]]:
    """pytest's JUnit report as ``{node id: seconds}`` and the node ids that failed."""
    seconds, failed = {}, []
    for case in ET.parse(report).iter("testcase"):
        parts = case.get("classname", "").split(".")
        # the module is the longest prefix of the class name that is a file of the copy
        k = next(
            (k for k in range(len(parts), 0, -1) if (root / f"{'/'.join(parts[:k])}.py").is_file()),
            0,
        )
        node = "::".join(["/".join(parts[:k]) + ".py", *parts[k:], case.get("name", "")])
        seconds[node] = seconds.get(node, 0.0) + float(case.get("time") or 0.0)
        if case.find("failure") is not None or case.find("error") is not None:
            failed.append(node)
    return seconds, failed


def baseline(
    selections: list[tuple[str, ...]],
    snapshot: Path,
    files: list[str],
    tmp: Path,
    cache: Path,
    jobs: int,
    timeout: float,
) -> dict[tuple[str, ...], float]:
    """Run the union of the test selections unmutated, once, on ``jobs`` pytest-xdist
    workers; each selection's seconds (the sum of its tests'), or SetupError if a test
    fails. A selection passes if every test in it passes, so one run of them all judges
    every selection, where a run per selection ran the files that several share again
    for each."""
    # in the first lane's place, so that its first mutants load what the baseline compiled
    root = make_workdir(tmp / "lanes" / "0", snapshot, files)
    env = child_env(root, cache, jobs, tmp)
    check_imports(root, env)
    tests = union(selections)
    report = tmp / "baseline.xml"
    workers = ["-n", str(jobs)] if jobs > 1 else ["-n", "0"]
    cmd = [
        sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *workers,
        f"--basetemp={tmp / 'baseline-pytest'}", f"--junitxml={report}", *tests,
    ]  # fmt: skip
    start = time.monotonic()
    rc, out = run(cmd, root, env, timeout)
    seconds = time.monotonic() - start
    if rc is None:
        raise SetupError(f"the baseline timed out after {timeout:g} s:\n{tail(out)}")
    case_seconds, failed = _case_ids(report, root) if report.is_file() else ({}, [])
    if rc != 0 or failed:
        raise SetupError(
            "the unmutated copy does not pass its tests, so no mutant can be judged: "
            + (", ".join(failed) if failed else f"pytest exit {rc}")
            + f"\n{tail(out)}"
        )
    say(
        f"baseline ok      {len(tests)} files and tests, one run  {seconds:.1f} s  ({summary(out)})"
    )

    def cost(sel: tuple[str, ...]) -> float:
        return sum(
            t for node, t in case_seconds.items()
            if any(node == s or node.startswith(s + ("::" if "::" not in s else "[")) for s in sel)
        )  # fmt: skip

    return {sel: cost(sel) for sel in selections}


def run_mutant(
    m: Mutant,
    slot: Path,
    snapshot: Path,
    files: list[str],
    shared_cache: Path,
    jobs: int,
    t: float,
    server: LaneServer | None = None,
) -> Result:
    """Mutant ``m`` in a fresh copy at ``slot`` (a path the runs of one parallel lane
    reuse, so that the caches of :func:`child_env` keyed on it serve the next copy), forked
    from the lane's ``server`` if it has one, else in a process of its own."""
    start = time.monotonic()
    shutil.rmtree(slot, ignore_errors=True)
    try:
        root = make_workdir(slot, snapshot, files)
        target = root / m.path
        text = target.read_text(encoding="utf-8")
        target.write_text(text.replace(m.old, m.new, 1), encoding="utf-8")
        cache = slot / "cache" if m.path.startswith(ROAD_CODE) else shared_cache
        env = child_env(root, cache, jobs, slot.parent.parent)
        code = mutant_code(m, root, slot / "pytest")
        if server is not None:
            rc, out = server.run(code, root, env, t)
        else:
            rc, out = run([sys.executable, "-c", code], root, env, t)
        seconds = time.monotonic() - start
        if rc == NOT_MUTATED:
            where = out.strip().splitlines()[-1]
            return Result(m, "error", f"{module_of(m.path)} {where}", seconds)
        if rc is None:
            return Result(m, "timeout", f"timeout ({t:g} s)", seconds)
        if rc == 0:
            return Result(m, "survived", "", seconds)
        return Result(m, "killed", first_failure(out, rc), seconds)
    finally:
        shutil.rmtree(slot, ignore_errors=True)


def report(r: Result, width: int) -> None:
    name = r.mutant.id.ljust(width)
    if r.status in ("killed", "timeout"):
        say(f"killed   {name}  {r.detail}  {r.seconds:.1f} s")
    elif r.status == "survived":
        say(f"SURVIVED {name}  {r.mutant.description}")
    else:
        say(f"ERROR    {name}  {r.detail}")


# --- main -------------------------------------------------------------------------------------


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description="Mutation testing of unsprung (not part of CI); see the module docstring."
    )
    p.add_argument("--jobs", type=int, default=2, help="mutants run in parallel (default 2)")
    p.add_argument(
        "--timeout", type=float, default=600.0, help="seconds per pytest run (default 600)"
    )
    p.add_argument(
        "--no-preload",
        action="store_true",
        help="run each mutant in a fresh interpreter, not forked from a lane's server",
    )
    p.add_argument("--only", nargs="+", metavar="ID", help="run only these mutants")
    p.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = p.parse_args(argv)
    if args.jobs < 1:
        p.error("--jobs must be at least 1")
    if not args.timeout > 0:
        p.error("--timeout must be positive")
    return args


def select(only: list[str] | None) -> list[Mutant]:
    if not only:
        return list(MUTANTS)
    known = {m.id: m for m in MUTANTS}
    unknown = [i for i in only if i not in known]
    if unknown:
        raise SetupError(f"unknown mutant id(s): {', '.join(unknown)} (see --list)")
    return [known[i] for i in dict.fromkeys(only)]


def start_servers(args: argparse.Namespace, cache: Path, tmp: Path) -> list[LaneServer]:
    """One :class:`LaneServer` per lane, or none (``--no-preload``, or a server refused:
    then every run is a process of its own, as the servers' would be but slower)."""
    if args.no_preload:
        return []
    env = child_env(tmp / "none", cache, args.jobs, tmp)
    env.pop("PYTHONPATH")  # a lane's copy goes first on each run's path, not the server's
    for var in THREAD_VARS:  # BLAS's threads would make the server refuse to fork
        env.setdefault(var, "1")
    if os.environ.get("PYTHONPATH"):
        env["PYTHONPATH"] = os.environ["PYTHONPATH"]
    servers = [LaneServer(env) for _ in range(args.jobs)]
    if all(srv.ok for srv in servers):
        return servers
    say(f"lane servers refused ({servers[0].state}): every run in a process of its own")
    for srv in servers:
        srv.close()
    return []


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="unsprung-mutants-"))
    try:
        mutants = select(args.only)
        files = repo_files()
        snapshot = tmp / "snapshot"
        copy_files(REPO, snapshot, files)
        validate(MUTANTS, snapshot)
        if args.list:
            width = max(len(m.id) for m in mutants)
            for m in mutants:
                say(f"{m.id.ljust(width)}  {m.path}  [{' '.join(m.tests)}]  {m.description}")
            return 0
        selections = list(dict.fromkeys(m.tests for m in mutants))
        say(
            f"{len(mutants)} mutants, {len(selections)} test selections, jobs {args.jobs},"
            f" timeout {args.timeout:g} s; snapshot of {REPO} ({len(files)} files)"
        )
        shared_cache = tmp / "cache"
        start = time.monotonic()
        times = baseline(selections, snapshot, files, tmp, shared_cache, args.jobs, args.timeout)
        say(f"baseline passed in {time.monotonic() - start:.0f} s")
        # longest first, so the parallel runs finish together
        order = sorted(mutants, key=lambda m: -times[m.tests])
        width = max(len(m.id) for m in mutants)
        results: list[Result] = []

        lanes: queue.SimpleQueue[tuple[Path, LaneServer | None]] = queue.SimpleQueue()
        servers = start_servers(args, shared_cache, tmp)
        for k in range(args.jobs):
            lanes.put((tmp / "lanes" / str(k), servers[k] if servers else None))

        def one(m: Mutant) -> Result:
            lane, server = lanes.get()
            try:
                return run_mutant(
                    m, lane, snapshot, files, shared_cache, args.jobs, args.timeout, server
                )
            finally:
                lanes.put((lane, server))

        try:
            for r in parallel(one, order, args.jobs):
                results.append(r)
                report(r, width)
        finally:
            for srv in servers:
                srv.close()
        killed = sum(r.status in ("killed", "timeout") for r in results)
        total = len(results)
        say(f"mutants took {time.monotonic() - start:.0f} s in all (baseline included)")
        say(f"killed {killed} of {total} ({100.0 * killed / total:.1f} %)")
        return 0 if killed == total else 1
    except SetupError as exc:
        print(f"mutants: {exc}", file=sys.stderr, flush=True)
        return 2
    except KeyboardInterrupt:
        stop_everything()
        print("mutants: interrupted", file=sys.stderr, flush=True)
        return 130
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
