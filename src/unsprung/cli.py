"""The ``unsprung`` command line: one sub-command per module in :mod:`unsprung.commands`.

Bad input prints one line ``unsprung: error: …`` and exits with status 2; a simulation that
fails prints a short report and exits with status 1, as does a failure of the machine (a
full disk: one line naming the file); an interrupt exits with status 130.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from unsprung import __version__
from unsprung.errors import InputError, KernelError, SimulationError

#: Sub-command modules, in the order ``unsprung --help`` lists them.
COMMANDS = ("compare", "sweep", "run", "replay", "qc", "roads", "metrics", "bench", "cache")


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are :class:`InputError` (one line, exit 2)."""

    def error(self, message: str):  # noqa: D102 - argparse API
        # "unsprung: error: run: …", not "unsprung: error: unsprung run: …"
        command = self.prog.removeprefix("unsprung").strip()
        raise InputError(f"{command}: {message}" if command else message)


def build_parser() -> Parser:
    """The full parser with every sub-command registered."""
    parser = Parser(
        prog="unsprung",
        description="Ride simulator for in-wheel-motor cars: SH, UNS and mixed suspension control.",
    )
    parser.add_argument("--version", action="version", version=f"unsprung {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"unsprung.commands.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"unsprung: error: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"unsprung: simulation failed: {exc}", file=sys.stderr)
        return 1
    except KernelError as exc:
        print(f"unsprung: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("unsprung: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (| head): nothing to report
        return 0
    except OSError as exc:  # the machine, not the input: a full disk, a vanished directory
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"unsprung: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
