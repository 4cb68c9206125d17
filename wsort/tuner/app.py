"""The tuner's web application (FastAPI): the page, and the JSON API it calls.

Endpoints (every body JSON, at most :data:`MAX_BODY_BYTES`):

* ``GET /`` and ``GET /static/{tuner.js,tuner.css}``: the page, from the package (nothing from outside);
* ``GET /api/state``: the source, the ``--out`` file and the configuration to start from;
* ``POST /api/analyze``: masks (a PNG overlay), counts, detections, top faces and why each was rejected,
  and the newest frame when the page does not have it yet;
* ``GET /api/pixel?x=&y=``: one pixel's RGB and HSV;
* ``POST /api/sample``: a colour range started from a pixel;
* ``POST /api/auto``: the automatic tuner, with its warnings;
* ``POST /api/save``: the configuration, validated and written atomically to ``--out`` and nowhere else.

A refused save or tuning is an answer (``{"ok": false, "error": LINE}``, the line the command line prints);
a malformed request is a 4xx. :class:`Guard` wraps the application: it refuses bodies over the limit
(413), headers over :data:`MAX_HEADER_BYTES` (431), POSTs that are not ``application/json`` (415: a cross-site form cannot post here), a foreign
``Origin`` (403) and, when bound to loopback, a ``Host`` that is not a loopback name (421: DNS rebinding).
"""

from __future__ import annotations

import base64
import json
import logging
from collections.abc import Awaitable, Callable, MutableMapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from wsort.errors import ConfigError, WsortError
from wsort.tuner.analysis import analyze, overlay_rgba
from wsort.tuner.frames import FrameSource
from wsort.tuner.models import AnalyzeRequest, AutoRequest, SampleRequest, SaveRequest, config_out
from wsort.tuner.sampling import read_pixel, sample_color
from wsort.vision import VisionConfig, auto_tune, save_vision

__all__ = ["MAX_BODY_BYTES", "Guard", "TunerContext", "create_app"]

log = logging.getLogger(__name__)

MAX_BODY_BYTES = 64 * 1024  # largest request body; a full configuration is about 3 KB
MAX_HEADER_BYTES = 8 * 1024  # largest total of the header lines; a browser sends under 1 KB
PNG_COMPRESSION = 1  # zlib level of the overlay and still frames: fast, and they are mostly flat
JPEG_QUALITY = 85  # live frames, 0-100 (a tenth of the PNG's bytes over an SSH tunnel)
STATIC_FILES = {"tuner.js": "text/javascript; charset=utf-8", "tuner.css": "text/css; charset=utf-8"}
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
# the page loads nothing from outside: the browser itself refuses it
CONTENT_SECURITY_POLICY = ("default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
                           "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'")

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


@dataclass(frozen=True)
class TunerContext:
    """What the application serves.

    Attributes:
        source: The image source.
        out: The one file the page may write (``--out``).
        initial: The configuration the page starts from.
        canonical_hues: Name -> hue [deg] to name new colours.
        margin_deg: Default hue margin of sampling and auto-tuning [deg].
        command: The command line that started the tuner (for the saved file's header).
    """

    source: FrameSource
    out: Path
    initial: VisionConfig
    canonical_hues: dict[str, float]
    margin_deg: float
    command: str


class Guard:
    """ASGI middleware: body size, content type, origin and host checks (see the module docstring).

    Args:
        app: The wrapped application.
        loopback_only: Refuse a ``Host`` header that is not a loopback name (any port: SSH may forward
            another local port to this one).
        max_body: Largest body [bytes].
        max_headers: Largest total of the header lines [bytes].
    """

    def __init__(self, app: ASGIApp, loopback_only: bool, max_body: int = MAX_BODY_BYTES,
                 max_headers: int = MAX_HEADER_BYTES) -> None:
        self.app = app
        self.loopback_only = loopback_only
        self.max_body = max_body
        self.max_headers = max_headers

    @staticmethod
    async def _refuse(send: Send, status: int, message: str) -> None:
        body = json.dumps({"error": message}).encode()
        await send({"type": "http.response.start", "status": status,
                    "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                                (b"connection", b"close")]})
        await send({"type": "http.response.body", "body": body})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        raw_headers = scope.get("headers", [])
        if sum(len(k) + len(v) + 4 for k, v in raw_headers) > self.max_headers:
            await self._refuse(send, 431, f"request headers over {self.max_headers} bytes")
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in raw_headers}
        host = headers.get("host", "")
        hostname = host.rsplit(":", 1)[0] if not host.endswith("]") else host
        if self.loopback_only and hostname not in LOOPBACK_NAMES:
            await self._refuse(send, 421, "Host must be 127.0.0.1 or localhost (the tuner listens on loopback only)")
            return
        origin = headers.get("origin")
        if origin is not None and origin != f"http://{host}":
            await self._refuse(send, 403, "requests from another origin are refused")
            return
        length = headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > self.max_body):
            await self._refuse(send, 413 if length.isdigit() else 400,
                               f"request body over {self.max_body} bytes" if length.isdigit() else "bad Content-Length")
            return
        if scope["method"] == "POST" and headers.get("content-type", "").split(";")[0].strip() != "application/json":
            await self._refuse(send, 415, "POST bodies must be application/json")
            return
        # read the whole body here, bounded (also a chunked one, which announces no length), then replay it
        chunks: list[bytes] = []
        received = 0
        more = True
        while more:
            msg = await receive()
            if msg["type"] != "http.request":  # the client went away
                return
            chunk = msg.get("body", b"")
            received += len(chunk)
            if received > self.max_body:
                await self._refuse(send, 413, f"request body over {self.max_body} bytes")
                return
            chunks.append(chunk)
            more = bool(msg.get("more_body", False))
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": b"".join(chunks), "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


def _png_data_url(rgb_or_rgba: np.ndarray) -> str:
    import cv2

    code = cv2.COLOR_RGBA2BGRA if rgb_or_rgba.shape[2] == 4 else cv2.COLOR_RGB2BGR
    ok, buf = cv2.imencode(".png", cv2.cvtColor(rgb_or_rgba, code), [cv2.IMWRITE_PNG_COMPRESSION, PNG_COMPRESSION])
    if not ok:  # pragma: no cover - OpenCV encodes any uint8 image
        raise RuntimeError("PNG encoding failed")
    return "data:image/png;base64," + base64.b64encode(buf.tobytes()).decode("ascii")


def _jpeg_data_url(rgb: np.ndarray) -> str:
    import cv2

    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
    if not ok:  # pragma: no cover
        raise RuntimeError("JPEG encoding failed")
    return "data:image/jpeg;base64," + base64.b64encode(buf.tobytes()).decode("ascii")


def _static(name: str) -> str:
    return resources.files("wsort.tuner").joinpath("static", name).read_text(encoding="utf-8")


def create_app(ctx: TunerContext, loopback_only: bool = True) -> ASGIApp:
    """The tuner's ASGI application for ``ctx``, wrapped in :class:`Guard`."""
    from fastapi import FastAPI, Query
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import HTMLResponse, JSONResponse, Response
    from starlette.exceptions import HTTPException as StarletteHTTPException
    from starlette.requests import Request

    pages = {name: _static(name) for name in STATIC_FILES}
    index = _static("index.html")
    app = FastAPI(title="wsort tune-hsv", docs_url=None, redoc_url=None, openapi_url=None)
    no_store = {"Cache-Control": "no-store"}

    @app.middleware("http")
    async def _headers(request: Request, call_next: Callable[[Request], Awaitable[Response]]) -> Response:
        response = await call_next(request)
        response.headers["Content-Security-Policy"] = CONTENT_SECURITY_POLICY
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Referrer-Policy"] = "no-referrer"
        return response

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = exc.errors()
        first = errors[0] if errors else {}
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "body") or "request"
        return JSONResponse({"error": f"{where}: {first.get('msg', 'invalid')}"}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return JSONResponse({"error": str(exc.detail)}, status_code=exc.status_code)

    @app.exception_handler(WsortError)
    async def _wsort(request: Request, exc: WsortError) -> JSONResponse:
        return JSONResponse({"error": str(exc)}, status_code=400)

    @app.get("/", response_class=HTMLResponse)
    def page() -> HTMLResponse:
        return HTMLResponse(index, headers=no_store)

    @app.get("/static/{name}")
    def static(name: str) -> Response:
        if name not in pages:
            return JSONResponse({"error": f"no static file {name!r}"}, status_code=404)
        return Response(pages[name], media_type=STATIC_FILES[name], headers=no_store)

    @app.get("/api/state")
    def state() -> JSONResponse:
        snap = ctx.source.latest()
        h, w = snap.image.shape[:2]
        return JSONResponse({"source": ctx.source.description, "live": ctx.source.live, "out": str(ctx.out),
                             "width": w, "height": h, "config": config_out(ctx.initial),
                             "canonical_hues": ctx.canonical_hues, "margin_deg": ctx.margin_deg}, headers=no_store)

    @app.post("/api/analyze")
    def analyze_endpoint(req: AnalyzeRequest) -> JSONResponse:
        cfg = req.config.to_vision()
        snap = ctx.source.latest()
        res = analyze(snap.image, cfg)
        shown = None if req.shown is None else set(req.shown)
        body: dict[str, Any] = {
            "seq": snap.seq,
            "roi": list(res.roi),
            "overlay": _png_data_url(overlay_rgba(snap.image.shape, res.roi, cfg, res.masks, shown)),
            "counts": [{"name": c.name, "pixels": c.pixels, "cubes": c.cubes, "specks": c.specks} for c in res.counts],
            "detections": [{"color": d.color, "u": round(d.u, 2), "v": round(d.v, 2), "area_px": d.area_px,
                            "yaw_deg": round(d.yaw_deg, 2)} for d in res.detections],
            "blobs": [{"color": b.color, "bbox": list(b.bbox), "outline": [list(p) for p in b.outline],
                       "area_px": b.area_px, "cubes": b.cubes, "reason": b.reason} for b in res.blobs],
            "problem": None if res.problem is None else str(ConfigError(ctx.out, *res.problem)),
        }
        if req.have_seq != snap.seq:
            body["frame"] = _jpeg_data_url(snap.image) if ctx.source.live else _png_data_url(snap.image)
        return JSONResponse(body, headers=no_store)

    @app.get("/api/pixel")
    def pixel(x: int = Query(ge=0), y: int = Query(ge=0)) -> JSONResponse:
        p = read_pixel(ctx.source.latest().image, x, y)
        return JSONResponse({"x": p.x, "y": p.y, "rgb": list(p.rgb), "hue_deg": p.hue_deg, "s": p.s, "v": p.v},
                            headers=no_store)

    @app.post("/api/sample")
    def sample(req: SampleRequest) -> JSONResponse:
        cfg = req.config.to_vision()
        res = sample_color(ctx.source.latest().image, cfg, req.x, req.y, ctx.canonical_hues, ctx.margin_deg, req.name)
        r = res.range
        return JSONResponse({"name": res.name, "replaces": res.replaces, "warnings": list(res.warnings),
                             "range": {"hmin_deg": r.hmin_deg, "hmax_deg": r.hmax_deg, "smin": r.smin, "smax": r.smax,
                                       "vmin": r.vmin, "vmax": r.vmax}}, headers=no_store)

    @app.post("/api/auto")
    def auto(req: AutoRequest) -> JSONResponse:
        cfg = req.config.to_vision()
        try:
            tuned, rep = auto_tune(ctx.source.latest().image, cfg.roi, canonical_hues=ctx.canonical_hues,
                                   margin_deg=req.margin_deg, shape=cfg.cube)
        except WsortError as exc:
            return JSONResponse({"ok": False, "error": str(exc)}, headers=no_store)
        rows = [{"name": c.name, "mean_hue_deg": c.mean_hue_deg, "pixels": c.pixels, "margin_deg": c.margin_deg,
                 "nearest": c.nearest} for c in rep.colors]
        return JSONResponse({"ok": True, "config": config_out(tuned), "warnings": list(rep.warnings),
                             "colors": rows, "cube_area_px": rep.cube_area_px}, headers=no_store)

    @app.post("/api/save")
    def save(req: SaveRequest) -> JSONResponse:
        cfg = req.config.to_vision()
        if not cfg.colors:
            return JSONResponse({"ok": False, "error": f"{ctx.out}: colors: no colour defined yet (sample a cube, "
                                                       "or run the automatic tuner)"}, headers=no_store)
        header = (f"tuned in the browser: {ctx.command}\nimage: {ctx.source.description}\n"
                  "hue in degrees (0-360, hmin > hmax wraps through 0), S and V 0-255")
        try:
            path = save_vision(cfg, ctx.out, header=header)
        except WsortError as exc:
            return JSONResponse({"ok": False, "error": str(exc)}, headers=no_store)
        log.info("wrote %s", path)
        return JSONResponse({"ok": True, "path": str(path), "colors": list(cfg.colors)}, headers=no_store)

    return Guard(app, loopback_only)
