"""``wsort tune-hsv`` and ``wsort detect``."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.table import Table

from wsort.cli.app import app, console, err_console, is_verbose, set_verbose
from wsort.cli.options import (
    CellFile,
    Cubes,
    Distortion,
    Lighting,
    Noise,
    Robot,
    Scenario,
    Seed,
    check_cubes,
    parse_distortion,
)
from wsort.errors import InputError

if TYPE_CHECKING:
    from rich.console import Console

    from wsort.camera import Frame
    from wsort.config import Cell
    from wsort.vision import Rejection, VisionConfig

DEFAULT_VISION = Path("calib/vision.yaml")

Verbose = Annotated[bool, typer.Option("--verbose", "-v", help="Log every stage; list the blobs not taken for cubes and why.")]
Image = Annotated[Path | None, typer.Argument(help="Input image (PNG; a capture's sidecar YAML beside it is used).")]


def _vision_default() -> Path:
    """``calib/vision.yaml`` in the working folder, else the one shipped with the project."""
    from wsort.resources import calib_path

    return calib_path("vision.yaml")


def _parse_roi(text: str) -> tuple[int, int, int, int]:
    parts = [t.strip() for t in text.split(",")]
    try:
        x, y, w, h = (int(t) for t in parts)
    except ValueError:
        raise InputError(f"--roi: expected four integers x,y,w,h [px], got {text!r}") from None
    if w <= 0 or h <= 0:
        raise InputError(f"--roi: the ROI {text!r} is empty (width and height must be > 0)")
    if x < 0 or y < 0:
        raise InputError(f"--roi: x and y must be >= 0, got {text!r}")
    return x, y, w, h


def yaw_mod_90(yaw_deg: float, decimals: int) -> float:
    """A yaw [deg] rounded to ``decimals`` and kept in [0, 90): 89.97 prints as 0.0, never as 90.0."""
    y = round(yaw_deg, decimals) % 90.0
    return 0.0 if y >= 90.0 else y


def _checked_calibration(calib: Path, image: Path | None, cell: Any) -> Any:
    """``--calib``, refused (as sort refuses it) when made for another robot or at another capture pose than the
    image's (its sidecar's ``q``; without one, or for --capture, the cell's capture pose)."""
    import numpy as np

    from wsort.calibration import check_valid_for, load_calibration
    from wsort.camera import load_frame
    from wsort.motion.kinematics import arm_kinematics, capture_configuration

    cal = load_calibration(calib)
    q = None
    if image is not None and image.with_suffix(".yaml").exists():
        q = load_frame(image).q
    if q is None:
        q = capture_configuration(cell, arm_kinematics(cell.robot))
    check_valid_for(cal, np.asarray(q), calib, robot=cell.robot.name)
    return cal


def _hue_range_text(lo: float, hi: float) -> str:
    return f"{lo:.1f}-{hi:.1f}"


@app.command("tune-hsv")
def tune_hsv(
    image: Image = None,
    color: Annotated[str | None, typer.Option("--color", help="Colour to set by hand (with --hmin/--hmax ...).")] = None,
    hmin: Annotated[float | None, typer.Option("--hmin", min=0.0, max=360.0, help="Hue low bound [deg], 0-360 (hmin > hmax wraps through 0).")] = None,
    hmax: Annotated[float | None, typer.Option("--hmax", min=0.0, max=360.0, help="Hue high bound [deg], 0-360 (hmin > hmax wraps through 0).")] = None,
    smin: Annotated[int | None, typer.Option("--smin", min=0, max=255, help="Saturation low bound, 0-255.")] = None,
    smax: Annotated[int | None, typer.Option("--smax", min=0, max=255, help="Saturation high bound, 0-255.")] = None,
    vmin: Annotated[int | None, typer.Option("--vmin", min=0, max=255, help="Value low bound, 0-255.")] = None,
    vmax: Annotated[int | None, typer.Option("--vmax", min=0, max=255, help="Value high bound, 0-255.")] = None,
    roi: Annotated[str | None, typer.Option("--roi", help="Region of interest x,y,w,h [px].")] = None,
    auto: Annotated[bool, typer.Option("--auto", help="Find every colour's thresholds from the image alone.")] = False,
    margin: Annotated[float, typer.Option("--margin", min=0.0, max=60.0, help="--auto: hue margin each side [deg].")] = 12.0,
    preview: Annotated[Path | None, typer.Option("--preview", help="PNG: the image and each colour's mask.")] = None,
    import_ros_file: Annotated[Path | None, typer.Option("--import-ros", help="Convert the course's ROS vision_config.yaml.")] = None,
    hue_scale: Annotated[int | None, typer.Option("--hue-scale", help="Hue scale of --import-ros: 180, 255 or 360 (default: inferred from the values).")] = None,
    no_wrap: Annotated[bool, typer.Option("--no-wrap", help="--import-ros: keep a red range that touches 0 as it is (no wrap through 0).")] = False,
    replace: Annotated[bool, typer.Option("--replace", help="--auto/--import-ros: replace the file's colours instead of merging into them.")] = False,
    calib: Annotated[Path | None, typer.Option("--calib", help="--auto: calibration file, for the cube's size when the image has no sidecar.")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Vision file to write (others' colours are kept).")] = DEFAULT_VISION,
    cell_file: CellFile = None,
    serve: Annotated[bool, typer.Option("--serve", help="Tune in the browser: a local page with live sliders, masks and detections (needs wsort[tuner]).")] = False,
    port: Annotated[int, typer.Option("--port", min=0, max=65535, help="--serve: port to listen on (0: any free one).")] = 8765,
    host: Annotated[str, typer.Option("--host", help="--serve: interface to listen on; anything but loopback prints a warning.")] = "127.0.0.1",
    camera: Annotated[str | None, typer.Option("--camera", help="--serve: live from camera index N, or a video/image file played in a loop.")] = None,
    capture: Annotated[bool, typer.Option("--capture", help="--serve: a fresh capture from the simulated cell (--scenario --seed --lighting ...).")] = False,
    scenario: Scenario = "ABC",
    seed: Seed = 0,
    lighting: Lighting = "neutral",
    cubes: Cubes = None,
    distortion: Distortion = "0,0",
    noise: Noise = 0.0,
    verbose: Verbose = False,
) -> None:
    """Set the HSV thresholds by hand (--color), from the image (--auto), from a ROS file (--import-ros) or in the browser (--serve)."""
    from wsort.vision import default_vision, load_vision, save_vision
    from wsort.vision.thresholds import ColorRange

    if verbose:
        set_verbose()
    if serve or camera is not None or capture:
        from wsort.config import parse_float_list
        from wsort.tuner import CaptureSpec, serve_tuner

        other = [n for n, on in (("--auto", auto), ("--color", color is not None), ("--preview", preview is not None),
                                 ("--import-ros", import_ros_file is not None)) if on]
        if not serve or other:
            raise InputError("--camera and --capture need --serve" if not serve else
                             f"--serve cannot be combined with {', '.join(other)} (the page does all of them)")
        k = parse_float_list(distortion, "--distortion", 2)
        spec = CaptureSpec(scenario, seed, lighting, cubes, (k[0], k[1]), noise) if capture else None
        serve_tuner(lambda m: console.print(m, markup=False, highlight=False, soft_wrap=True),
                    lambda m: err_console.print(f"warning: {m}", style="yellow", markup=False, highlight=False,
                                                soft_wrap=True),
                    out=out, image=image, camera=camera, capture=spec, host=host, port=port,
                    roi=_parse_roi(roi) if roi is not None else None, margin_deg=margin, cell_file=cell_file,
                    command="wsort tune-hsv --serve")
        return

    modes = [name for name, on in (("--auto", auto), ("--import-ros", import_ros_file is not None),
                                   ("--color", color is not None)) if on]
    if len(modes) > 1:
        raise InputError(f"{' and '.join(modes)} cannot be combined; give one of --auto, --import-ros, --color")
    if (auto or preview is not None) and image is None:
        raise InputError(f"{'--auto' if auto else '--preview'} needs an IMAGE")
    if not modes and roi is None and preview is None:
        raise InputError("nothing to do: give --auto, --color NAME, --import-ros FILE, --roi or --preview")
    if color is None and any(v is not None for v in (hmin, hmax, smin, smax, vmin, vmax)):
        raise InputError("--hmin/--hmax/--smin/--smax/--vmin/--vmax need --color NAME")
    if replace and not (auto or import_ros_file is not None):
        raise InputError("--replace goes with --auto or --import-ros")
    if calib is not None and not auto:
        raise InputError("--calib goes with --auto (the cube's size from the calibration)")
    roi_px = _parse_roi(roi) if roi is not None else None
    changed = bool(modes) or roi_px is not None
    from wsort.config import check_outputs, sidecar_of

    if changed and out == DEFAULT_VISION:
        out.parent.mkdir(exist_ok=True)  # as calibrate does for calib/calibration.yaml
    check_outputs({"--out": out if changed else None, "--preview": preview},
                  {"IMAGE": image, "IMAGE (sidecar)": sidecar_of(image) if image is not None else None,
                   "--import-ros": import_ros_file, "--cell": cell_file, "--out (read)": None if changed else out})
    # the file to start from: --out itself, or for the default path without a local calib/ the shipped one
    # (what detect uses), so "known:" and the kept colours are the same as detect's
    start_from = out if out.exists() else (_vision_default() if out == DEFAULT_VISION else None)
    existing = load_vision(start_from) if start_from is not None and start_from.exists() else None
    cfg = existing if existing is not None else default_vision()
    header = ""

    if auto:
        assert image is not None
        tuned, header = _auto(image, roi_px, existing, margin, cell_file, calib)
        cfg = _merge(existing, tuned, replace, out)
    elif import_ros_file is not None:
        from wsort.vision import import_ros

        res = import_ros(import_ros_file, hue_scale, cfg.cube, wrap=not no_wrap)
        imported = res.config if roi_px is None else res.config.with_roi(roi_px)
        header = (f"converted by wsort tune-hsv --import-ros {import_ros_file} (hue scale {res.hue_scale}"
                  f"{', given' if hue_scale is not None else ', inferred'})")
        for note in res.ignored:
            console.print(f"[yellow]left out[/] {note}")
        for note in res.defaulted:
            console.print(f"[yellow]default[/] {note}")
        for note in res.notes:
            if note.startswith("warning: "):
                err_console.print(f"[yellow]warning:[/] {note[len('warning: '):]}")
            else:
                console.print(f"[cyan]note[/] {note}")
        _print_ranges(imported, f"imported from {import_ros_file} (hue scale {res.hue_scale})")
        cfg = _merge(existing, imported, replace, out)
    else:
        if roi_px is not None:
            cfg = cfg.with_roi(roi_px)
        if color is not None:
            old = cfg.colors.get(color)
            if old is None and (hmin is None or hmax is None):
                raise InputError(f"--color {color}: a new colour needs both --hmin and --hmax "
                                 f"(known: {', '.join(cfg.colors) or 'none'})")
            base = old if old is not None else ColorRange(0.0, 0.0)
            changes: dict[str, Any] = {k: v for k, v in (("hmin_deg", hmin), ("hmax_deg", hmax), ("smin", smin),
                                                          ("smax", smax), ("vmin", vmin), ("vmax", vmax)) if v is not None}
            rng = dataclasses.replace(base, **changes)
            if rng.smin > rng.smax or rng.vmin > rng.vmax:
                raise InputError(f"--color {color}: need smin <= smax and vmin <= vmax, got S {rng.smin}-{rng.smax}, "
                                 f"V {rng.vmin}-{rng.vmax}")
            cfg = cfg.with_color(color, rng)
        if cfg.colors:
            _print_ranges(cfg, str(out))
    if changed:
        if not cfg.colors:
            raise InputError("no colour defined yet: add one with --color NAME --hmin H --hmax H, or use --auto")
        save_vision(cfg, out, header=header)
        console.print(f"wrote [bold]{out}[/]")
    if preview is not None:
        from wsort.camera import read_image
        from wsort.vision import write_preview

        assert image is not None
        if not cfg.colors:
            raise InputError(f"--preview: {out} has no colours to show")
        write_preview(preview, read_image(image), cfg)
        console.print(f"wrote [bold]{preview}[/]")


def _merge(existing: VisionConfig | None, new: VisionConfig, replace: bool, out: Path) -> VisionConfig:
    """The new colours merged into the existing file's (or replacing them), said on the terminal."""
    from wsort.vision.merge import merge_vision

    m = merge_vision(existing, new, replace)
    if existing is not None:
        if replace:
            console.print(f"--replace: the colours of {out} ({', '.join(existing.colors)}) are replaced")
        else:
            parts = [f"{label} {', '.join(names)}" for label, names in
                     (("updated", m.updated), ("added", m.added), ("kept", m.kept)) if names]
            console.print(f"merged into {out}: {'; '.join(parts)} (--replace to drop the others)")
    for d in m.dropped:
        err_console.print(f"[yellow]warning:[/] left out {d}")
    return m.config


def _cube_area(frame: Frame, cell: Cell, calib: Path | None, roi: tuple[int, int, int, int] | None
               ) -> tuple[float | None, str]:
    """Expected top-face area [px] from the geometry: the sidecar's camera pose, else --calib; else None."""
    from wsort.vision.geometry import cube_area_from_map, cube_area_from_pose

    if frame.T_camera_to_base is not None:
        return cube_area_from_pose(frame.camera, frame.T_camera_to_base, cell), "camera pose and intrinsics (sidecar)"
    if calib is not None:
        from wsort.calibration import load_calibration

        cal = load_calibration(calib)
        x, y, w, h = roi if roi is not None else (0, 0, frame.camera.width, frame.camera.height)
        return cube_area_from_map(cal.pixel_to_table, (x + w / 2, y + h / 2), cell.cube.edge), f"calibration {calib}"
    return None, "no geometry: mode of the square blobs"


def _auto(image: Path, roi_px: tuple[int, int, int, int] | None, existing: VisionConfig | None, margin: float,
          cell_file: Path | None, calib: Path | None = None) -> tuple[VisionConfig, str]:
    """Auto-tune: ROI from --roi, else the sidecar's camera pose, else the existing file's, else the default."""
    from wsort.camera import load_frame
    from wsort.config import load_cell
    from wsort.vision import auto_tune, canonical_hues, roi_from_frame

    frame = load_frame(image)
    cell = load_cell(cell_file)
    if roi_px is not None:
        roi_used, roi_from = roi_px, "--roi"
    elif frame.T_camera_to_base is not None:
        roi_used, roi_from = roi_from_frame(frame, cell), f"the camera pose in {image.with_suffix('.yaml')}"
    elif existing is not None:
        roi_used, roi_from = existing.roi, "the existing vision file"
    else:
        roi_used, roi_from = None, "the default"
    shape = existing.cube if existing is not None else None
    area, area_from = _cube_area(frame, cell, calib, roi_used)
    cfg, rep = auto_tune(frame.image, roi_used, canonical_hues=canonical_hues(cell.colors), margin_deg=margin,
                         shape=shape, cube_area_px=area, expected=list(cell.colors))
    t = Table(title=f"auto-tuned from {image}: ROI {cfg.roi} ({roi_from})")
    for col in ("colour", "hue \\[deg]", "cubes' hue", "cubes", "S", "V", "pixels", "margin \\[deg]"):
        t.add_column(col, justify="right")
    for c in rep.colors:
        r = c.range
        margin_text = "-" if c.margin_deg is None else f"{c.margin_deg:.1f} to {c.nearest}"
        t.add_row(c.name, _hue_range_text(r.hmin_deg, r.hmax_deg), f"{c.mean_hue_deg:.1f}", str(c.cubes), f"{r.smin}-{r.smax}",
                  f"{r.vmin}-{r.vmax}", str(c.pixels), margin_text)
    console.print(t)
    console.print(f"background: chroma {rep.background_chroma:.0f} at hue {rep.background_hue_deg:.0f} deg, "
                  f"S median {rep.background_s:.0f}, V median {rep.background_v:.0f}; candidates > "
                  f"{rep.saturation_cut:.0f} from it; cube top face {rep.cube_area_px:.0f} px "
                  f"({area_from if area is not None else rep.area_source})")
    for w in rep.warnings:
        err_console.print(f"[yellow]warning:[/] {w}")
    made = (f"image: {frame.source} capture, scenario {frame.scenario}, seed {frame.seed}, {frame.lighting} light "
            f"(wsort capture --scenario {frame.scenario} --seed {frame.seed} --lighting {frame.lighting})\n"
            if frame.scenario is not None else f"image: {frame.source}\n")
    header = (f"produced by: wsort tune-hsv {image} --auto --margin {margin:g}\n{made}"
              f"ROI from {roi_from}; hue in degrees (0-360, hmin > hmax wraps through 0), S and V 0-255")
    return cfg, header


def _print_rejected(rejected: tuple[Rejection, ...], say: Console) -> None:
    """The blobs detection turned down, and why (for -v)."""
    if not rejected:
        say.print("no blob was turned down")
        return
    t = Table(title=f"{len(rejected)} blob(s) not taken for cubes")
    for col in ("colour", "u \\[px]", "v \\[px]", "area \\[px]", "why"):
        t.add_column(col, justify="left" if col == "why" else "right")
    for r in rejected:
        t.add_row(r.color, f"{r.u:.1f}", f"{r.v:.1f}", f"{r.area_px:.0f}", r.reason)
    say.print(t)


def _print_ranges(cfg: VisionConfig, title: str) -> None:
    t = Table(title=f"{title}: ROI {cfg.roi}")
    for col in ("colour", "hue \\[deg]", "S", "V"):
        t.add_column(col, justify="right")
    for name, r in cfg.colors.items():
        t.add_row(name, _hue_range_text(r.hmin_deg, r.hmax_deg), f"{r.smin}-{r.smax}", f"{r.vmin}-{r.vmax}")
    console.print(t)


@app.command()
def detect(
    image: Image = None,
    vision: Annotated[Path | None, typer.Option("--vision", help="Vision file (default: calib/vision.yaml).")] = None,
    calib: Annotated[Path | None, typer.Option("--calib", help="Calibration file: adds table positions [m].")] = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Detections YAML to write.")] = Path("detections.yaml"),
    annotate: Annotated[Path | None, typer.Option("--annotate", help="PNG with each detection drawn.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the detections as JSON (for scripts).")] = False,
    capture: Annotated[bool, typer.Option("--capture", help="Take a fresh capture from the simulated cell.")] = False,
    scenario: Scenario = "ABC",
    seed: Seed = 0,
    lighting: Lighting = "neutral",
    cubes: Cubes = None,
    distortion: Distortion = "0,0",
    noise: Noise = 0.0,
    cell_file: CellFile = None,
    robot: Robot = None,
    verbose: Verbose = False,
) -> None:
    """Find every cube of every colour in vision.yaml: colour, top-face centre, area, yaw (and table x, y)."""
    from wsort.camera import read_image
    from wsort.config import check_outputs, load_cell, sidecar_of
    from wsort.vision import detect_all, load_vision, save_detections, write_annotated

    if verbose:
        set_verbose()
    if capture == (image is not None):
        raise InputError("give an IMAGE or --capture (one of them)")
    vision_path = vision if vision is not None else _vision_default()
    check_outputs({"--out": out, "--annotate": annotate},
                  {"IMAGE": image, "IMAGE (sidecar)": sidecar_of(image) if image is not None else None,
                   "--vision": vision_path, "--calib": calib, "--cell": cell_file})
    cfg = load_vision(vision_path)
    cell = load_cell(cell_file, robot) if capture or calib is not None else None
    if capture:
        assert cell is not None
        k = parse_distortion(distortion)
        check_cubes(cell, scenario, cubes)
    to_table = None
    if calib is not None:
        assert cell is not None
        to_table = _checked_calibration(calib, image, cell).pixel_to_table
    if capture:
        from wsort.sim.capture import capture_sim

        assert cell is not None
        frame = capture_sim(cell, scenario, seed, lighting, cubes, k, noise)
        rgb, source = frame.image, f"capture: scenario {scenario}, seed {seed}, {lighting} light"
    else:
        assert image is not None
        rgb, source = read_image(image), str(image)
    report = detect_all(rgb, cfg, to_table)
    dets = list(report.detections)
    if calib is not None:
        from wsort.calibration import load_calibration
        from wsort.sort.objects import camera_pose_of
        from wsort.vision.sizes import measure

        assert cell is not None
        pose = camera_pose_of(load_calibration(calib), cell)
        if pose is not None:
            dets = measure(dets, pose, cell.kinds)
    say = err_console if as_json else console
    if is_verbose():
        _print_rejected(report.rejected, say)
    if out is not None:
        save_detections(out, dets, image=source, vision=str(vision_path),
                        calibration=None if calib is None else str(calib), roi=cfg.roi)
        say.print(f"wrote [bold]{out}[/]")
    if annotate is not None:
        write_annotated(annotate, rgb, dets, cfg)
        say.print(f"wrote [bold]{annotate}[/]")
    if as_json:
        from wsort.vision.detections_io import detections_to_dict

        doc = detections_to_dict(dets, image=source, vision=str(vision_path),
                                 calibration=None if calib is None else str(calib), roi=cfg.roi)
        typer.echo(json.dumps(doc))
        return
    t = Table(title=f"{len(dets)} object(s) in {source}")
    for col in ("#", "colour", "shape", "u \\[px]", "v \\[px]", "area \\[px]", "size \\[px]", "yaw \\[deg]", "x \\[m]",
                "y \\[m]", "size \\[m]", "top \\[m]"):
        t.add_column(col, justify="right")
    for i, d in enumerate(dets, start=1):
        xy = ("-", "-") if d.table_xy is None else (f"{d.table_xy[0]:.4f}", f"{d.table_xy[1]:.4f}")
        t.add_row(str(i), d.color, d.shape, f"{d.u:.2f}", f"{d.v:.2f}", f"{d.area_px:.0f}", f"{d.size_px:.1f}",
                  f"{yaw_mod_90(d.yaw_deg, 1):.1f}", *xy, "-" if d.size_m is None else f"{d.size_m:.4f}",
                  "-" if d.height_m is None else f"{d.height_m:.4f}")
    console.print(t)
