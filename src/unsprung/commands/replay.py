"""``unsprung replay RUN.rrd [--web]``: open a run recording in the rerun viewer.

The viewer is the ``rerun`` CLI bundled with rerun-sdk, started as a child process that
the command waits on (Ctrl-C stops both). Natively it opens a window; with ``--web`` it
serves the web viewer over HTTP and the recording over gRPC, for a machine without a
display, and prints the address to open. The file is checked (exists, starts with the
``.rrd`` magic) before anything starts, so a wrong path is one line and exit 2.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path
from urllib.parse import quote

from unsprung.errors import InputError

#: rerun's default ports: the gRPC server (data) and the web viewer's HTTP server.
GRPC_PORT = 9876
WEB_PORT = 9090
#: Seconds a viewer gets to exit after an interrupt before it is killed.
STOP_TIMEOUT_S = 5.0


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
        help=f"--web: gRPC port of the data (default: {GRPC_PORT})",
    )  # fmt: skip
    p.add_argument(
        "--web-port", type=_port, default=WEB_PORT, metavar="PORT",
        help=f"--web: HTTP port of the viewer (default: {WEB_PORT})",
    )  # fmt: skip
    p.set_defaults(func=run)


def rerun_executable() -> Path:
    """The rerun binary bundled with rerun-sdk, found the way its ``rerun`` script finds it.

    Started directly, not through that Python script, so stopping it on Ctrl-C stops the
    server itself (a killed wrapper would leave the binary serving); and independent of
    which ``rerun`` is first on PATH.
    """
    import rerun_cli

    if "RERUN_CLI_PATH" in os.environ:
        return Path(os.environ["RERUN_CLI_PATH"])
    here = Path(rerun_cli.__file__).parent
    bundle = here / "Rerun.app" / "Contents" / "MacOS" / "Rerun"
    if sys.platform == "darwin" and bundle.exists():
        return bundle
    return here / ("rerun.exe" if sys.platform.startswith("win") else "rerun")


def viewer_command(
    path, *, web: bool = False, bind: str = "127.0.0.1", port: int = GRPC_PORT,
    web_port: int = WEB_PORT,
) -> list[str]:  # fmt: skip
    """The argv that opens ``path`` in the rerun viewer (nothing is started).

    Parameters
    ----------
    path : path-like
        The ``.rrd`` file.
    web : bool
        Serve the web viewer (``rerun --serve-web``) instead of opening a native window.
    bind : str
        With ``web``: the address both servers listen on.
    port, web_port : int
        With ``web``: the gRPC port of the data and the HTTP port of the viewer.
    """
    cmd = [str(rerun_executable())]
    if web:
        cmd += ["--serve-web", "--bind", bind, "--port", str(port), "--web-viewer-port",
                str(web_port)]  # fmt: skip
    return [*cmd, str(Path(path))]


def web_address(bind: str = "127.0.0.1", port: int = GRPC_PORT, web_port: int = WEB_PORT) -> str:
    """The URL that opens the served recording in a browser on this machine."""
    host = "localhost" if bind in ("127.0.0.1", "0.0.0.0", "::", "localhost") else bind
    data = quote(f"rerun+http://{host}:{port}/proxy", safe="")
    return f"http://{host}:{web_port}/?url={data}"


def _no_display() -> bool:
    # only Linux and the BSDs need an X11 or Wayland display; macOS and Windows have theirs
    unix = sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd"))
    return unix and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def wait_for_viewer(cmd: list[str]) -> int:
    """Start ``cmd`` and wait until it exits; on Ctrl-C stop it too, then re-raise.

    A Ctrl-C in a terminal reaches the viewer as well; an interrupt sent to this process
    alone does not, so the viewer is terminated (killed after :data:`STOP_TIMEOUT_S`).
    """
    # the viewer's own INFO logs and its first-run analytics notice stay off the terminal;
    # its warnings and errors still reach it
    env = dict(os.environ, RUST_LOG=os.environ.get("RUST_LOG", "warn"))
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, env=env)
    try:
        return proc.wait()
    except KeyboardInterrupt:
        proc.terminate()
        try:
            proc.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        raise


def run(args: argparse.Namespace) -> int:
    from unsprung.record import check_rrd

    path = check_rrd(args.file)
    cmd = viewer_command(path, web=args.web, bind=args.bind, port=args.port,
                         web_port=args.web_port)  # fmt: skip
    if not args.web and _no_display():
        raise InputError("no display to open the viewer on (DISPLAY and WAYLAND_DISPLAY are "
                         "unset); use --web and open the printed address in a browser")  # fmt: skip
    if not Path(cmd[0]).is_file():
        raise InputError(f"the rerun viewer is not installed at {cmd[0]}; reinstall rerun-sdk")
    if args.web:
        print(f"serving {path} — open {web_address(args.bind, args.port, args.web_port)}")
        tunnel = " ".join(f"-L {p}:localhost:{p}" for p in (args.web_port, args.port))
        print(f"(from another machine: ssh {tunnel} this-host; Ctrl-C stops)", flush=True)
    status = wait_for_viewer(cmd)
    if status not in (0, 130, -2):  # -2: ended by the same SIGINT as us
        hint = "" if args.web else " (no display? try --web)"
        print(f"unsprung: the rerun viewer exited with status {status}{hint}", file=sys.stderr)
        return 1
    return 0
