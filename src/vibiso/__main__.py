"""``python -m vibiso``: the same as the ``vibiso`` command."""

import sys

from .cli import main

sys.exit(main())
