"""wsort's files: reading YAML safely into validated types, and writing files atomically.

One module per file kind (the cell, scenarios, lighting, a capture's sidecar; robots live in
:mod:`wsort.robots`), each a frozen pydantic model that refuses unknown keys; the YAML and atomic-write helpers
in :mod:`wsort.config.io`, the validation into one-line errors in :mod:`wsort.config.validate`, the shared
field types (strict numbers, vectors, intervals, matrices) in :mod:`wsort.config.fields`. :class:`Node` (the
typed accessor of :mod:`wsort.config.node`) remains for the files not yet modelled (vision, calibration).
"""

from wsort.config.capture import CaptureSidecar
from wsort.config.cell import Box2D, CameraSpec, Cell, CellFile, CubeSpec, Limits, Pad, load_cell
from wsort.config.io import (
    atomic_write_bytes,
    atomic_write_text,
    dump_yaml,
    load_yaml,
    parse_float_list,
    resolve_output,
    to_plain,
    write_yaml,
)
from wsort.config.lighting import Lighting, LightingFile, lighting_names, load_lighting
from wsort.config.node import Node
from wsort.config.outputs import check_outputs, check_sidecar_target, sidecar_of
from wsort.config.scenario import (
    SCENARIO_MODES,
    CubePlacement,
    Scenario,
    ScenariosFile,
    get_scenario,
    load_scenarios,
)
from wsort.config.validate import FileModel, KeyProblem, load_model

__all__ = [
    "SCENARIO_MODES",
    "Box2D",
    "CameraSpec",
    "CaptureSidecar",
    "Cell",
    "CellFile",
    "CubePlacement",
    "CubeSpec",
    "FileModel",
    "KeyProblem",
    "Lighting",
    "LightingFile",
    "Limits",
    "Node",
    "Pad",
    "Scenario",
    "ScenariosFile",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_outputs",
    "check_sidecar_target",
    "dump_yaml",
    "get_scenario",
    "lighting_names",
    "load_cell",
    "load_lighting",
    "load_model",
    "load_scenarios",
    "load_yaml",
    "parse_float_list",
    "resolve_output",
    "sidecar_of",
    "to_plain",
    "write_yaml",
]
