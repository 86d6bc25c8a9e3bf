"""``python -m sonarsim``: the sonarsim command (see sonarsim.cli)."""

import sys

from sonarsim.cli import main

sys.exit(main())
