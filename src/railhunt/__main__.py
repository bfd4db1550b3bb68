"""``python -m railhunt``: the command line, as the ``railhunt`` script runs it."""

import sys

from railhunt.cli import main

if __name__ == "__main__":  # not when a tool walks the package and imports this module
    sys.exit(main())
