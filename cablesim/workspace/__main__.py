"""``python -m cablesim.workspace``: the ``cablesim workspace`` command."""

import sys

from cablesim.workspace.cli import main

sys.exit(main())
