"""``python -m cablesim.rendering SOURCE [...]``: see :mod:`cablesim.rendering.cli`."""

import sys

from cablesim.rendering.cli import main

sys.exit(main())
