"""The suite's order: its longest tests first, so that pytest-xdist's workers end together.

pytest-xdist hands tests to its workers in collection order (alphabetical by module) as
they finish, so a long test collected last runs alone on one worker while the others are
idle: the sweep engine's tests (30 s, 21 s, 15 s) come near the end of the alphabet. Sent
first, longest first, the long tests spread over the workers and the short ones fill the
gaps (longest-processing-time-first scheduling). Which tests are long is measured with
``python -m pytest -q -n auto --durations=40``; an entry missing here only costs balance,
and the order changes no test's outcome (each test builds what it needs).
"""

from __future__ import annotations

#: Node-id prefixes of the longest tests and modules, longest first (seconds each on the
#: 2-core machine, MuJoCo 4.2.0, 2026-12-21). A module's grouped tests (``xdist_group``:
#: test_simulate, test_full_car_signals) share one worker whatever their place.
LONGEST_FIRST = (
    "tests/test_simulate.py",  # its Gerotek runs' fixture: 62 s
    "tests/test_bench.py::test_quick_benchmark_has_every_figure",  # 52 s
    "tests/test_sweep.py::test_a_sweep_on_a_dask_scheduler_is_bit_identical",  # 31 s
    "tests/test_determinism.py::test_identical_across_thread_counts",  # 25 s
    "tests/test_bench.py::test_worker_processes_give_the_in_process_kpis",  # 25 s
    "tests/test_h2.py::test_h2_on_the_rig_matches_its_closed_loop",  # 22 s
    "tests/test_sweep.py::test_resume_after_an_interrupt",  # 21 s
    "tests/test_quarter_study.py::test_rig_reproduces_the_thesis_orderings",  # 20 s
    "tests/test_full_car_signals.py",  # its fixture: 20 s
    "tests/test_sweep.py::test_a_worker_killed_mid_sweep",  # 14 s
    "tests/test_compare.py::test_a_failed_run_is_reported",  # 12 s
    "tests/test_faults.py::test_an_interrupt_leaves_whole_outputs",  # 12 s
    "tests/test_compare.py",  # its fixture: 10 s
    "tests/test_sweep.py::test_an_unreachable_scheduler",  # 10 s
)


def _rank(nodeid: str) -> int:
    for i, prefix in enumerate(LONGEST_FIRST):
        if nodeid.startswith(prefix):
            return i
    return len(LONGEST_FIRST)


def pytest_collection_modifyitems(session, config, items) -> None:
    # only in pytest-xdist's workers (each collects, and the controller hands out their
    # order): a plain run keeps the order it was given, so that ``-x`` over a few tests
    # (the mutation runner's selections, cheapest first) stops before the long ones
    if not hasattr(config, "workerinput"):
        return
    # a stable sort: within a rank (and among the rest) the collection order stays
    items.sort(key=lambda item: _rank(item.nodeid))
