"""A robot program as one YAML file: wsort's metadata, then every message in ``ros2 topic pub``'s layout.

::

    version: 1
    wsort: {robot: wx250s, scenario: ABC, seed: 0, ...}     # what produced it (replay reads it)
    messages:
    - topic: /wx250s/arm_controller/joint_trajectory
      type: trajectory_msgs/msg/JointTrajectory
      t: 0.0                                               # [s] when to publish it, from the run's start
      msg: {header: ..., joint_names: [...], points: [...]} # what `ros2 topic pub TOPIC TYPE "<msg>"` takes

Floats are written with Python's shortest round-trip repr, so reading the file back gives the same numbers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from wsort.config import atomic_write_text, load_yaml
from wsort.errors import ConfigError
from wsort.ros.messages import NS, RosMessage

FILE_VERSION = 1


def program_yaml(messages: Sequence[RosMessage], metadata: Mapping[str, Any], header: str = "") -> str:
    """The YAML text of a program's messages and metadata."""
    doc = {"version": FILE_VERSION, "wsort": dict(metadata),
           "messages": [{"topic": m.topic, "type": m.type, "t": m.t_ns / NS, "msg": dict(m.msg)} for m in messages]}
    head = "".join(f"# {line}\n" for line in header.splitlines()) if header else ""
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    return head + yaml.dump(doc, Dumper=dumper, sort_keys=False, default_flow_style=None, width=200)


def write_program_yaml(path: str | Path, messages: Sequence[RosMessage], metadata: Mapping[str, Any],
                       header: str = "") -> Path:
    """Write the file atomically."""
    return atomic_write_text(path, program_yaml(messages, metadata, header))


def read_program_yaml(path: str | Path) -> tuple[list[RosMessage], dict[str, Any]]:
    """The messages and wsort's metadata of a file written by :func:`write_program_yaml` (or by hand).

    Raises:
        ConfigError: Not such a file; the key at fault is named.
    """
    doc = load_yaml(path)
    if not isinstance(doc, dict):
        raise ConfigError(path, None, "expected a mapping with version, wsort and messages")
    if doc.get("version") != FILE_VERSION:
        raise ConfigError(path, "version", f"expected {FILE_VERSION}, got {doc.get('version')!r}")
    meta = doc.get("wsort") or {}
    if not isinstance(meta, dict):
        raise ConfigError(path, "wsort", "expected a mapping")
    items = doc.get("messages")
    if not isinstance(items, list):
        raise ConfigError(path, "messages", "expected a list of {topic, type, t, msg}")
    out = []
    for i, m in enumerate(items):
        if not isinstance(m, dict):
            raise ConfigError(path, f"messages[{i}]", "expected a mapping {topic, type, t, msg}")
        for key, kind in (("topic", str), ("type", str), ("msg", dict)):
            if not isinstance(m.get(key), kind):
                raise ConfigError(path, f"messages[{i}].{key}", f"expected a {'mapping' if kind is dict else 'string'}")
        t = m.get("t")
        if not isinstance(t, (int, float)) or isinstance(t, bool) or t < 0:
            raise ConfigError(path, f"messages[{i}].t", f"expected a time >= 0 [s], got {t!r}")
        out.append(RosMessage(m["topic"], m["type"], round(float(t) * NS), m["msg"]))
    return out, meta


__all__ = ["FILE_VERSION", "program_yaml", "read_program_yaml", "write_program_yaml"]
