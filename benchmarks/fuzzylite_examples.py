"""fuzzylite's example engines through fuzzynav: which convert and agree, which are refused.

    python benchmarks/fuzzylite_examples.py [--all]

Reads the examples (FLL engines with their FLD expected-output tables) from the installed
pyfuzzylite (``pip install --no-deps pyfuzzylite==8.0.6``; GPL: run, never copied), converts each
with fuzzynav, runs it in float mode over the table's inputs and compares with fuzzylite's
outputs (agreement: within 1e-3 of the output range; where fuzzylite says no rule fired,
fuzzynav must too). Prints the counts per folder (the README table) and, with ``--all``,
every file with its first refusal reason or its worst error.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _table import print_table

from tests.rulebase.fuzzylite_oracle import available, example_files, run_example


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--all", action="store_true", help="list every file")
    args = parser.parse_args()
    if not available():
        sys.exit("pyfuzzylite is not installed: pip install --no-deps pyfuzzylite==8.0.6")
    outcomes = [run_example(name, path) for name, path in example_files()]
    folders: dict[str, Counter[str]] = {}
    for o in outcomes:
        folders.setdefault(o.name.rsplit("/", 1)[0], Counter())[o.status] += 1
    rows = [(f, str(sum(c.values())), str(c["pass"]), str(c["refused"]), str(c["mismatch"]))
            for f, c in sorted(folders.items())]
    total = Counter(o.status for o in outcomes)
    rows.append(("all", str(len(outcomes)), str(total["pass"]), str(total["refused"]),
                 str(total["mismatch"])))
    print_table(("examples", "files", "agree (<= 1e-3)", "refused", "disagree"), rows)
    if args.all:
        print()
        print_table(("file", "outcome", "detail"),
                    [(o.name, o.status if o.status != "pass" else f"pass ({o.worst:.1e})",
                      o.detail.split("; ")[0]) for o in outcomes])


if __name__ == "__main__":
    main()
