"""``python -m mobile_pointer``: the command line."""

import sys

from .cli import main

if __name__ == "__main__":  # worker processes (sweeps) import this module again
    sys.exit(main())
