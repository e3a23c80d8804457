"""``python -m aerovib.verification [--write PATH]``: run the manual (:func:`document.main`)."""

import sys

from .document import main

sys.exit(main())
