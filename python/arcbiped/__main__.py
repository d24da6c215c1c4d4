"""``python -m arcbiped`` runs the command-line interface."""

from arcbiped.cli import run

run()
