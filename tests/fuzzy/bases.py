"""Rule bases built in Python for the engine tests (no YAML: that is the loader's side)."""

from __future__ import annotations

import numpy as np

from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import (
    And,
    BoardConfig,
    Consequent,
    Expr,
    InputVariable,
    Is,
    Mode,
    Or,
    OutputVariable,
    Rule,
    RuleBase,
)

__all__ = ["obstacle", "random_rulebase", "rule", "tipping"]


def rule(antecedent: Expr, *consequents: tuple[str, str], weight: float = 1.0,
         text: str = "") -> Rule:
    return Rule(antecedent, tuple(Consequent(v, t) for v, t in consequents), weight, text)


def tipping(resolution: int = 101) -> RuleBase:
    """The classic two-input tipping example (as in scikit-fuzzy's tutorial)."""
    quality = InputVariable("quality", 0.0, 10.0, {
        "poor": Triangle(0, 0, 5), "average": Triangle(0, 5, 10), "good": Triangle(5, 10, 10)})
    service = InputVariable("service", 0.0, 10.0, {
        "poor": Triangle(0, 0, 5), "average": Triangle(0, 5, 10), "good": Triangle(5, 10, 10)})
    tip = OutputVariable("tip", 0.0, 25.0, {
        "low": Triangle(0, 0, 13), "medium": Triangle(0, 13, 25), "high": Triangle(13, 25, 25)},
        default=0.0)
    rules = (
        rule(Or((Is("quality", "poor"), Is("service", "poor"))), ("tip", "low"),
             text="if quality is poor or service is poor then tip is low"),
        rule(Is("service", "average"), ("tip", "medium"),
             text="if service is average then tip is medium"),
        rule(Or((Is("service", "good"), Is("quality", "good"))), ("tip", "high"),
             text="if service is good or quality is good then tip is high"),
    )
    return RuleBase("tipping", {"quality": quality, "service": service}, {"tip": tip}, rules,
                    mode=Mode.FLOAT, resolution=resolution)


def _distance(name: str) -> InputVariable:
    return InputVariable(name, 0.0, 4.0, {
        "near": Trapezoid(0.0, 0.0, 0.4, 1.0), "medium": Triangle(0.5, 1.25, 2.0),
        "far": Trapezoid(1.5, 2.5, 4.0, 4.0)})


def obstacle(resolution: int = 101, weights: bool = True,
             board: BoardConfig | None = None) -> RuleBase:
    """An obstacle-avoidance base: three sonar sectors, goal bearing, two outputs."""
    bearing = InputVariable("goal_bearing", -180.0, 180.0, {
        "left": Trapezoid(-180, -180, -60, 0), "ahead": Triangle(-45, 0, 45),
        "right": Trapezoid(0, 60, 180, 180)})
    speed = OutputVariable("speed", 0.0, 0.5, {
        "stop": Triangle(0.0, 0.0, 0.1), "slow": Triangle(0.05, 0.15, 0.3),
        "fast": Trapezoid(0.25, 0.4, 0.5, 0.5)}, default=0.0)
    heading = OutputVariable("heading", -90.0, 90.0, {
        "hard_left": Trapezoid(-90, -90, -70, -40), "left": Triangle(-60, -30, 0),
        "straight": Gaussian(0.0, 10.0), "right": Triangle(0, 30, 60),
        "hard_right": Points((40.0, 70.0, 90.0), (0.0, 1.0, 1.0))}, default=0.0,
        relative_to="goal_bearing")
    w = 0.8 if weights else 1.0
    rules = (
        rule(Is("front", "far"), ("speed", "fast"), ("heading", "straight"), weight=w,
             text="if front is far then speed is fast and heading is straight"),
        rule(And((Is("front", "medium"), Is("left", "far"))), ("speed", "slow"),
             ("heading", "left")),
        rule(And((Is("front", "medium"), Is("left", "far", negated=True))), ("speed", "slow"),
             ("heading", "right")),
        rule(And((Is("front", "near"), Or((Is("left", "far"), Is("left", "medium"))))),
             ("speed", "stop"), ("heading", "hard_left")),
        rule(And((Is("front", "near"), Is("right", "far"))), ("speed", "stop"),
             ("heading", "hard_right"), weight=0.6 if weights else 1.0),
        rule(And((Is("goal_bearing", "left"), Is("left", "near", negated=True))),
             ("heading", "left")),
        rule(And((Is("goal_bearing", "right"), Is("right", "near", negated=True))),
             ("heading", "right")),
        rule(Is("right", "near"), ("heading", "left")),
        rule(Is("left", "near"), ("heading", "right")),
    )
    inputs = {n: _distance(n) for n in ("front", "left", "right")}
    inputs["goal_bearing"] = bearing
    return RuleBase("obstacle", inputs, {"speed": speed, "heading": heading}, rules,
                    resolution=resolution, board=board or BoardConfig())


def _random_mf(rng: np.random.Generator, lo: float, hi: float) -> MembershipFunction:
    pts = np.sort(rng.uniform(lo, hi, 4))
    kind = rng.integers(4)
    if kind == 0:
        return Triangle(*pts[:3].tolist())
    if kind == 1:
        return Trapezoid(*pts.tolist())
    if kind == 2:
        return Gaussian(float(pts[1]), float((hi - lo) * rng.uniform(0.05, 0.3)))
    return Points(tuple(pts.tolist()), tuple(rng.uniform(0, 1, 4).round(3).tolist()))


def random_rulebase(rng: np.random.Generator, *, n_inputs: int = 4, n_outputs: int = 2,
                    n_terms: int = 3, n_rules: int = 12, resolution: int = 101,
                    board: BoardConfig | None = None) -> RuleBase:
    """A random but valid rule base: random MFs, random and/or/not trees and weights."""
    inputs = {f"x{i}": InputVariable(f"x{i}", -1.0 - i, 2.0 + i,
                                     {f"t{t}": _random_mf(rng, -1.0 - i, 2.0 + i)
                                      for t in range(n_terms)}) for i in range(n_inputs)}
    outputs = {f"y{o}": OutputVariable(f"y{o}", 0.0, 10.0 + o,
                                       {f"u{t}": _random_mf(rng, 0.0, 10.0 + o)
                                        for t in range(n_terms + o)}, default=-1.0 - o)
               for o in range(n_outputs)}

    def literal() -> Is:
        i = int(rng.integers(n_inputs))
        return Is(f"x{i}", f"t{rng.integers(n_terms)}", bool(rng.random() < 0.25))

    def expr(depth: int) -> Expr:
        if depth == 0 or rng.random() < 0.3:
            return literal()
        ops = tuple(expr(depth - 1) for _ in range(int(rng.integers(2, 4))))
        return Or(ops) if rng.random() < 0.3 else And(ops)

    rules = []
    for _ in range(n_rules):
        outs = rng.choice(n_outputs, size=int(rng.integers(1, n_outputs + 1)), replace=False)
        cons = tuple((f"y{o}", f"u{rng.integers(n_terms + o)}") for o in outs)
        weight = 1.0 if rng.random() < 0.6 else float(rng.uniform(0.05, 1.0))
        rules.append(rule(expr(2), *cons, weight=weight))
    big = BoardConfig(rules_per_chip=10_000, inputs_per_chip=n_inputs, outputs_per_chip=n_outputs)
    return RuleBase("random", inputs, outputs, tuple(rules), resolution=resolution,
                    board=board or big)
