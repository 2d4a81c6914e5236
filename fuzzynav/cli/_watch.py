"""Rerun a command when its files change: ``fuzzynav check --watch`` and ``fuzzynav run
--watch``, for the edit-and-see loop of rule-base tuning.

`watch(paths, action)` runs ``action`` once, then again after every change. Changes come
from an *event source*: by default `poll_changes`, which looks at each file's mtime
and size every ``interval_s`` and at its content when they moved (plain polling: no extra
dependency, works on every file system, and an editor's save-by-rename is seen too).
Tests pass their own source and ``max_runs``, so the loop always ends.

Ctrl-C while waiting ends the loop with the last run's exit status; Ctrl-C during a run
(an action that returns `INTERRUPTED_EXIT`, or lets ``KeyboardInterrupt`` out) ends it
with 130, as the command would without ``--watch``.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path

import click

from fuzzynav.cli._output import INTERRUPTED_EXIT

__all__ = ["ChangeSource", "exit_status", "poll_changes", "watch"]

ChangeSource = Callable[[Sequence[Path]], Iterable[set[Path]]]

_INTERVAL_S = 0.3


def _stat(path: Path) -> tuple[int, int] | None:
    try:
        stat = path.stat()
    except OSError:
        return None                      # missing for now (an editor between write and rename)
    return stat.st_mtime_ns, stat.st_size


def _digest(path: Path) -> str | None:
    try:
        return hashlib.blake2b(path.read_bytes(), digest_size=16).hexdigest()
    except OSError:
        return None


def poll_changes(paths: Sequence[Path], *, interval_s: float = _INTERVAL_S,
                 sleep: Callable[[float], None] = time.sleep) -> Iterator[set[Path]]:
    """Yield the set of ``paths`` whose content changed, forever, checking every
    ``interval_s``: a file is read again only when its mtime or size moved, and a save
    that leaves the content as it was is no change.

    The files are looked at when this is called, not at the first ``next``: an edit made
    while the first run is still going is a change.
    """
    stats = {p: _stat(p) for p in paths}
    digests = {p: _digest(p) for p in paths}
    return _poll(paths, stats, digests, interval_s, sleep)


def _poll(paths: Sequence[Path], stats: dict[Path, tuple[int, int] | None],
          digests: dict[Path, str | None], interval_s: float,
          sleep: Callable[[float], None]) -> Iterator[set[Path]]:
    while True:
        sleep(interval_s)
        changed = set()
        for p in paths:
            now = _stat(p)
            if now == stats[p]:
                continue
            stats[p] = now
            digest = _digest(p)
            if digest != digests[p]:
                digests[p] = digest
                changed.add(p)
        if changed:
            yield changed


def watch(paths: Sequence[str | Path], action: Callable[[], int], *,
          changes: ChangeSource | None = None, max_runs: int | None = None,
          clear: bool = False) -> int:
    """Run ``action`` now and after every change of ``paths``; return the last exit status.

    ``action`` returns an exit status (0 fine). Ctrl-C ends the loop (module docstring).
    ``max_runs`` bounds the number of runs (tests); ``clear`` clears the screen first.
    """
    files = [Path(p) for p in paths]
    source = iter((changes if changes is not None else poll_changes)(files))  # baseline: now
    status = _run(action, clear)
    runs = 1
    try:
        while status != INTERRUPTED_EXIT and (max_runs is None or runs < max_runs):
            changed = next(source, None)
            if changed is None:
                break
            click.echo(f"--- changed: {', '.join(sorted(map(str, changed)))}", err=True)
            status = _run(action, clear)
            runs += 1
    except KeyboardInterrupt:
        pass
    return status


def exit_status(command: Callable[[], object]) -> int:
    """Run a command body the way the CLI would and return its exit status instead of
    exiting: 0, a click ``Exit``'s code, or 1 for a user error (printed as the CLI does)."""
    from fuzzynav.cli._app import UserError
    from fuzzynav.errors import FuzzyNavError

    try:
        command()
    except click.exceptions.Exit as exc:
        return exc.exit_code
    except click.ClickException as exc:
        exc.show()
        return exc.exit_code
    except FuzzyNavError as exc:
        UserError(exc).show()
        return 1
    return 0


def _run(action: Callable[[], int], clear: bool) -> int:
    if clear:
        click.clear()
    try:
        status = action()
    except KeyboardInterrupt:
        return INTERRUPTED_EXIT
    if status != INTERRUPTED_EXIT:
        click.echo(f"--- watching (exit status {status}); Ctrl-C to stop", err=True)
    return status
