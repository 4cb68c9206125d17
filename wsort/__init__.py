"""wsort: a headless toolkit for vision-guided colour-sorting cells."""

import logging

__version__ = "0.1.0"

logging.getLogger("wsort").addHandler(logging.NullHandler())
