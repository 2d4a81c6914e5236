"""A safe arithmetic expression language for ``function`` terms: parsed, never ``eval``-ed.

Python's own parser (``ast.parse(..., mode="eval")``) turns the text into a tree; only a
whitelist of node types is accepted (numbers, names, + - * / % ** and ``^`` for power as in
fuzzylite and MATLAB, with power's precedence; unary minus, comparisons, ``and``/``or``/
``not``, calls of the functions in `FUNCTIONS`, among them fuzzylite's ``eq``, ``neq``, ``lt``,
``le``, ``gt``, ``ge``), and our own walker evaluates the checked
tree with numpy, so it works on one value and on columns alike. Anything else (attributes,
subscripts, lambdas, strings, keyword arguments...) is refused with its column.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzynav.errors import ParameterError, did_you_mean

__all__ = ["CONSTANTS", "FUNCTIONS", "Expression", "parse_expression"]

_EPS = 1e-6     # fuzzylite's comparison tolerance (two values within it are equal)


def _eq(a: Any, b: Any) -> Any:
    return np.where(np.abs(np.subtract(a, b)) < _EPS, 1.0, 0.0)


def _gt(a: Any, b: Any) -> Any:
    return np.where((np.abs(np.subtract(a, b)) >= _EPS) & np.greater(a, b), 1.0, 0.0)


#: fuzzylite's comparison functions (1 or 0, equal within 1e-6) beside numpy's functions.
FUNCTIONS: dict[str, tuple[Callable[..., Any], int]] = {
    "eq": (_eq, 2), "neq": (lambda a, b: 1.0 - _eq(a, b), 2), "gt": (_gt, 2),
    "lt": (lambda a, b: _gt(b, a), 2), "ge": (lambda a, b: 1.0 - _gt(b, a), 2),
    "le": (lambda a, b: 1.0 - _gt(a, b), 2),
    "sin": (np.sin, 1), "cos": (np.cos, 1), "tan": (np.tan, 1), "asin": (np.arcsin, 1),
    "acos": (np.arccos, 1), "atan": (np.arctan, 1), "atan2": (np.arctan2, 2),
    "sinh": (np.sinh, 1), "cosh": (np.cosh, 1), "tanh": (np.tanh, 1), "exp": (np.exp, 1),
    "log": (np.log, 1), "log10": (np.log10, 1), "log2": (np.log2, 1), "sqrt": (np.sqrt, 1),
    "abs": (np.abs, 1), "fabs": (np.abs, 1), "floor": (np.floor, 1), "ceil": (np.ceil, 1),
    "round": (np.round, 1), "min": (np.minimum, 2), "max": (np.maximum, 2),
    "pow": (np.power, 2), "fmod": (np.fmod, 2),
}
CONSTANTS = {"pi": math.pi, "e": math.e}

_BINARY: dict[type[ast.operator], Callable[[Any, Any], Any]] = {
    ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply, ast.Div: np.divide,
    ast.Mod: np.fmod, ast.Pow: np.power,
}
_COMPARE: dict[type[ast.cmpop], Callable[[Any, Any], Any]] = {
    ast.Lt: np.less, ast.LtE: np.less_equal, ast.Gt: np.greater, ast.GtE: np.greater_equal,
    ast.Eq: np.equal, ast.NotEq: np.not_equal,
}


def _fail(node: ast.AST | None, message: str) -> ParameterError:
    col = getattr(node, "col_offset", None)
    where = f" at column {col + 1}" if col is not None else ""
    return ParameterError(f"function: {message}{where}")


@dataclass(frozen=True)
class Expression:
    """A checked expression tree; ``names`` are its free variables."""

    text: str
    tree: ast.expr
    names: frozenset[str]

    def __call__(self, env: Mapping[str, Any]) -> Any:
        with np.errstate(all="ignore"):
            return _eval(self.tree, env)


def parse_expression(text: str, allowed: frozenset[str] | None = None) -> Expression:
    """Parse and check ``text``; ``allowed`` (if given) are the only variable names."""
    if not isinstance(text, str) or not text.strip():
        raise ParameterError("function: expected an expression such as '2 * x + 1'")
    try:
        # ^ is power (fuzzylite, MATLAB); as Python's xor it would bind looser than +.
        tree = ast.parse(text.strip().replace("^", "**"), mode="eval").body
    except SyntaxError as exc:
        col = f" at column {exc.offset}" if exc.offset else ""
        raise ParameterError(f"function: expected an arithmetic expression{col}, but got "
                             f"{text!r}") from None
    names: set[str] = set()
    _check(tree, names)
    if allowed is not None:
        for name in sorted(names - allowed):
            raise ParameterError(f"function: unknown variable '{name}'"
                                 f"{did_you_mean(name, allowed)}; expected one of: "
                                 f"{', '.join(sorted(allowed)) or '(none)'}")
    return Expression(text, tree, frozenset(names))


def _check(node: ast.AST, names: set[str]) -> None:  # noqa: C901, PLR0912 (a case a node)
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, int | float):
            raise _fail(node, f"expected a number, but got {node.value!r}")
    elif isinstance(node, ast.Name):
        if node.id not in CONSTANTS:
            names.add(node.id)
    elif isinstance(node, ast.BinOp):
        if type(node.op) not in _BINARY:
            raise _fail(node, "unsupported operator")
        _check(node.left, names)
        _check(node.right, names)
    elif isinstance(node, ast.UnaryOp):
        if not isinstance(node.op, ast.USub | ast.UAdd | ast.Not):
            raise _fail(node, "unsupported operator")
        _check(node.operand, names)
    elif isinstance(node, ast.Compare):
        if not all(type(op) in _COMPARE for op in node.ops):
            raise _fail(node, "unsupported comparison")
        for part in (node.left, *node.comparators):
            _check(part, names)
    elif isinstance(node, ast.BoolOp):
        for part in node.values:
            _check(part, names)
    elif isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            name = node.func.id if isinstance(node.func, ast.Name) else "?"
            raise _fail(node, f"unknown function '{name}'{did_you_mean(name, FUNCTIONS)}")
        if node.keywords or len(node.args) != FUNCTIONS[node.func.id][1]:
            raise _fail(node, f"'{node.func.id}' takes {FUNCTIONS[node.func.id][1]} "
                              f"argument(s)")
        for arg in node.args:
            _check(arg, names)
    else:
        raise _fail(node, f"'{ast.unparse(node)}' is not allowed in an expression")


def _eval(node: ast.expr, env: Mapping[str, Any]) -> Any:
    if isinstance(node, ast.Constant):
        return float(node.value)  # type: ignore[arg-type]  # _check: int or float
    if isinstance(node, ast.Name):
        return CONSTANTS[node.id] if node.id in CONSTANTS else env[node.id]
    if isinstance(node, ast.BinOp):
        return _BINARY[type(node.op)](_eval(node.left, env), _eval(node.right, env))
    if isinstance(node, ast.UnaryOp):
        value = _eval(node.operand, env)
        if isinstance(node.op, ast.Not):
            return np.where(np.equal(value, 0.0), 1.0, 0.0)
        return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.Compare):
        left = _eval(node.left, env)
        result: Any = 1.0
        for op, right_node in zip(node.ops, node.comparators, strict=True):
            right = _eval(right_node, env)
            result = np.where(_COMPARE[type(op)](left, right), result, 0.0)
            left = right
        return result
    if isinstance(node, ast.BoolOp):
        truth = [np.not_equal(_eval(v, env), 0.0) for v in node.values]
        combine = np.logical_and if isinstance(node.op, ast.And) else np.logical_or
        out = truth[0]
        for t in truth[1:]:
            out = combine(out, t)
        return np.where(out, 1.0, 0.0)
    assert isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
    return FUNCTIONS[node.func.id][0](*(_eval(a, env) for a in node.args))
