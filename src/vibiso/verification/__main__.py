"""``python -m vibiso.verification``: run every case and write docs/verification.md."""

import sys

from .runner import main

sys.exit(main())
