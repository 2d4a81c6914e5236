"""Tuning a navigation rule base against navigation outcomes (L4): ``fuzzynav tune``.

`tune_rulebase` moves term breakpoints (each term keeping its order), rule weights and,
if asked, input ranges (`fuzzynav.tune.spec`), driven by Optuna (CMA-ES or TPE) with the
study in DIR/study.db, each trial a bench of the candidate on the training suite
(`fuzzynav.tune.objective`); the held-out suite judges the result in DIR/report.md.
"""

from __future__ import annotations

from fuzzynav.tune.objective import ObjectiveWeights, bench_figures, objective_value, run_costs
from fuzzynav.tune.runner import TuneReport, tune_rulebase
from fuzzynav.tune.spec import SPEC_SCHEMA, TuneSpec, load_tune_spec

__all__ = ["SPEC_SCHEMA", "ObjectiveWeights", "TuneReport", "TuneSpec", "bench_figures",
           "load_tune_spec", "objective_value", "run_costs", "tune_rulebase"]
