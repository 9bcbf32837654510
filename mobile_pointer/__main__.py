"""``python -m mobile_pointer``: the command line."""

import sys

from .cli import main

sys.exit(main())
