"""``python -m irw_symbolic``: the ``irw`` command line."""

import sys

from .cli import main

sys.exit(main())
