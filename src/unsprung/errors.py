"""Error types shared by the whole package.

``InputError`` is bad input from a user (a file, a field, an argument): the CLI prints its
message on one line and exits with status 2. ``SimulationError`` is physics that went
wrong (NaN, a MuJoCo warning, a wheel off the ground too long): the CLI exits with status 1
and a short report. ``KernelError`` is an installation whose numba cannot compile the
per-step kernels: the CLI says so on one line and exits with status 1.
"""

from __future__ import annotations


class InputError(ValueError):
    """Bad input; the message names the file or argument, the field and the value."""


class SimulationError(RuntimeError):
    """A simulation that diverged or left its valid range.

    Parameters
    ----------
    reason : str
        What went wrong, in words.
    time_s : float, optional
        Simulated time at which it was detected, s.
    sim : int, optional
        Index of the simulation in a batch.
    label : str, optional
        What was simulated, in words (road, speed, controller); named in the message
        instead of the batch index.
    """

    def __init__(
        self,
        reason: str,
        time_s: float | None = None,
        sim: int | None = None,
        label: str | None = None,
    ):
        self.reason = reason
        self.time_s = time_s
        self.sim = sim
        where = []
        if label:
            where.append(label)
        elif sim is not None:
            where.append(f"simulation {sim}")
        if time_s is not None:
            where.append(f"t = {time_s:.3f} s")
        prefix = f"{', '.join(where)}: " if where else ""
        super().__init__(prefix + reason)


class KernelError(RuntimeError):
    """numba could not compile (or load) one of the plant's per-step kernels."""


def kernel_compile_error(exc: Exception) -> KernelError:
    """The one-line error for a kernel numba could not compile (``exc`` its error)."""
    import numba  # only here: numba is not imported at the command line's start

    first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return KernelError(
        f"numba {numba.__version__} could not compile unsprung's per-step kernels"
        f" ({type(exc).__name__}: {first}); reinstall numba, or report it with this line"
    )
