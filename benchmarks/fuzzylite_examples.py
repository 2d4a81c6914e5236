"""fuzzylite's example engines through fuzzynav: which convert and agree, which are refused.

    python benchmarks/fuzzylite_examples.py [--all]

Reads the examples (FLL engines with their FLD expected-output tables) from the installed
pyfuzzylite (``pip install --no-deps pyfuzzylite==8.0.6``; GPL: run, never copied) and, with
Debian's fuzzylite 6 command line (``apt-get install fuzzylite``), also fuzzylite's own FIS
and FCL exports of them, made on the fly. Converts each with fuzzynav, runs it in float mode
over the table's inputs and compares with fuzzylite's outputs (agreement: within 1e-3 of the
output range; where fuzzylite says no rule fired, fuzzynav must too). Prints the counts per
folder and format (the README table) and, with ``--all``, every file with its first refusal
reason or its worst error.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _table import print_table

from tests.rulebase.fuzzylite_oracle import (
    Outcome,
    available,
    example_files,
    exporter,
    run_example,
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="list every file")
    args = parser.parse_args()
    if not available():
        sys.exit("pyfuzzylite is not installed: pip install --no-deps pyfuzzylite==8.0.6")
    fmts = ["fll", "fis", "fcl"] if exporter() else ["fll"]   # FIS, FCL: fuzzylite 6's exports
    for fmt in fmts:
        outcomes = _table_of(fmt)
        if args.all:
            print()
            print_table((f"file ({fmt.upper()})", "outcome", "detail"),
                        [(o.name, o.status if o.status != "pass" else f"pass ({o.worst:.1e})",
                          o.detail.split("; ")[0]) for o in outcomes])


def _outcomes(fmt: str) -> list[Outcome]:
    return [run_example(name, path, fmt) for name, path in example_files()]


def _table_of(fmt: str) -> list[Outcome]:
    outcomes = _outcomes(fmt)
    folders: dict[str, Counter[str]] = {}
    for o in outcomes:
        folders.setdefault(o.name.rsplit("/", 1)[0], Counter())[o.status] += 1
    rows = [(f, str(sum(c.values())), str(c["pass"]), str(c["refused"]), str(c["mismatch"]))
            for f, c in sorted(folders.items())]
    total = Counter(o.status for o in outcomes)
    rows.append(("all", str(len(outcomes)), str(total["pass"]), str(total["refused"]),
                 str(total["mismatch"])))
    print()
    print_table((f"examples ({fmt.upper()})", "files", "agree (<= 1e-3)", "refused",
                 "disagree"), rows)
    return outcomes


if __name__ == "__main__":
    main()
