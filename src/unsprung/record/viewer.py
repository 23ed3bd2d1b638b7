"""The rerun viewer for a recording: the bundled binary, its command line, the web address,
and the one-file HTTP server that hands a recording to the web viewer.

With the web viewer the recording is served over plain HTTP (from this process, the one
file, readable from any origin), not through the viewer's gRPC proxy: the web viewer takes
what comes through the proxy for a live stream and follows its newest data, so it opened at
the run's last frame, where a file it fetches opens at the start of the run (rerun has no
setting for where the time cursor starts).
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import quote

from unsprung.errors import InputError

#: Default ports: the recording's HTTP server (rerun's default data port) and the web
#: viewer's HTTP server.
GRPC_PORT = 9876
WEB_PORT = 9090
#: Seconds a viewer gets to exit after an interrupt before it is killed.
STOP_TIMEOUT_S = 5.0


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
        With ``web``: the viewer's own (unused) gRPC port and the HTTP port of the viewer;
        the recording is not on the command line then, the browser fetches it
        (:func:`serve_file`, :func:`web_address`).
    """
    cmd = [str(rerun_executable())]
    if web:
        return [*cmd, "--serve-web", "--bind", bind, "--port", str(port), "--web-viewer-port",
                str(web_port)]  # fmt: skip
    return [*cmd, str(Path(path))]


def _host(bind: str) -> str:
    return "localhost" if bind in ("127.0.0.1", "0.0.0.0", "::", "localhost") else bind


def web_address(
    bind: str = "127.0.0.1", port: int = GRPC_PORT, web_port: int = WEB_PORT,
    name: str = "recording.rrd",
) -> str:  # fmt: skip
    """The URL that opens the recording ``name`` served on ``port`` in a browser here."""
    host = _host(bind)
    data = quote(f"http://{host}:{port}/{quote(name)}", safe="")
    return f"http://{host}:{web_port}/?url={data}"


def require_free_port(bind: str, port: int, option: str) -> None:
    """Refuse a port something already listens on, as one line naming ``option``.

    Raises
    ------
    InputError
        ``--web-port 9090: taken on 127.0.0.1 (Address already in use)``, say, where the
        viewer itself would print its own error and exit.
    """
    with socket.socket() as s:
        try:
            s.bind((bind, port))
        except OSError as exc:
            raise InputError(f"{option} {port}: taken on {bind} ({exc.strerror})") from None


def free_port(bind: str = "127.0.0.1") -> int:
    """A TCP port nobody listens on now (for the viewer's unused gRPC server)."""
    with socket.socket() as s:
        s.bind((bind, 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def serve_file(path: Path, bind: str, port: int) -> Iterator[ThreadingHTTPServer]:
    """Serve the one file ``path`` at ``/<its name>`` on ``bind:port`` while in the block.

    Any origin may read it (the viewer's page is on another port); every other path is 404.
    Raises :class:`InputError` if the port is taken.
    """
    body_path, name = Path(path), "/" + quote(Path(path).name)

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802 - the http.server API
            if self.path.split("?")[0] != name:
                self.send_error(404)
                return
            data = body_path.read_bytes()
            self.send_response(200)
            self.send_header("Content-Type", "application/octet-stream")
            self.send_header("Content-Length", str(len(data)))
            self.send_header("Access-Control-Allow-Origin", "*")
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, *args):  # no request log on the user's terminal
            pass

    try:
        server = ThreadingHTTPServer((bind, port), Handler)
    except OSError as exc:
        raise InputError(
            f"--port {port}: cannot serve the recording there ({exc.strerror})"
        ) from None
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield server
    finally:
        server.shutdown()
        server.server_close()


def no_display() -> bool:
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
    # SIGTERM and SIGHUP (a service manager, a closed terminal) stop the viewer too: else it
    # outlives us, holding its port
    main = threading.current_thread() is threading.main_thread()  # where handlers can be set
    previous = {sig: signal.signal(sig, _stop) for sig in _STOP_SIGNALS} if main else {}
    try:
        return proc.wait()
    except (KeyboardInterrupt, _Stopped):
        proc.terminate()
        try:
            proc.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class _Stopped(SystemExit):
    """SIGTERM or SIGHUP while the viewer runs: exit with 128 + the signal's number."""


def _stop(signum, frame) -> None:
    raise _Stopped(128 + signum)


#: The signals besides SIGINT that stop the viewer with us (those the platform has).
_STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n))
