"""``python -m wsort``."""

import sys

from wsort.cli import main

sys.exit(main())
