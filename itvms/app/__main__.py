"""``python -m itvms.app``: the ``itvms`` command line."""

import sys

from itvms.app.cli import main

sys.exit(main())
