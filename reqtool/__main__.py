"""``python -m reqtool``."""

import sys

from reqtool.cli.main import main

sys.exit(main())
