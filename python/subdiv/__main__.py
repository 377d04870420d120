"""``python -m subdiv`` runs the command-line interface."""

from subdiv.cli.main import main

main()
