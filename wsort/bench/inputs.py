"""The input files of a bench as data: read once where the bench is started, loaded again inside each worker.

A worker may run on another machine, where ``calib/vision.yaml`` or a ``--cell`` file of the submitting machine
does not exist. So the bench reads the cell, vision and calibration files where it starts and sends their
*contents* with the trials (an :class:`InputFile`). A worker writes them to a private temporary folder for the
loaders, loads them and removes the folder at once (milliseconds; nothing stays behind even if the worker is
killed later). Robots, scenarios and lighting are looked up by name in the data shipped with wsort.
"""

from __future__ import annotations

import hashlib
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from wsort.errors import InputError

if TYPE_CHECKING:
    from wsort.calibration import Calibration
    from wsort.config import Cell
    from wsort.vision import VisionConfig


@dataclass(frozen=True)
class InputFile:
    """The contents of one input file.

    Attributes:
        name: The file's path on the submitting machine (for messages; its base name is kept by workers).
        text: Its contents (UTF-8).
    """

    name: str
    text: str

    @property
    def digest(self) -> str:
        """SHA-256 of the contents (hex): what the journal compares on ``--resume``."""
        return hashlib.sha256(self.text.encode("utf-8")).hexdigest()

    @classmethod
    def read(cls, path: str | Path, option: str) -> InputFile:
        """Read ``path``.

        Raises:
            InputError: The file cannot be read as UTF-8 text; names ``option``.
        """
        p = Path(path)
        try:
            return cls(str(p), p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InputError(f"{option}: {p}: file not found") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"{option}: {p}: cannot read ({type(exc).__name__}: {exc})") from None


@dataclass(frozen=True)
class LoadedInputs:
    """The loaded input files of a trial (``None``: not given; the loader's default applies).

    Attributes:
        cell: The cell description.
        vision: HSV thresholds.
        calibration: Pixel -> table calibration.
    """

    cell: Cell | None
    vision: VisionConfig | None
    calibration: Calibration | None


def load_inputs(cell: InputFile | None, vision: InputFile | None, calibration: InputFile | None) -> LoadedInputs:
    """Load the files from their contents (in a worker): each written to a private folder, loaded, removed.

    Raises:
        ConfigError: A file is invalid (the message names the worker's copy, with the original base name).
    """
    from wsort.calibration import load_calibration
    from wsort.config import load_cell
    from wsort.vision import load_vision

    with tempfile.TemporaryDirectory(prefix="wsort-trial-") as tmp:
        def local(f: InputFile, slot: str) -> Path:
            folder = Path(tmp) / slot  # one folder per file: two inputs may share a base name
            folder.mkdir()
            path = folder / (Path(f.name).name or f"{slot}.yaml")
            path.write_text(f.text, encoding="utf-8")
            return path

        return LoadedInputs(cell=load_cell(local(cell, "cell")) if cell is not None else None,
                            vision=load_vision(local(vision, "vision")) if vision is not None else None,
                            calibration=load_calibration(local(calibration, "calibration"))
                            if calibration is not None else None)
