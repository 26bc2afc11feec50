"""The one place that wraps meshcat-python 0.3.2's traps.

- **One server per kernel.** ``meshcat.Visualizer()`` spawns a new server each time; here
  :func:`visualizer` starts one server per process and every View shares it.
- **127.0.0.1 only.** meshcat-server 0.3.2 serves its web page on all network interfaces
  (``tornado`` ``listen(port)``), which in a classroom shows each student's scene to the
  whole network. Our server process (``python -m dhlab.viz._meshcat_server``) binds both its
  ZeroMQ socket and its web server to 127.0.0.1.
- **The server dies with its kernel, however the kernel dies.** The child watches a pipe
  from the parent (its stdin) and exits when the pipe closes, which the OS does when the
  parent process ends, even by SIGKILL. On Linux it also asks for ``PR_SET_PDEATHSIG``.
  meshcat's own ``atexit`` cleanup never runs under ``kill -9`` or nbval's kernel shutdown.
- **Never call** ``Visualizer.close()``: it raises ``AttributeError`` in 0.3.2. We stop the
  server ourselves, once, at interpreter exit (:func:`stop_server`).
- **float64 arrays only**: meshcat's ``transformations`` fails on other input under NumPy 2
  ("Unable to avoid copy"); :func:`as_matrix` converts every transform once.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import logging
import os
import subprocess
import sys
import threading
from dataclasses import dataclass

import numpy as np

log = logging.getLogger(__name__)

HOST = "127.0.0.1"
START_TIMEOUT = 20.0  # seconds to wait for the server's first two lines


@dataclass
class Server:
    """A running meshcat server: its process, ZeroMQ URL and web URL."""

    process: subprocess.Popen
    zmq_url: str
    web_url: str
    owner_pid: int  # the process that started it (a fork must start its own)


_server: Server | None = None
_vis = None  # the shared meshcat.Visualizer
_vis_server = None  # the Server it is connected to
_lock = threading.Lock()


def as_matrix(T) -> np.ndarray:
    """T as a C-contiguous float64 array of shape (4, 4), as meshcat 0.3.2 needs under NumPy 2."""
    M = np.ascontiguousarray(T, dtype=np.float64)
    if M.shape != (4, 4):
        raise ValueError(f"a transform must have shape (4, 4); got {M.shape}")
    return M


def start_server() -> Server:
    """Start (once per process) the meshcat server bound to 127.0.0.1 and return it."""
    global _server
    with _lock:
        if _server is not None and _server.owner_pid == os.getpid() and _server.process.poll() is None:
            return _server
        env = dict(os.environ)
        env["PYTHONUNBUFFERED"] = "1"
        proc = subprocess.Popen(
            [sys.executable, "-u", "-m", __name__, "--parent", str(os.getpid())],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
            start_new_session=True,  # a kernel interrupt (SIGINT to the group) leaves it alone
        )
        lines = []
        timer = threading.Timer(START_TIMEOUT, proc.kill)
        timer.start()
        try:
            while len(lines) < 2:
                line = proc.stdout.readline().decode("utf-8", "replace").strip()
                if not line:
                    break
                if line.startswith(("zmq_url=", "web_url=")):
                    lines.append(line)
        finally:
            timer.cancel()
        if len(lines) < 2:
            proc.kill()
            proc.wait()
            raise RuntimeError(
                f"the meshcat server did not start: run `{sys.executable} -m {__name__}` to see its error"
            )
        urls = dict(line.split("=", 1) for line in lines)
        proc.stdout.close()
        _server = Server(proc, urls["zmq_url"], urls["web_url"], os.getpid())
        log.info("meshcat server pid %d: %s", proc.pid, _server.web_url)
        return _server


def stop_server():
    """Stop this process's meshcat server (registered at exit; safe to call twice)."""
    global _server, _vis, _vis_server
    srv, _server, _vis, _vis_server = _server, None, None, None
    if srv is None or srv.owner_pid != os.getpid():
        return
    with contextlib.suppress(Exception):
        srv.process.stdin.close()  # the child's watchdog exits on EOF
    with contextlib.suppress(Exception):
        srv.process.terminate()
        srv.process.wait(timeout=5)
    if srv.process.poll() is None:
        srv.process.kill()
        srv.process.wait()


atexit.register(stop_server)


def visualizer():
    """The meshcat ``Visualizer`` of this process, connected to :func:`start_server`'s server."""
    global _vis, _vis_server
    srv = start_server()
    if _vis is None or _vis_server is not srv:
        import meshcat

        # ViewerWindow prints the URL; a library must not print (start_server logs it)
        with contextlib.redirect_stdout(io.StringIO()):
            _vis = meshcat.Visualizer(zmq_url=srv.zmq_url)
        _vis_server = srv
    return _vis


# --------------------------------------------------------------------------- child side
def _set_pdeathsig():
    """Linux: ask the kernel to send SIGTERM to this process when its parent dies."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes
    import signal

    with contextlib.suppress(Exception):
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # PR_SET_PDEATHSIG = 1


def _watch_parent(parent_pid):
    """Exit as soon as the parent's pipe (our stdin) closes or the parent is gone."""

    def watch():
        with contextlib.suppress(Exception):
            while sys.stdin.buffer.read(1):
                pass
        os._exit(0)

    threading.Thread(target=watch, daemon=True, name="dhlab-parent-watchdog").start()
    if parent_pid and os.getppid() != parent_pid:  # the parent died before we got here
        os._exit(0)


def serve(parent_pid=None):
    """Run a meshcat server on 127.0.0.1 (ZeroMQ and web) until the parent goes away."""
    _set_pdeathsig()
    _watch_parent(parent_pid)
    import tornado.web
    from meshcat.servers import zmqserver

    class LocalApplication(tornado.web.Application):
        def listen(self, port, address=None, **kwargs):  # meshcat passes no address: all interfaces
            return super().listen(port, address=HOST, **kwargs)

    class LocalBridge(zmqserver.ZMQWebSocketBridge):
        def make_app(self):  # meshcat's two routes, served by LocalApplication
            return LocalApplication(
                [
                    (
                        r"/static/(.*)",
                        zmqserver.StaticFileHandlerNoCache,
                        {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                    ),
                    (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
                ]
            )

    bridge = LocalBridge(host=HOST)
    sys.stdout.write(f"zmq_url={bridge.zmq_url}\nweb_url={bridge.web_url}\n")
    sys.stdout.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)  # nobody reads our output any more
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    bridge.run()


def _main(argv=None):
    import argparse

    parser = argparse.ArgumentParser(description="dhlab's meshcat server, bound to 127.0.0.1")
    parser.add_argument("--parent", type=int, default=None, help="exit when this process ends")
    args = parser.parse_args(argv)
    serve(args.parent)


if __name__ == "__main__":
    _main()
