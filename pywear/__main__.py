"""python -m pywear: the pywear command (see pywear.cli)."""

import sys

from .cli import main

sys.exit(main())
