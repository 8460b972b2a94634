"""``python -m itvms.app``: the ``itvms`` command line."""

import sys

try:
    from itvms.app.cli import main
except KeyboardInterrupt:  # Ctrl-C while the (heavy) imports run: no traceback
    print("itvms: interrupted", file=sys.stderr)
    sys.exit(130)

sys.exit(main())
