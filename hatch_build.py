"""Build hook: compile wsort's distance core (``wsort/motion/_distances.cpp``) against coal's headers.

The extension is optional. When it cannot be built (no C++ compiler, no coal headers), the build goes on
and wsort uses its Python distance core: the same results, about 1.8x slower planning. An editable install
puts the module beside its source; a wheel gets it as a platform-specific file.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path
from typing import Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

SOURCE = Path("wsort") / "motion" / "_distances.cpp"
MODULE = "_distances"


def _cmeel_prefix() -> Path | None:
    """The cmeel prefix holding coal's headers (installed with libcoal), on this interpreter's path."""
    for entry in sys.path:
        prefix = Path(entry) / "cmeel.prefix"
        if (prefix / "include" / "coal" / "distance.h").is_file():
            return prefix
    return None


def compile_command(out: Path) -> list[str]:
    """The compiler command line that builds the module at ``out``."""
    import pybind11

    prefix = _cmeel_prefix()
    if prefix is None:
        raise RuntimeError("coal's headers were not found (install libcoal and cmeel-eigen)")
    eigen = prefix / "include" / "eigen3"
    if not (eigen / "Eigen" / "Core").is_file():
        raise RuntimeError(f"Eigen's headers were not found under {eigen} (install cmeel-eigen)")
    cxx = shlex.split(os.environ.get("CXX", "c++"))
    return [*cxx, "-O2", "-DNDEBUG", "-std=c++17", "-fPIC", "-shared", "-fvisibility=hidden",
            f"-I{pybind11.get_include()}", f"-I{sysconfig.get_paths()['include']}", f"-I{prefix / 'include'}",
            f"-I{eigen}", str(SOURCE), f"-L{prefix / 'lib'}", "-lcoal",
            # an installed module finds libcoal beside it in site-packages; in any case ``import coal`` has
            # loaded it (soname libcoal.so) before wsort imports the module
            "-Wl,-rpath,$ORIGIN/../../cmeel.prefix/lib", "-o", str(out)]


class DistanceCoreHook(BuildHookInterface):  # type: ignore[type-arg]
    PLUGIN_NAME = "custom"

    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        if self.target_name != "wheel":
            return
        name = MODULE + sysconfig.get_config_var("EXT_SUFFIX")
        if version == "editable":
            out = Path(self.root) / SOURCE.parent / name
            out.unlink(missing_ok=True)  # never leave a module built from an older source
        else:
            out = Path(tempfile.mkdtemp(prefix="wsort-build-")) / name
        try:
            cmd = compile_command(out)
            subprocess.run(cmd, cwd=self.root, check=True, capture_output=True, text=True)
        except (RuntimeError, ImportError, OSError, subprocess.CalledProcessError) as exc:
            detail = getattr(exc, "stderr", "") or str(exc)
            self.app.display_warning(f"wsort: the compiled distance core was not built, the Python one will be "
                                     f"used: {detail.strip()[-2000:]}")
            return
        build_data["pure_python"] = False
        build_data["infer_tag"] = True
        if version != "editable":
            build_data["force_include"][str(out)] = str(SOURCE.parent / name)
