"""``python -m hgaplan.bench``, the same as ``python -m hgaplan bench``."""

import sys

from .cli import main

sys.exit(main())
