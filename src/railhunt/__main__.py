"""``python -m railhunt``: the command line, as the ``railhunt`` script runs it."""

import sys

from railhunt.cli import main

sys.exit(main())
