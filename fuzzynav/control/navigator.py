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
- ``goal_free``: the distance of the ``goal_range`` echo from the platform's centre
  (``goal_range`` + the ring radius: the transducers sit 0.30 m out) minus the goal
  distance, also from the centre [m] (> 0: no echo nearer than the goal along its bearing);
- ``travel_range``: how far the footprint circle can move straight along the direction of
  travel (the ``heading`` of the previous inference, the held command) and every direction
  within 10 deg of it before touching an echo, each reading an echo anywhere on its cone's
  arc less what the neighbouring cones saw free (the sharp arcs,
  `fuzzynav.control.sensed.echo_arcs`) [m], the near echoes (< 0.8 m) of the last 2 s
  counted too, placed by the estimate (`fuzzynav.control.sensed.travel_range`,
  `EchoMemory`);
  When the rule base also uses the sub-goal, the free travel along the sub-goal's bearing
  counts too (the smaller of the two): the way the next command will mostly go;
- ``subgoal_bearing``, ``subgoal_distance``: the direction in the platform frame [deg] and
  the distance [m] of the sub-goal the navigator's decision-making module chooses on the
  occupancy grid it builds from its own readings and the estimate
  (`fuzzynav.control.deliberate`, `fuzzynav.control.localmap`); made only for a rule base
  that uses them;
- ``goal_gap``: the goal distance minus the best (smallest) so far [m], >= 0;
- ``stall_time``: the time since the goal distance last improved by 0.25 m on the distance
  at the previous improvement [s] (both memories restart when the goal changes);
- ``previous: OUTPUT``: that output's crisp value (file units) at the previous inference,
  its declared default before the first: a memory, so rules can hold a state;
- no source (a *named* input): a constant given as ``named_inputs={name: value}``.

**Outputs, by name** (the navigator convention; every navigation rule base has all three):

- ``speed``: |V| [m/s], the speed of travel;
- ``heading``: θ [deg], the direction of travel in the platform frame (0 = +x, CCW
  positive). An output declared ``relative_to: goal_bearing`` is already the goal
  bearing plus the centroid (the engine adds it), i.e. an absolute direction in the
  platform frame;
- ``turn_rate``: ψ̇ [deg/s], counter-clockwise positive;
- ``speed_limit`` (optional) [m/s]: the commanded speed is min(speed, max(speed_limit, 0)):
  a safety behaviour's bound that dominates every other rule, and a stop that is a stop
  (a centroid below 0 gives exactly 0, which a centroid on [0, v] never reaches).

**Timing.** The engine runs once per new batch of readings (the sonar rate: one group of
transducers per ping) and the command is held in between, as on the board. Until every
transducer has reported once the platform is held still (command zero): it knows nothing
of its surroundings yet.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from fuzzynav.control.deliberate import Deliberation
from fuzzynav.control.localmap import SharpArcs
from fuzzynav.control.protocol import ControllerSettings, navigator_geometry
from fuzzynav.control.sensed import (
    EchoMemory,
    Progress,
    SweptPoints,
    TravelGeometry,
    echo_arcs,
    echo_arcs_update,
    echo_points,
)
from fuzzynav.control.sources import (
    GAP,
    NAVIGATOR_OUTPUTS,
    STALL,
    SUB_BEARING,
    SUB_DISTANCE,
    TRAVEL,
    InputPlan,
    input_plan,
    kind_plan,
    output_problems,
    sonar_column,
    sonar_inputs,
)
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.engine import Engine, InferenceResult
from fuzzynav.fuzzy.model import SourceKind

__all__ = ["NAVIGATOR_OUTPUTS", "InputPlan", "Navigator", "sonar_column", "sonar_inputs"]

Command = tuple[float, float, float]
_ZERO: Command = (0.0, 0.0, 0.0)
_TWO_PI = 2.0 * math.pi
_BLOCKED_M = 0.1   # [m] free travel toward the sub-goal below which the planner replans
_DETOUR_FREE_M = 0.3  # [m] free travel a detour from a blocked sub-goal needs
#: Detours tried from a blocked sub-goal's bearing, nearest first, left before right [rad].
_DETOURS_RAD = (*(math.radians(s * a) for a in (20, 40, 60, 90, 120, 150) for s in (1, -1)),
                math.pi)



class Navigator:
    """A loop `Controller` driving the platform from sonar readings through a rule base.

    ``engine`` is the compiled rule base (board or float arithmetic), ``goal_xy`` the goal
    [m] in the frame of the estimate (the world frame: the dead reckoning starts from the
    known start pose). ``outcome`` stays None: whether the goal is reached or the platform
    collided is for the simulator, which knows the truth, to say. With ``drives=False`` the
    rule base need not have the navigator's outputs: the navigator then only computes rule
    inputs (`rule_inputs`, after setting ``readings`` and ``previous``), as a learner does.
    ``ring_radius_m``, ``half_cone_deg`` and ``footprint_radius_m`` are the geometry of
    ``goal_free`` and ``travel_range`` (the sonar ring's and the footprint the simulator
    judges).
    """

    @classmethod
    def for_settings(cls, engine: Engine, goal_xy: tuple[float, float],
                     settings: ControllerSettings) -> Navigator:
        """A navigator with the run's sonar and footprint geometry (a `RunConfig`): the one
        construction every runner shares, so each sees the same ``travel_range``."""
        g = navigator_geometry(settings)
        return cls(engine, goal_xy, n_transducers=settings.sonar.n_transducers,
                   ring_radius_m=g["ring_radius_m"], half_cone_deg=g["half_cone_deg"],
                   footprint_radius_m=g["footprint_radius_m"], max_range_m=g["max_range_m"])

    def __init__(self, engine: Engine, goal_xy: tuple[float, float], *,
                 n_transducers: int = 24,
                 named_inputs: Mapping[str, float] | None = None,
                 drives: bool = True,
                 ring_radius_m: float = 0.30, half_cone_deg: float = 15.0,
                 footprint_radius_m: float = 0.45, max_range_m: float = 10.7) -> None:
        self.engine = engine
        self.goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
        if not all(math.isfinite(v) for v in self.goal_xy):
            raise ParameterError(f"goal_xy: expected finite (x, y) [m], but got {goal_xy!r}")
        if n_transducers < 1:
            raise ParameterError(f"n_transducers: expected >= 1, but got {n_transducers}")
        self.n_transducers = n_transducers
        self.plan, problems = input_plan(engine, n_transducers, dict(named_inputs or {}))
        problems = (output_problems(engine) if drives else []) + problems
        if problems:
            rb = engine.rulebase
            where = f" ({rb.file})" if rb.file else ""
            raise ParameterError(f"rule base '{rb.name}'{where} cannot drive a navigator: "
                                 + "; ".join(problems))
        self._kind_plan = kind_plan(self.plan)
        self.ring_radius_m = float(ring_radius_m)
        self._travel = TravelGeometry(n_transducers, ring_radius_m=self.ring_radius_m,
                                      half_cone_rad=math.radians(half_cone_deg),
                                      footprint_radius_m=float(footprint_radius_m),
                                      sharp=True)
        self._limited = "speed_limit" in engine.output_names
        kinds = {p.kind for p in self.plan}
        self._echoes_used = SourceKind.TRAVEL_RANGE in kinds
        self._mapped = bool(kinds & {SourceKind.SUBGOAL_BEARING, SourceKind.SUBGOAL_DISTANCE})
        self._remember = self._echoes_used or self._mapped
        self._footprint_radius_m = float(footprint_radius_m)
        self._max_range_m = float(max_range_m)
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
        self._arcs: tuple[tuple[float, ...], SharpArcs] | None = None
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
        #: Progress memory (goal_gap, stall_time) and the goal it is for.
        self.progress = Progress()
        self._progress_goal = self.goal_xy
        self.echoes = EchoMemory(self._travel)
        self._arrived: list[tuple[Sequence[int], list[float]]] = []
        #: The sonar map and sub-goal planner (made only for a rule base that uses them).
        self.deliberation = Deliberation(
            n_transducers=self.n_transducers, ring_radius_m=self.ring_radius_m,
            footprint_radius_m=self._footprint_radius_m,
            max_range_m=self._max_range_m) if self._mapped else None

    @property
    def ready(self) -> bool:
        """Whether every transducer has reported at least once."""
        return not self._unread

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        """Take new readings [m] of the transducers ``indices`` (one firing group)."""
        readings = self.readings
        for i, r in zip(indices, ranges_m, strict=True):
            readings[i] = float(r)
        if self._remember:
            self._arrived.append((indices, [float(r) for r in ranges_m]))
        if self._unread:
            self._unread.difference_update(indices)
        self._fresh = True

    @property
    def news(self) -> bool:
        """Whether readings came since the last `due` (else `due` has nothing to do and
        changes nothing: a lockstep batch asks this first, as `act` does)."""
        return self._fresh or bool(self._arrived)

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> Command:
        """The body command for the estimate (x, y, ψ) at ``t_s``: a new one when readings
        arrived since the last call and the ring has reported in full, else the held one."""
        if not (self._arrived or self._fresh):  # most steps: hold the command
            return self.command
        values = self.due(t_s, x_m, y_m, psi_rad)
        if values is not None:
            result = self.engine.infer_row(values)
            self.take(values, result.outputs, result)
        return self.command

    def due(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> list[float] | None:
        """The first half of `act`: place the readings that arrived, and the rule inputs
        (engine order) when an inference is due now, else None. A lockstep batch infers
        the due rows of many navigators at once, then hands each its row (`take`)."""
        if self._arrived:  # placed by the estimate now (at most one loop period late)
            for indices, ranges in self._arrived:
                self._remember_batch(t_s, (x_m, y_m, psi_rad), indices, ranges)
            self._arrived.clear()
        if self._fresh and not self._unread:
            self._fresh = False
            return self._input_values(t_s, x_m, y_m, psi_rad)
        return None

    def drop_arrived(self) -> None:
        """Forget the readings that arrived since the last `due`, unplaced: a step whose
        command comes from outside (`fuzzynav.sim.lockstep`, a policy's) asks no inference."""
        self._arrived.clear()

    def infer_at(self, readings_m: Sequence[float], x_m: float, y_m: float,
                 psi_rad: float, t_s: float = 0.0) -> InferenceResult:
        """Run the rule base once on a full set of readings [m] and the estimate at ``t_s``,
        as `act` does when new readings arrived (the held command, the ``previous`` outputs
        and the memories move on): the same arithmetic, for replaying a log."""
        if len(readings_m) != self.n_transducers:
            raise ParameterError(f"readings_m: expected {self.n_transducers} readings, but "
                                 f"got {len(readings_m)}")
        self.readings = [float(r) for r in readings_m]
        if self._remember:
            self._remember_batch(t_s, (x_m, y_m, psi_rad), range(self.n_transducers),
                                 self.readings)
        self._unread.clear()
        self._fresh = False
        self._infer(t_s, x_m, y_m, psi_rad)
        assert self.last_result is not None
        return self.last_result

    def _sharp_arcs(self) -> SharpArcs:
        """`echo_arcs` of the current readings, computed once until new readings come (and
        then only the rows the new readings change)."""
        key = tuple(self.readings)    # readings may also be set directly (learners)
        if self._arcs is None:
            self._arcs = (key, echo_arcs(key, self._travel))
        elif self._arcs[0] != key:
            self._arcs = (key, echo_arcs_update(key, self._travel, *self._arcs))
        return self._arcs[1]

    def _remember_batch(self, t_s: float, pose: tuple[float, float, float],
                        indices: Sequence[int], ranges: Sequence[float]) -> None:
        if self._echoes_used:
            self.echoes.add(t_s, pose, indices, ranges, self.readings,
                            arcs=self._sharp_arcs())
        if self.deliberation is not None:
            self.deliberation.add(pose, self.goal_xy, indices, ranges, self._sharp_arcs())

    def rule_inputs(self, x_m: float, y_m: float, psi_rad: float,
                    t_s: float = 0.0) -> dict[str, float]:
        """The crisp rule inputs (file units: m, deg) for the estimate and current readings
        (this updates the progress memory as an inference at ``t_s`` would)."""
        return dict(zip(self.engine.input_names,
                        self._input_values(t_s, x_m, y_m, psi_rad), strict=True))

    def _input_values(self, t_s: float, x_m: float, y_m: float,
                      psi_rad: float) -> list[float]:
        # Per-inference code: the goal geometry once, then the inputs kind by kind from a
        # precompiled plan (no per-input dispatch), into a copy of the constants.
        readings = self.readings
        dx = self.goal_xy[0] - x_m
        dy = self.goal_xy[1] - y_m
        bearing_rad = math.remainder(math.atan2(dy, dx) - psi_rad, _TWO_PI)
        distance_m = math.hypot(dx, dy)
        mins, means, bearings, distances, ranges, frees, previous, sensed = self._kind_plan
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
                values[k] = range_m + self.ring_radius_m - distance_m
        if previous:
            fed_back = self.previous
            for k, name in previous:
                values[k] = fed_back[name]
        if sensed:
            self._sensed(values, sensed, t_s, distance_m, (x_m, y_m, psi_rad))
        return values

    def _sensed(self, values: list[float], sensed: Sequence[tuple[int, int]], t_s: float,
                distance_m: float, pose: tuple[float, float, float]) -> None:
        """Fill in travel_range, goal_gap, stall_time and the sub-goal's bearing and
        distance (the memories and the plan updated once)."""
        if self._progress_goal != self.goal_xy:
            self.progress = Progress()
            self._progress_goal = self.goal_xy
        progress = self.progress
        progress.update(t_s, distance_m)
        px, py = echo_points(self.readings, self._travel, self._sharp_arcs())
        if self._echoes_used:   # the echo points and the remembered ones, prepared once
            mx, my = self.echoes.point_arrays(t_s, pose)
            px, py = np.concatenate((px, mx)), np.concatenate((py, my))
        swept = SweptPoints(px, py, self._travel)
        sub, toward = (0.0, 0.0), math.inf
        if self.deliberation is not None:
            sub, toward = self._free_subgoal(t_s, pose, swept)
        travel = math.nan
        for k, code in sensed:
            if code == TRAVEL:
                if math.isnan(travel):
                    heading_rad = math.radians(self.previous.get("heading", 0.0))
                    travel = min(float(swept.travel([heading_rad])[0]), toward)
                values[k] = travel
            elif code == GAP:
                values[k] = progress.gap_m
            elif code == STALL:
                values[k] = progress.stall_s
            elif code == SUB_BEARING:
                values[k] = math.degrees(sub[0])
            elif code == SUB_DISTANCE:
                values[k] = sub[1]

    def _free_subgoal(self, t_s: float, pose: tuple[float, float, float],
                      swept: SweptPoints) -> tuple[tuple[float, float], float]:
        """The sub-goal (bearing [rad], distance [m]) and the free travel toward it. When
        the footprint cannot move toward the planned one (an echo the map has not yet
        made an obstacle, a corner the route cuts), the decision-making module turns it
        by the least of `_DETOURS_RAD` whose way is free (else the freest), and plans
        anew."""
        assert self.deliberation is not None
        bearing, distance = self.deliberation.subgoal(t_s, pose, self.goal_xy)
        toward = float(swept.travel([bearing])[0])
        if toward >= _BLOCKED_M:
            return (bearing, distance), toward
        self.deliberation.blocked_ahead(t_s, (pose[0], pose[1]))
        best, best_free = bearing, toward
        tried = [bearing + detour for detour in _DETOURS_RAD]
        for direction, free in zip(tried, swept.travel(tried).tolist(), strict=True):
            if free >= _DETOUR_FREE_M:
                return (math.remainder(direction, _TWO_PI), distance), free
            if free > best_free:
                best, best_free = direction, free
        return (math.remainder(best, _TWO_PI), distance), best_free

    def _range_toward(self, bearing_rad: float) -> float:
        """Sonar range [m] along ``bearing_rad``: linear between the two neighbouring axes."""
        n = self.n_transducers
        u = (bearing_rad % _TWO_PI) * n / _TWO_PI     # in transducer steps from index 0
        below = math.floor(u)
        f = u - below
        r = self.readings
        return r[below % n] * (1.0 - f) + r[(below + 1) % n] * f

    def _infer(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> None:
        values = self._input_values(t_s, x_m, y_m, psi_rad)
        result = self.engine.infer_row(values)
        self.take(values, result.outputs, result)

    def take(self, values: list[float], out: dict[str, float],
             result: InferenceResult | None) -> None:
        """The second half of `act`: the command from an inference's outputs ``out`` on
        the inputs ``values`` (``result``: the whole inference, None from a batch)."""
        speed = out["speed"]
        if self._limited:
            speed = min(speed, max(out["speed_limit"], 0.0))
        self.command = (max(speed, 0.0), math.radians(out["heading"]),
                        math.radians(out["turn_rate"]))
        self.inferences += 1
        self.last_inputs = tuple(values)
        self.last_result = result
        self.previous = out
