"""``unsprung replay RUN.rrd [--web]``: open a run recording in the rerun viewer.

The viewer is the ``rerun`` CLI bundled with rerun-sdk, started as a child process that
the command waits on (Ctrl-C stops both). Natively it opens a window; with ``--web`` it
serves the web viewer over HTTP, for a machine without a display, and prints the address to
open; the recording is served beside it (:mod:`unsprung.record.viewer`). The file is checked
(exists, starts with the ``.rrd`` magic) before anything starts, so a wrong path is one line
and exit 2.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from unsprung.errors import InputError
from unsprung.record.viewer import GRPC_PORT, WEB_PORT


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"port {port} is outside 1…65535")
    return port


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay",
        help="open a run recording (.rrd) in the rerun viewer",
        description="Open a recording written by unsprung in the rerun viewer, with its stored "
        "layout: the car on the road, acceleration, forces, tyre loads, strokes, STFT estimate, "
        "controller modes and KPIs. --web serves the web viewer instead (no display needed) "
        "and prints the address to open; Ctrl-C stops it.",
    )
    p.add_argument("file", metavar="RUN.rrd", help="recording to open")
    p.add_argument("--web", action="store_true", help="serve the web viewer instead of a window")
    p.add_argument(
        "--bind", default="127.0.0.1", metavar="ADDR",
        help="--web: address to listen on (default: 127.0.0.1; 0.0.0.0: every interface)",
    )  # fmt: skip
    p.add_argument(
        "--port", type=_port, default=GRPC_PORT, metavar="PORT",
        help=f"--web: HTTP port the recording is served on (default: {GRPC_PORT})",
    )  # fmt: skip
    p.add_argument(
        "--web-port", type=_port, default=WEB_PORT, metavar="PORT",
        help=f"--web: HTTP port of the viewer (default: {WEB_PORT})",
    )  # fmt: skip
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from unsprung.record import check_rrd
    from unsprung.record.viewer import (
        free_port,
        no_display,
        require_free_port,
        serve_file,
        viewer_command,
        wait_for_viewer,
        web_address,
    )

    path = check_rrd(args.file)
    if args.web:  # the viewer's own port: taken, it would print its raw error and exit
        require_free_port(args.bind, args.web_port, "--web-port")
    viewer_port = free_port(args.bind) if args.web else args.port
    cmd = viewer_command(path, web=args.web, bind=args.bind, port=viewer_port,
                         web_port=args.web_port)  # fmt: skip
    if not args.web and no_display():
        raise InputError("no display to open the viewer on (DISPLAY and WAYLAND_DISPLAY are "
                         "unset); use --web and open the printed address in a browser")  # fmt: skip
    if not Path(cmd[0]).is_file():
        raise InputError(f"the rerun viewer is not installed at {cmd[0]}; reinstall rerun-sdk")
    with serve_file(path, args.bind, args.port) if args.web else contextlib.nullcontext():
        if args.web:
            url = web_address(args.bind, args.port, args.web_port, path.name)
            print(f"serving {path} — open {url}")
            tunnel = " ".join(f"-L {p}:localhost:{p}" for p in (args.web_port, args.port))
            print(f"(from another machine: ssh {tunnel} this-host; Ctrl-C stops)", flush=True)
        status = wait_for_viewer(cmd)
    if status not in (0, 130, -2):  # -2: ended by the same SIGINT as us
        hint = "" if args.web else " (no display? try --web)"
        print(f"unsprung: the rerun viewer exited with status {status}{hint}", file=sys.stderr)
        return 1
    return 0
