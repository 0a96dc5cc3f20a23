"""``python -m vrpguide`` runs the command line."""

import sys

from vrpguide.cli import main

sys.exit(main())
