"""Float-only rule bases in the rule-base tools: check warns at each feature, analyze says
it covers max-min rule bases only."""

from __future__ import annotations

import pytest

from fuzzynav import analyze, rulebase_from_dict
from fuzzynav.errors import ParameterError
from fuzzynav.rulebase.lint import board_problems
from tests.fuzzy.test_general import _dimmer


def test_check_warns_at_every_float_only_feature() -> None:
    problems = board_problems(rulebase_from_dict(_dimmer()))
    assert [p.key_path for p in problems] == ["rules.invert.implication",
                                              "rules.invert.rules[0]", "rules.invert.rules[1]",
                                              "rules.invert.rules[2]"]
    assert all(p.message.startswith("warning: float mode only: board mode cannot")
               for p in problems)


def test_analyze_refuses_what_its_max_min_figures_cannot_describe() -> None:
    with pytest.raises(ParameterError, match=r"analyze covers max-min rule bases.*"
                       r"rules\.invert\.implication: implication algebraic_product"):
        analyze(rulebase_from_dict(_dimmer()), grid=5)
