"""Running the tuner: choose the source and the configuration to start from, listen, stop on Ctrl-C.

The socket is bound here (not by uvicorn) so a busy port is one clear line before anything starts, and
``--port 0`` takes a free port whose URL is printed. Uvicorn serves on it with its access log off; on
Ctrl-C (SIGINT) or SIGTERM it finishes the requests under way, then the camera thread is stopped.
"""

from __future__ import annotations

import ipaddress
import signal
import socket
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wsort.errors import InputError
from wsort.tuner.frames import CameraSource, FrameSource, StillSource

__all__ = ["CaptureSpec", "TunerServer", "open_tuner", "serve_tuner"]

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765
MAX_HEADER_BYTES = 16 * 1024  # request line + headers; more is a 400 from h11
KEEP_ALIVE_S = 5  # idle keep-alive connections are closed after this [s]
START_TIMEOUT_S = 10.0  # TunerServer.start waits this long for the server to listen [s]
EXTRA_HINT = "pip install 'wsort[tuner]'"


@dataclass(frozen=True)
class CaptureSpec:
    """A simulated capture, as ``wsort capture`` takes it (scenario, seed, lighting [preset], cubes,
    radial distortion (k1, k2), Gaussian pixel noise [grey levels])."""

    scenario: str = "ABC"
    seed: int = 0
    lighting: str = "neutral"
    cubes: int | None = None
    distortion: tuple[float, float] = (0.0, 0.0)
    noise: float = 0.0


def _require_extra() -> None:
    missing = []
    for module in ("fastapi", "uvicorn"):
        try:
            __import__(module)
        except ImportError:
            missing.append(module)
    if missing:
        raise InputError(f"--serve: needs {' and '.join(missing)} (the tuner extra): {EXTRA_HINT}")


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a name or an address) is this machine's loopback."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _open_source(image: Path | None, camera: str | None, capture: CaptureSpec | None, cell: Any) -> FrameSource:
    given = [name for name, v in (("IMAGE", image), ("--camera", camera), ("--capture", capture)) if v is not None]
    if len(given) != 1:
        raise InputError(f"--serve: give one image source: IMAGE, --camera N or --capture "
                         f"({'none' if not given else ' and '.join(given)} given)")
    if image is not None:
        from wsort.camera import load_frame

        return StillSource(load_frame(image), str(image))
    if camera is not None:
        return CameraSource(camera)
    assert capture is not None
    from wsort.sim.capture import capture_sim

    frame = capture_sim(cell, capture.scenario, capture.seed, capture.lighting, capture.cubes, capture.distortion,
                        capture.noise)
    return StillSource(frame, f"simulated capture: scenario {capture.scenario}, seed {capture.seed}, "
                              f"{capture.lighting} light")


def _interrupt(signum: int, frame: object) -> None:
    """SIGTERM as Ctrl-C: the same clean stop."""
    raise KeyboardInterrupt


def _bind(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host.strip("[]"), port))
        sock.listen(128)
    except OSError as exc:
        sock.close()
        raise InputError(f"--port {port}: cannot listen on {host}:{port} ({exc.strerror or exc})") from None
    sock.setblocking(False)
    return sock


class TunerServer:
    """A bound, not yet running tuner; :meth:`run` blocks (Ctrl-C stops it), :meth:`start` runs it in a thread."""

    def __init__(self, app: Any, sock: socket.socket, source: FrameSource, out: Path) -> None:
        import uvicorn

        self.source = source
        self.out = out
        self._sock = sock
        host, port = sock.getsockname()[:2]
        self.url = f"http://{'[' + host + ']' if ':' in host else host}:{port}/"
        config = uvicorn.Config(app, log_level="error", access_log=False, lifespan="off",
                                timeout_keep_alive=KEEP_ALIVE_S, h11_max_incomplete_event_size=MAX_HEADER_BYTES,
                                server_header=False)
        self._server = uvicorn.Server(config)
        self._thread: threading.Thread | None = None

    def run(self) -> None:
        """Serve until Ctrl-C / SIGTERM, then stop the source and close the socket."""
        main = threading.current_thread() is threading.main_thread()
        previous = signal.signal(signal.SIGTERM, _interrupt) if main else None
        try:
            self._server.run(sockets=[self._sock])
        except KeyboardInterrupt:  # uvicorn re-raises the signal it handled once it has shut down
            pass
        finally:
            if main:
                signal.signal(signal.SIGTERM, previous)
            self.close()

    def start(self) -> TunerServer:
        """Serve in a background thread (tests, notebooks); returns once it listens."""
        self._thread = threading.Thread(target=self.run, name="wsort-tuner", daemon=True)
        self._thread.start()
        waited = threading.Event()
        for _ in range(int(START_TIMEOUT_S / 0.01)):
            if self._server.started:
                return self
            waited.wait(0.01)
        raise RuntimeError("the tuner did not start")

    def stop(self) -> None:
        """Stop a server started with :meth:`start` and wait for it."""
        self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(START_TIMEOUT_S)

    def close(self) -> None:
        self.source.close()
        self._sock.close()


def open_tuner(*, out: Path, image: Path | None = None, camera: str | None = None, capture: CaptureSpec | None = None,
               host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, roi: tuple[int, int, int, int] | None = None,
               margin_deg: float = 12.0, cell_file: Path | None = None, command: str = "wsort tune-hsv --serve") -> TunerServer:
    """Check everything, open the source, bind the port: a server ready to :meth:`TunerServer.run`.

    The page starts from ``out`` when it exists (its colours, ROI and cube shape), else with no colours;
    its ROI is ``roi``, else ``out``'s, else the recognition area seen through the sidecar's camera pose,
    else the default.

    Raises:
        InputError: The extra is not installed, not exactly one source, an unreadable source, ``out``'s
            folder missing, or the port cannot be bound.
        ConfigError: ``out`` exists but is not a valid vision file.
    """
    _require_extra()
    from wsort.config import load_cell
    from wsort.tuner.app import TunerContext, create_app
    from wsort.vision import canonical_hues, default_vision, load_vision, roi_from_frame

    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"--out: folder {folder} of {out} does not exist")
    cell = load_cell(cell_file)
    existing = load_vision(out) if out.exists() else None
    source = _open_source(image, camera, capture, cell)
    try:
        cfg = existing if existing is not None else default_vision()
        if roi is not None:
            cfg = cfg.with_roi(roi)
        elif existing is None and source.frame.T_camera_to_base is not None:
            cfg = cfg.with_roi(roi_from_frame(source.frame, cell))
        ctx = TunerContext(source, out, cfg, canonical_hues(cell.colors), margin_deg, command)
        sock = _bind(host, port)
        return TunerServer(create_app(ctx, loopback_only=is_loopback(host)), sock, source, out)
    except BaseException:
        source.close()
        raise


def serve_tuner(say: Callable[[str], None], warn: Callable[[str], None], **options: Any) -> None:
    """:func:`open_tuner` with ``options``, print its URL with ``say``, serve until Ctrl-C.

    ``warn`` is told when ``host`` is not loopback: anyone who reaches that interface can then overwrite
    the ``--out`` file.
    """
    server = open_tuner(**options)
    host = options.get("host", DEFAULT_HOST)
    if not is_loopback(host):
        warn(f"--host {host}: the tuner is reachable from other machines on that interface, and anyone who "
             f"reaches it can overwrite {server.out}; prefer SSH port-forwarding to 127.0.0.1")
    say(f"tuner at {server.url} (image: {server.source.description}; saves to {server.out}); Ctrl-C stops it")
    server.run()
    say("tuner stopped")
