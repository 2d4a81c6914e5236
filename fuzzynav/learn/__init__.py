"""Rule bases from data: templates, Wang-Mendel rule generation, fits in board arithmetic."""

from fuzzynav.learn.learner import LearnResult, Method, learn_rulebase
from fuzzynav.learn.template import Template, load_template

__all__ = ["LearnResult", "Method", "Template", "learn_rulebase", "load_template"]
