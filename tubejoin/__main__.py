"""``python -m tubejoin``: the same command line as ``tubejoin``.

A Ctrl-C while the command line is still being imported (before its own handlers are in place)
ends it as an interrupt does later, with exit 130 and no traceback: nothing has started yet.
"""

import sys

try:
    from .cli import entry_point
except KeyboardInterrupt:
    sys.stderr.write("tubejoin: interrupted\n")
    sys.exit(130)

entry_point()
