"""``python -m arcbiped`` runs the command-line interface."""

import sys

from arcbiped.cli import main

sys.exit(main())
