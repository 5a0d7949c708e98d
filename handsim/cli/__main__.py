"""``python -m handsim.cli``: the ``handtrack`` command."""

import sys

from handsim.cli import main

sys.exit(main())
