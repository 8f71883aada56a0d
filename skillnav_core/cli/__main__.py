"""Allow ``python -m skillnav_core.cli``."""

import sys

from skillnav_core.cli import main

sys.exit(main())
