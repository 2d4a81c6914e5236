"""Rerun a command when its files change: ``fuzzynav check --watch`` (and, once it exists,
``fuzzynav run --watch``), for the edit-and-see loop of rule-base tuning.

`watch(paths, action)` runs ``action`` once, then again after every change. Changes come
from an *event source*: by default `poll_changes`, which looks at each file's mtime
and size every ``interval_s`` and at its content when they moved (plain polling: no extra
dependency, works on every file system, and an editor's save-by-rename is seen too).
Tests pass their own source and ``max_runs``, so the loop always ends.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path

import click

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
    that leaves the content as it was is no change."""
    stats = {p: _stat(p) for p in paths}
    digests = {p: _digest(p) for p in paths}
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

    ``action`` returns an exit status (0 fine). Ctrl-C ends the loop quietly.
    ``max_runs`` bounds the number of runs (tests); ``clear`` clears the screen first.
    """
    files = [Path(p) for p in paths]
    source = changes if changes is not None else poll_changes
    status = _run(action, clear)
    runs = 1
    if max_runs is not None and runs >= max_runs:
        return status
    try:
        for changed in source(files):
            click.echo(f"--- changed: {', '.join(sorted(map(str, changed)))}", err=True)
            status = _run(action, clear)
            runs += 1
            if max_runs is not None and runs >= max_runs:
                break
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
    status = action()
    click.echo(f"--- watching (exit status {status}); Ctrl-C to stop", err=True)
    return status
