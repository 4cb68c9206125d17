"""The browser tuner (``wsort tune-hsv --serve``): HSV thresholds tuned live on a local web page.

Needs the ``tuner`` extra (FastAPI, uvicorn): ``pip install 'wsort[tuner]'``. Importing this package does
not import them; :func:`open_tuner` says clearly when they are missing.
"""

from wsort.tuner.server import CaptureSpec, TunerServer, open_tuner, serve_tuner

__all__ = ["CaptureSpec", "TunerServer", "open_tuner", "serve_tuner"]
