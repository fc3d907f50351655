"""``python -m robustarm`` is the ``robustarm`` command."""

import sys

from robustarm.cli import main

sys.exit(main())
