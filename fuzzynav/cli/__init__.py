"""The ``fuzzynav`` command line: one click group, one module a command.

Exit status: 0 done, 1 a user error (a bad file, a bad value), 2 a usage error (click).
A user error never shows a traceback: every FuzzyNavError becomes "Error: ..." on stderr.
Command modules import their heavy libraries inside the command, so that ``fuzzynav
--help`` and ``fuzzynav check`` stay quick.
"""

from __future__ import annotations

from fuzzynav.cli._app import main

# One import and one add_command per command module, alphabetically.

__all__ = ["main"]
