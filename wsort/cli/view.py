"""``wsort view``: open a Rerun recording of a run (``--rerun FILE.rrd``) in the Rerun viewer."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from wsort.cli.app import app, console


def viewer_executable() -> str | None:
    """The ``rerun`` viewer installed with rerun-sdk (beside this Python, else on PATH), or ``None``."""
    beside = Path(sys.executable).parent / ("rerun.exe" if os.name == "nt" else "rerun")
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    return shutil.which("rerun")


def has_display() -> bool:
    """Whether a native window can open here (macOS and Windows always; elsewhere X11 or Wayland)."""
    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


@app.command()
def view(
    recording: Annotated[Path, typer.Argument(help="A recording written by --rerun (.rrd).")],
    summary: Annotated[bool, typer.Option("--summary", help="Print what the recording holds (entities, rows, time range) instead of opening it.")] = False,
    web: Annotated[bool, typer.Option("--web", help="Serve the web viewer (open the printed address in a browser) instead of a native window.")] = False,
) -> None:
    """Open a run's Rerun recording: the arm, cubes (true and believed), camera images, paths, joints, events."""
    from wsort.errors import InputError
    from wsort.sim.recording import INSTALL_HINT

    if recording.suffix.lower() != ".rrd":
        raise InputError(f"{recording}: expected a .rrd recording (written by wsort sort --rerun FILE.rrd)")
    if not recording.is_file():
        raise InputError(f"{recording}: recording not found")
    if summary:
        from wsort.sim.rrd_summary import summarize

        t = Table(title=str(recording))
        for col in ("entity", "rows", "static", "from \\[s]", "to \\[s]"):
            t.add_column(col, justify="left" if col == "entity" else "right")
        for ent, s in sorted(summarize(recording).items()):
            span = ("-", "-") if s.t_min is None or s.t_max is None else (f"{s.t_min:.3f}", f"{s.t_max:.3f}")
            t.add_row(ent, str(s.rows), str(s.static), *span)
        console.print(t)
        return
    exe = viewer_executable()
    if exe is None:
        raise InputError(f"wsort view: the Rerun viewer is not installed: {INSTALL_HINT}; "
                         f"or see what {recording} holds with --summary")
    if web:
        console.print(f"serving {recording} in the Rerun web viewer (Ctrl-C stops)")
        subprocess.run([exe, "--web-viewer", str(recording)], check=False)
        return
    if not has_display():
        raise InputError(f"wsort view: no display here (DISPLAY is not set): use --web, copy {recording} to a "
                         f"machine with a display and run `rerun {recording.name}` there, or use --summary")
    proc = subprocess.Popen([exe, str(recording)], start_new_session=True)
    console.print(f"opened {recording} in the Rerun viewer (pid {proc.pid})")
