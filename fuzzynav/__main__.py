"""``python -m fuzzynav`` runs the command line."""

from fuzzynav.cli import main

main()
