"""The sonar navigator: a rule base on the (emulated) board maps readings to a body command.

What it sees is what the real platform's computer saw: the latest sonar readings, handed
over by whoever fires the ring (`Navigator.sense`), and the dead-reckoned estimate of the
pose (the arguments of `Navigator.act`). It never sees a world or the true pose.

**Inputs.** Each input of the rule base is computed from its declared source (SPEC 6):

- ``sonar: [indices], reduce: min|mean``: the min or mean of those readings [m];
- ``goal_bearing``: the goal's direction in the platform frame, from the estimate [deg],
  wrapped to [-180, 180];
- ``goal_distance``: the distance to the goal from the estimate [m];
- ``goal_range``: the sonar range toward the goal [m], interpolated linearly in angle
  between the two transducers whose axes lie either side of the goal bearing;
- ``goal_free``: ``goal_range`` minus the goal distance [m] (> 0: no echo nearer than the
  goal along its bearing, the way looks free);
- ``previous: OUTPUT``: that output's crisp value (file units) at the previous inference,
  its declared default before the first: a memory, so rules can hold a state;
- no source (a *named* input): a constant given as ``named_inputs={name: value}``.

**Outputs, by name** (the navigator convention; every navigation rule base has all three):

- ``speed``: |V| [m/s], the speed of travel;
- ``heading``: θ [deg], the direction of travel in the platform frame (0 = +x, CCW
  positive). An output declared ``relative_to: goal_bearing`` is already the goal
  bearing plus the centroid (the engine adds it), i.e. an absolute direction in the
  platform frame;
- ``turn_rate``: ψ̇ [deg/s], counter-clockwise positive.

**Timing.** The engine runs once per new batch of readings (the sonar rate: one group of
transducers per ping) and the command is held in between, as on the board. Until every
transducer has reported once the platform is held still (command zero): it knows nothing
of its surroundings yet.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.fuzzy.engine import Engine, InferenceResult
from fuzzynav.fuzzy.model import Reduce, RuleBase, SourceKind

__all__ = ["NAVIGATOR_OUTPUTS", "InputPlan", "Navigator", "sonar_column", "sonar_inputs"]

#: The outputs a navigation rule base must declare, and their units at the file edge.
NAVIGATOR_OUTPUTS = {"speed": "m/s", "heading": "deg", "turn_rate": "deg/s"}

Command = tuple[float, float, float]
_ZERO: Command = (0.0, 0.0, 0.0)
_TWO_PI = 2.0 * math.pi
_BEARING, _DISTANCE, _RANGE, _FREE, _PREVIOUS, _NAMED = range(6)
_CODES = {SourceKind.GOAL_BEARING: _BEARING, SourceKind.GOAL_DISTANCE: _DISTANCE,
          SourceKind.GOAL_RANGE: _RANGE, SourceKind.GOAL_FREE: _FREE,
          SourceKind.PREVIOUS: _PREVIOUS, SourceKind.NAMED: _NAMED}
_Picker = Callable[[list[float]], Sequence[float]]
#: Input positions by source kind: (position, picker) of sonar mins, (position, picker,
#: count) of sonar means, positions of goal bearing, distance, range and free, and
#: (position, output) of fed-back outputs.
_KindPlan = tuple[tuple[tuple[int, _Picker], ...], tuple[tuple[int, _Picker, int], ...],
                  tuple[int, ...], tuple[int, ...], tuple[int, ...], tuple[int, ...],
                  tuple[tuple[int, str], ...]]


@dataclass(frozen=True)
class InputPlan:
    """How one rule input is computed: its name, source kind, sonar indices and reduction."""

    name: str
    kind: SourceKind
    indices: tuple[int, ...] = ()
    mean: bool = False
    value: float = 0.0          # the constant of a named input
    previous: str = ""          # the output fed back (PREVIOUS)


class Navigator:
    """A loop `Controller` driving the platform from sonar readings through a rule base.

    ``engine`` is the compiled rule base (board or float arithmetic), ``goal_xy`` the goal
    [m] in the frame of the estimate (the world frame: the dead reckoning starts from the
    known start pose). ``outcome`` stays None: whether the goal is reached or the platform
    collided is for the simulator, which knows the truth, to say. With ``drives=False`` the
    rule base need not have the navigator's outputs: the navigator then only computes rule
    inputs (`rule_inputs`, after setting ``readings`` and ``previous``), as a learner does.
    """

    def __init__(self, engine: Engine, goal_xy: tuple[float, float], *,
                 n_transducers: int = 24,
                 named_inputs: Mapping[str, float] | None = None,
                 drives: bool = True) -> None:
        self.engine = engine
        self.goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
        if not all(math.isfinite(v) for v in self.goal_xy):
            raise ParameterError(f"goal_xy: expected finite (x, y) [m], but got {goal_xy!r}")
        if n_transducers < 1:
            raise ParameterError(f"n_transducers: expected >= 1, but got {n_transducers}")
        self.n_transducers = n_transducers
        self.plan, problems = _input_plan(engine, n_transducers, dict(named_inputs or {}))
        problems = (_output_problems(engine) if drives else []) + problems
        if problems:
            rb = engine.rulebase
            where = f" ({rb.file})" if rb.file else ""
            raise ParameterError(f"rule base '{rb.name}'{where} cannot drive a navigator: "
                                 + "; ".join(problems))
        self._kind_plan = _kind_plan(self.plan)
        #: Named inputs' constants in place, the other places overwritten per inference.
        self._constants = [p.value if p.kind is SourceKind.NAMED else 0.0 for p in self.plan]
        #: Always None: the simulator, which knows the truth, judges goal and collision.
        self.outcome: None = None
        self.reset()

    def reset(self) -> None:
        """Forget every reading and the held command."""
        #: Latest range of each transducer [m]; NaN until it has reported.
        self.readings: list[float] = [math.nan] * self.n_transducers
        self._unread = set(range(self.n_transducers))
        self._fresh = False
        #: The body command held until the next inference (|V| [m/s], θ [rad], ψ̇ [rad/s]).
        self.command: Command = _ZERO
        #: Inferences run so far, the crisp inputs (engine input order) and the result of
        #: the last one.
        self.inferences = 0
        self.last_inputs: tuple[float, ...] = ()
        self.last_result: InferenceResult | None = None
        #: Output values (file units) of the last inference, for ``previous`` sources.
        self.previous: dict[str, float] = {
            o.name: o.default for o in self.engine.rulebase.outputs.values()}

    @property
    def ready(self) -> bool:
        """Whether every transducer has reported at least once."""
        return not self._unread

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        """Take new readings [m] of the transducers ``indices`` (one firing group)."""
        readings = self.readings
        for i, r in zip(indices, ranges_m, strict=True):
            readings[i] = float(r)
        if self._unread:
            self._unread.difference_update(indices)
        self._fresh = True

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> Command:
        """The body command for the estimate (x, y, ψ) at ``t_s``: a new one when readings
        arrived since the last call and the ring has reported in full, else the held one."""
        if self._fresh and not self._unread:
            self._fresh = False
            self._infer(x_m, y_m, psi_rad)
        return self.command

    def infer_at(self, readings_m: Sequence[float], x_m: float, y_m: float,
                 psi_rad: float) -> InferenceResult:
        """Run the rule base once on a full set of readings [m] and the estimate, as `act`
        does when new readings arrived (the held command and the ``previous`` outputs move
        on): the same arithmetic, for replaying a log."""
        if len(readings_m) != self.n_transducers:
            raise ParameterError(f"readings_m: expected {self.n_transducers} readings, but "
                                 f"got {len(readings_m)}")
        self.readings = [float(r) for r in readings_m]
        self._unread.clear()
        self._fresh = False
        self._infer(x_m, y_m, psi_rad)
        assert self.last_result is not None
        return self.last_result

    def rule_inputs(self, x_m: float, y_m: float, psi_rad: float) -> dict[str, float]:
        """The crisp rule inputs (file units: m, deg) for the estimate and current readings."""
        return dict(zip(self.engine.input_names, self._input_values(x_m, y_m, psi_rad),
                        strict=True))

    def _input_values(self, x_m: float, y_m: float, psi_rad: float) -> list[float]:
        # Per-inference code: the goal geometry once, then the inputs kind by kind from a
        # precompiled plan (no per-input dispatch), into a copy of the constants.
        readings = self.readings
        dx = self.goal_xy[0] - x_m
        dy = self.goal_xy[1] - y_m
        bearing_rad = math.remainder(math.atan2(dy, dx) - psi_rad, _TWO_PI)
        distance_m = math.hypot(dx, dy)
        mins, means, bearings, distances, ranges, frees, previous = self._kind_plan
        values = self._constants.copy()
        for k, pick in mins:
            values[k] = min(pick(readings))
        for k, pick, n in means:
            values[k] = sum(pick(readings)) / n
        if bearings:
            bearing_deg = math.degrees(bearing_rad)
            for k in bearings:
                values[k] = bearing_deg
        for k in distances:
            values[k] = distance_m
        if ranges or frees:
            range_m = self._range_toward(bearing_rad)
            for k in ranges:
                values[k] = range_m
            for k in frees:
                values[k] = range_m - distance_m
        if previous:
            fed_back = self.previous
            for k, name in previous:
                values[k] = fed_back[name]
        return values

    def _range_toward(self, bearing_rad: float) -> float:
        """Sonar range [m] along ``bearing_rad``: linear between the two neighbouring axes."""
        n = self.n_transducers
        u = (bearing_rad % _TWO_PI) * n / _TWO_PI     # in transducer steps from index 0
        below = math.floor(u)
        f = u - below
        r = self.readings
        return r[below % n] * (1.0 - f) + r[(below + 1) % n] * f

    def _infer(self, x_m: float, y_m: float, psi_rad: float) -> None:
        values = self._input_values(x_m, y_m, psi_rad)
        result = self.engine.infer_row(values)
        out = result.outputs
        self.command = (out["speed"], math.radians(out["heading"]),
                        math.radians(out["turn_rate"]))
        self.inferences += 1
        self.last_inputs = tuple(values)
        self.last_result = result
        self.previous = out


def _output_problems(engine: Engine) -> list[str]:
    names = engine.output_names
    missing = [n for n in NAVIGATOR_OUTPUTS if n not in names]
    if not missing:
        return []
    hints = "".join(did_you_mean(n, names) for n in missing)
    wanted = ", ".join(f"{n} [{u}]" for n, u in NAVIGATOR_OUTPUTS.items())
    return [f"missing output{'s' if len(missing) > 1 else ''} "
            f"{', '.join(repr(n) for n in missing)}{hints}; a navigator needs outputs "
            f"{wanted}, but the rule base has {', '.join(names) or 'none'}"]


def _input_plan(engine: Engine, n_transducers: int,
                named: dict[str, float]) -> tuple[tuple[InputPlan, ...], list[str]]:
    rb = engine.rulebase
    plan, problems = [], []
    for name in engine.input_names:
        source = rb.inputs[name].source
        kind = source.kind
        if kind is SourceKind.SONAR:
            bad = [i for i in source.sonar_indices if not 0 <= i < n_transducers]
            if bad or not source.sonar_indices:
                problems.append(f"input '{name}': sonar indices {list(source.sonar_indices)} "
                                f"must be 0..{n_transducers - 1} (and at least one)")
            plan.append(InputPlan(name, kind, tuple(source.sonar_indices),
                                  mean=source.reduce is Reduce.MEAN))
        elif kind is SourceKind.NAMED:
            if name not in named:
                problems.append(f"input '{name}' has no source (sonar, goal_bearing, ...) "
                                f"and no value in named_inputs")
                continue
            plan.append(InputPlan(name, kind, value=float(named.pop(name))))
        elif kind is SourceKind.PREVIOUS:
            out = source.previous or ""
            if out not in engine.output_names:
                problems.append(f"input '{name}': previous: unknown output '{out}'"
                                f"{did_you_mean(out, engine.output_names)} (outputs: "
                                f"{', '.join(engine.output_names)})")
            plan.append(InputPlan(name, kind, previous=out))
        elif kind in _CODES:
            plan.append(InputPlan(name, kind))
        else:
            problems.append(f"input '{name}': source '{kind.value}' is not one a navigator "
                            f"can supply")
    problems += [f"named_inputs: unknown input '{k}'{did_you_mean(k, engine.input_names)}"
                 for k in named]
    return tuple(plan), problems


def _kind_plan(plan: Sequence[InputPlan]) -> _KindPlan:
    """The per-inference form of the plan: the input positions of each source kind."""
    mins, means = [], []
    by_code: dict[int, list[int]] = {code: [] for code in (_BEARING, _DISTANCE, _RANGE, _FREE)}
    previous = []
    for k, p in enumerate(plan):
        if p.kind is SourceKind.SONAR:
            idx = p.indices
            pick = operator.itemgetter(*idx) if len(idx) > 1 else _one(idx[0])
            if p.mean:
                means.append((k, pick, len(idx)))
            else:
                mins.append((k, pick))
        elif p.kind is SourceKind.PREVIOUS:
            previous.append((k, p.previous))
        elif p.kind is not SourceKind.NAMED:
            by_code[_CODES[p.kind]].append(k)
    return (tuple(mins), tuple(means), tuple(by_code[_BEARING]), tuple(by_code[_DISTANCE]),
            tuple(by_code[_RANGE]), tuple(by_code[_FREE]), tuple(previous))


def _one(index: int) -> Callable[[list[float]], Sequence[float]]:
    """A picker of one reading, as a 1-tuple (itemgetter of one index gives a scalar)."""
    def pick(readings: list[float]) -> Sequence[float]:
        return (readings[index],)
    return pick


def sonar_column(index: int) -> str:
    """The name of transducer ``index``'s reading column in logs and CSV files."""
    return f"sonar_{index:02d}_m"


def sonar_inputs(rulebase: RuleBase, readings: Mapping[int, npt.ArrayLike]
                 ) -> dict[str, npt.NDArray[np.float64]]:
    """The sonar-sourced inputs of ``rulebase`` from reading columns [m] by transducer
    (min or mean of the indices, as the navigator reduces them); inputs whose transducers
    are not all given are left out."""
    out: dict[str, npt.NDArray[np.float64]] = {}
    for name, var in rulebase.inputs.items():
        src = var.source
        if src.kind is not SourceKind.SONAR or not src.sonar_indices or \
                any(i not in readings for i in src.sonar_indices):
            continue
        block = np.vstack([np.asarray(readings[i], dtype=np.float64) for i in src.sonar_indices])
        out[name] = block.mean(axis=0) if src.reduce is Reduce.MEAN else block.min(axis=0)
    return out
