"""The ``wsort`` command line: one thin command per stage, over the library.

Each stage's commands live in their own module and register on :data:`wsort.cli.app.app`.
"""

from wsort.cli import bench as _bench  # noqa: F401  (registers the command)
from wsort.cli import calibrate as _calibrate  # noqa: F401
from wsort.cli import capture as _capture  # noqa: F401
from wsort.cli import robots as _robots  # noqa: F401
from wsort.cli import ros as _ros  # noqa: F401
from wsort.cli import sort as _sort  # noqa: F401
from wsort.cli import teach as _teach  # noqa: F401
from wsort.cli import view as _view  # noqa: F401
from wsort.cli import vision as _vision  # noqa: F401
from wsort.cli.app import app, main

__all__ = ["app", "main"]
