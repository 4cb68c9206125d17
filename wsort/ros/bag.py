"""Writing and reading a robot program as a ROS 2 bag (``rosbags``: no ROS installation needed).

The bag is rosbag2 format version 8 (ROS 2 Jazzy's) in sqlite3 storage, CDR-serialized, one connection per
topic; each message's timestamp is its publication time, so ``ros2 bag play`` sends every command when it is due.
wsort's metadata (what produced the program) is the YAML string under ``custom_data: {wsort: ...}`` of the bag's
metadata.yaml, which ``ros2 bag play`` ignores. The bag is written in a temporary folder beside the target and
renamed into place: an existing bag is replaced whole or not at all.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml

from wsort.config import load_yaml
from wsort.errors import ConfigError, InputError
from wsort.ros.messages import MESSAGE_TYPES, RosMessage

BAG_VERSION: Literal[8] = 8  # rosbag2 metadata version: ROS 2 Jazzy's (rosbags writes 8 or 9)
METADATA_KEY = "wsort"
BAG_EPOCH_NS = 1_700_000_000 * 1_000_000_000  # [ns] bag time of the program's origin (a fixed date: same bytes per run)
# interbotix_xs_msgs/msg/JointSingleCommand (interbotix_ros_core, interbotix_xs_msgs), not in the standard typestore
JOINT_SINGLE_COMMAND_MSG = "string name\nfloat32 cmd\n"


def typestore() -> Any:
    """ROS 2 Jazzy's message types, plus the Interbotix gripper command."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg(JOINT_SINGLE_COMMAND_MSG, "interbotix_xs_msgs/msg/JointSingleCommand"))
    return store


def write_bag(path: str | Path, messages: Sequence[RosMessage], metadata: Mapping[str, Any]) -> Path:
    """Write ``messages`` as a bag folder at ``path`` (atomically: temporary folder, then rename).

    Raises:
        InputError: The parent folder does not exist or cannot be written.
    """
    from rosbags.rosbag2 import Writer

    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"--bag {target}: output folder {parent} does not exist")
    try:
        tmp_root = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent))
    except OSError as exc:
        raise InputError(f"--bag {target}: cannot write to folder {parent} ({exc.strerror})") from None
    tmp = tmp_root / target.name
    try:
        store = typestore()
        with Writer(tmp, version=BAG_VERSION) as writer:
            writer.set_custom_data(METADATA_KEY, yaml.safe_dump(dict(metadata), sort_keys=False))
            conns: dict[str, Any] = {}
            for m in messages:
                if m.topic not in conns:
                    conns[m.topic] = writer.add_connection(m.topic, m.type, typestore=store)
                data = store.serialize_cdr(_to_message(store, m.type, m.msg), m.type)
                writer.write(conns[m.topic], BAG_EPOCH_NS + m.t_ns, data)
        _replace_folder(tmp, target)
    finally:
        shutil.rmtree(tmp_root, ignore_errors=True)
    return target


def _replace_folder(new: Path, target: Path) -> None:
    """Move ``new`` to ``target``; an existing ``target`` is swapped out first and removed after."""
    old = None
    if target.exists():
        if not target.is_dir() or not (target / "metadata.yaml").is_file():
            raise InputError(f"--bag {target}: exists and is not a bag folder; not replacing it")
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        os.replace(target, old)
    try:
        os.replace(new, target)
    except OSError as exc:
        if old is not None:
            os.replace(old, target)
        raise InputError(f"--bag {target}: cannot write ({exc.strerror})") from None
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def read_bag(path: str | Path) -> tuple[list[RosMessage], dict[str, Any]]:
    """The messages of a bag folder (times from its first message, or from wsort's origin) and wsort's metadata.

    Raises:
        ConfigError: Not a readable bag folder.
    """
    from rosbags.rosbag2 import Reader

    p = Path(path)
    if not (p / "metadata.yaml").is_file():
        raise ConfigError(p, None, "not a ROS 2 bag folder (no metadata.yaml)")
    store = typestore()
    out: list[RosMessage] = []
    info = load_yaml(p / "metadata.yaml")
    custom = (info.get("rosbag2_bagfile_information") or {}).get("custom_data") if isinstance(info, dict) else None
    meta_text = custom.get(METADATA_KEY) if isinstance(custom, dict) else None
    try:
        meta = yaml.safe_load(meta_text) if isinstance(meta_text, str) else {}
    except yaml.YAMLError:
        raise ConfigError(p / "metadata.yaml", f"custom_data.{METADATA_KEY}", "not valid YAML") from None
    origin = BAG_EPOCH_NS if meta else None
    try:
        with Reader(p) as reader:
            for conn, t_ns, raw in reader.messages():
                if conn.msgtype not in MESSAGE_TYPES:
                    continue
                msg = store.deserialize_cdr(raw, conn.msgtype)
                if origin is None:
                    origin = t_ns
                out.append(RosMessage(conn.topic, conn.msgtype, int(t_ns - origin), _to_plain(store, conn.msgtype, msg)))
    except ConfigError:
        raise
    except Exception as exc:  # rosbags raises its own ReaderError, sqlite errors, ...
        raise ConfigError(p, None, f"cannot read the bag ({exc.__class__.__name__}: {exc})") from None
    if origin is not None and out:
        first = min(m.t_ns for m in out)
        if first < 0:
            out = [RosMessage(m.topic, m.type, m.t_ns - first, m.msg) for m in out]
    return out, meta if isinstance(meta, dict) else {}


def _to_message(store: Any, typename: str, data: Mapping[str, Any]) -> Any:
    """A typestore message object from its fields as plain data (``ros2 topic pub`` layout)."""
    _, fields = store.fielddefs[typename]
    values = {}
    for name, (kind, spec) in fields:
        values[name] = _value(store, kind, spec, data.get(name))
    return store.types[typename](**values)


def _value(store: Any, kind: Any, spec: Any, v: Any) -> Any:
    from rosbags.typesys.store import Nodetype

    if kind == Nodetype.NAME:
        return _to_message(store, spec, v or {})
    if kind == Nodetype.BASE:
        return _base(spec[0], v)
    (sub_kind, sub_spec), _ = spec
    items = list(v or [])
    if sub_kind == Nodetype.BASE and sub_spec[0] not in ("string", "bool"):
        return np.array(items, dtype=_NUMPY[sub_spec[0]])
    if sub_kind == Nodetype.BASE:
        return [_base(sub_spec[0], x) for x in items]
    return [_to_message(store, sub_spec, x) for x in items]


_NUMPY = {"float64": np.float64, "float32": np.float32, "int8": np.int8, "uint8": np.uint8, "int16": np.int16,
          "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32, "int64": np.int64, "uint64": np.uint64,
          "byte": np.uint8, "char": np.uint8, "octet": np.uint8}


def _base(typ: str, v: Any) -> Any:
    if typ == "string":
        return "" if v is None else str(v)
    if typ == "bool":
        return bool(v)
    if typ in ("float32", "float64"):
        return float(v or 0.0)
    return int(v or 0)


def _to_plain(store: Any, typename: str, msg: Any) -> dict[str, Any]:
    """A typestore message object as plain data."""
    _, fields = store.fielddefs[typename]
    out: dict[str, Any] = {}
    for name, (kind, spec) in fields:
        v = getattr(msg, name)
        out[name] = _plain_value(store, kind, spec, v)
    return out


def _plain_value(store: Any, kind: Any, spec: Any, v: Any) -> Any:
    from rosbags.typesys.store import Nodetype

    if kind == Nodetype.NAME:
        return _to_plain(store, spec, v)
    if kind == Nodetype.BASE:
        return v.item() if isinstance(v, np.generic) else v
    (sub_kind, sub_spec), _ = spec
    if sub_kind == Nodetype.NAME:
        return [_to_plain(store, sub_spec, x) for x in v]
    return [x.item() if isinstance(x, np.generic) else x for x in (v.tolist() if isinstance(v, np.ndarray) else v)]


__all__ = ["BAG_EPOCH_NS", "BAG_VERSION", "JOINT_SINGLE_COMMAND_MSG", "METADATA_KEY", "read_bag", "typestore", "write_bag"]
