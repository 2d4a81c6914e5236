"""The ``fuzzynav`` command line: one click group, one module a command.

Exit status: 0 done, 1 a user error (a bad file, a bad value), 2 a usage error (click).
A user error never shows a traceback: every FuzzyNavError becomes "Error: ..." on stderr.
Command modules import their heavy libraries inside the command, so that ``fuzzynav
--help`` and ``fuzzynav check`` stay quick.
"""

from __future__ import annotations

from fuzzynav.cli._app import main

# One import and one add_command per command module, alphabetically.
from fuzzynav.cli.analyze import analyze
from fuzzynav.cli.bench import bench
from fuzzynav.cli.calibrate import calibrate
from fuzzynav.cli.check import check
from fuzzynav.cli.convert import convert
from fuzzynav.cli.explain import explain
from fuzzynav.cli.fmt import fmt
from fuzzynav.cli.infer import infer
from fuzzynav.cli.keys import keys
from fuzzynav.cli.learn import learn
from fuzzynav.cli.plot import plot
from fuzzynav.cli.replay import replay
from fuzzynav.cli.run import run
from fuzzynav.cli.scan import scan
from fuzzynav.cli.schema import schema
from fuzzynav.cli.sweep import sweep
from fuzzynav.cli.teleop import teleop
from fuzzynav.cli.track import track
from fuzzynav.cli.tune import tune
from fuzzynav.cli.world import world

main.add_command(analyze)
main.add_command(bench)
main.add_command(calibrate)
main.add_command(check)
main.add_command(convert)
main.add_command(explain)
main.add_command(fmt)
main.add_command(infer)
main.add_command(keys)
main.add_command(learn)
main.add_command(plot)
main.add_command(replay)
main.add_command(run)
main.add_command(scan)
main.add_command(schema)
main.add_command(sweep)
main.add_command(teleop)
main.add_command(track)
main.add_command(tune)
main.add_command(world)

__all__ = ["main"]
