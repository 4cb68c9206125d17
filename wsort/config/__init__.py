"""wsort's files: reading YAML safely into validated types, and writing files atomically.

One module per file kind (the cell, scenarios, lighting; robots live in :mod:`wsort.robots`), the YAML and
atomic-write helpers in :mod:`wsort.config.io`, the pydantic validation in :mod:`wsort.config.validate`.
"""

from wsort.config.cell import Box2D, CameraSpec, Cell, CubeSpec, Limits, Pad, load_cell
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
from wsort.config.lighting import Lighting, lighting_names, load_lighting
from wsort.config.node import Node
from wsort.config.outputs import check_outputs, check_sidecar_target, sidecar_of
from wsort.config.scenario import SCENARIO_MODES, CubePlacement, Scenario, get_scenario, load_scenarios
from wsort.config.validate import FileModel, load_model

__all__ = [
    "SCENARIO_MODES",
    "Box2D",
    "CameraSpec",
    "Cell",
    "CubePlacement",
    "CubeSpec",
    "FileModel",
    "Lighting",
    "Limits",
    "Node",
    "Pad",
    "Scenario",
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
