"""The sweep file: YAML → a validated :class:`Sweep`.

The file is composed with PyYAML's node API, which keeps the line of every key and value, so
each error names the file, the line (1-based) and the field (a dotted path such as
``push.impulse_Ns``). Units are SI; the only degrees are in keys ending ``_deg`` (directions as
a person types them), converted to radians here.

Format (every key optional but ``scenario``)::

    scenario: scenarios/step_over.yaml  # relative to the FMU's resources/, or absolute
    robot: scenarios/robots/g1.yaml     # a URDF robot: the FMU must be its RobotDcm (absent:
                                        # TORO, MultiContactDcm.fmu)
    planner_seed: -1                    # the FMU's `seed`; -1: the scenario's own
    stop_time_s: 8.5                    # default: each case's plan + 1 s, as `mcdcm run`
    control_period_s: 0.001             # default: the FMU's `controlPeriod` start value
    push:                               # a grid: every combination is a case
      impulse_Ns: [10, 20, 30]          # N·s; a number, a list or {from, to, count}
      direction_deg: {from: 0, to: 337.5, count: 16}  # degrees from +x towards +y
      onset_s: [0.15, 2.0]              # s
      duration_s: 0.1                   # s; the force is impulse / duration
    model:                              # plant-only model errors: a number or {uniform: [lo, hi]}
      friction: {uniform: [0.3, 0.8]}   # Coulomb mu of every contact, (0, 2]
      mass_scale: {uniform: [0.9, 1.1]} # every body's mass and inertia, [0.5, 2]
      com_offset_m: {uniform: [-0.02, 0.02]}  # torso CoM shift (m) per axis, or {x:, y:, z:}
    samples: 500                        # random draws (each crossed with the push grid)
    sample_seed: 15                     # numpy default_rng seed of the draws
    calibrate: false                    # the FMU's `calibrate`: 4 s of standing calibration
                                        # before the plan (push onsets stay run times)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Tuple, Union

import yaml
from yaml.constructor import SafeConstructor
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

# The FMU's allowed ranges (the interface of issue 15), checked here so that a bad file fails
# before any case runs.
FRICTION_RANGE = (0.0, 2.0)  # (lo, hi]
MASS_SCALE_RANGE = (0.5, 2.0)  # [lo, hi]
COM_OFFSET_MAX_M = 0.1  # |component| <= this
PUSH_FORCE_MAX_N = 1e4  # |force component| <= this (impulse / duration)
CONTROL_PERIOD_MAX_S = 0.01


class SweepError(Exception):
    """A sweep file that cannot be used: the file, the 1-based line, the field and why."""

    def __init__(self, file: str, line: int, field: str, message: str):
        self.file = file
        self.line = line
        self.field = field
        self.message = message
        super().__init__(f"{file}:{line}: {field}: {message}")


@dataclass(frozen=True)
class Uniform:
    """A uniform distribution U(lo, hi) of one model parameter."""

    lo: float
    hi: float


Law = Union[float, Uniform]


@dataclass(frozen=True)
class PushGrid:
    """The push grid: impulses (N·s), directions (rad, from +x towards +y in the horizontal
    plane), onsets (s) and durations (s); every combination is a case."""

    impulse_Ns: Tuple[float, ...]
    direction_rad: Tuple[float, ...]
    onset_s: Tuple[float, ...]
    duration_s: Tuple[float, ...]


@dataclass(frozen=True)
class Sweep:
    """A validated sweep file."""

    path: str
    text: str
    scenario: str
    robot: Optional[str]
    robot_line: int
    planner_seed: Optional[int]
    stop_time_s: Optional[float]
    control_period_s: Optional[float]
    push: Optional[PushGrid]
    friction: Optional[Law]
    mass_scale: Optional[Law]
    com_offset_m: Tuple[Optional[Law], Optional[Law], Optional[Law]]
    samples: int
    sample_seed: Optional[int]
    calibrate: bool = False

    def has_random(self) -> bool:
        laws = (self.friction, self.mass_scale) + tuple(self.com_offset_m)
        return any(isinstance(v, Uniform) for v in laws)


_TOP_KEYS = (
    "scenario",
    "robot",
    "planner_seed",
    "stop_time_s",
    "control_period_s",
    "push",
    "model",
    "samples",
    "sample_seed",
    "calibrate",
)
_PUSH_KEYS = ("impulse_Ns", "direction_deg", "onset_s", "duration_s")
_MODEL_KEYS = ("friction", "mass_scale", "com_offset_m")


class _Reader:
    """Reads typed values out of composed YAML nodes, raising SweepError with the node's line."""

    def __init__(self, file: str):
        self.file = file
        self._constructor = SafeConstructor()

    def fail(self, node: Node, field: str, message: str) -> SweepError:
        return SweepError(self.file, node.start_mark.line + 1, field, message)

    def scalar(self, node: Node, field: str):
        if not isinstance(node, ScalarNode):
            raise self.fail(node, field, f"expected a single value, got a {_kind(node)}")
        return self._constructor.construct_object(node, deep=True)

    def mapping(self, node: Node, field: str, keys) -> dict:
        """The mapping's entries {key: (key node, value node)}; unknown keys are errors."""
        if not isinstance(node, MappingNode):
            raise self.fail(node, field, f"expected a mapping, got a {_kind(node)}")
        out = {}
        for knode, vnode in node.value:
            key = self.scalar(knode, field or "(top level)")
            name = f"{field}.{key}" if field else str(key)
            if key not in keys:
                raise self.fail(knode, name, f"unknown key (known: {', '.join(keys)})")
            if key in out:
                raise self.fail(knode, name, "given twice")
            out[key] = (knode, vnode)
        return out

    def number(self, node: Node, field: str) -> float:
        v = self.scalar(node, field)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(node, field, f"expected a number, got {v!r}")
        v = float(v)
        if not math.isfinite(v):
            raise self.fail(node, field, f"expected a finite number, got {v}")
        return v

    def integer(self, node: Node, field: str) -> int:
        v = self.scalar(node, field)
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(node, field, f"expected an integer, got {v!r}")
        return v

    def string(self, node: Node, field: str) -> str:
        v = self.scalar(node, field)
        if not isinstance(v, str) or not v:
            raise self.fail(node, field, f"expected a non-empty string, got {v!r}")
        return v

    def values(self, node: Node, field: str) -> Tuple[Tuple[float, ...], Node]:
        """A grid axis: a number, a non-empty list of numbers or {from, to, count} (count
        values from `from` to `to` inclusive, evenly spaced)."""
        if isinstance(node, SequenceNode):
            if not node.value:
                raise self.fail(node, field, "expected at least one value, got an empty list")
            return tuple(self.number(n, f"{field}[{i}]") for i, n in enumerate(node.value)), node
        if isinstance(node, MappingNode):
            m = self.mapping(node, field, ("from", "to", "count"))
            for k in ("from", "to", "count"):
                if k not in m:
                    raise self.fail(node, f"{field}.{k}", "missing (a range needs from, to and count)")
            a = self.number(m["from"][1], f"{field}.from")
            b = self.number(m["to"][1], f"{field}.to")
            n = self.integer(m["count"][1], f"{field}.count")
            if n < 1:
                raise self.fail(m["count"][1], f"{field}.count", f"expected at least 1, got {n}")
            if n == 1:
                if a != b:
                    raise self.fail(node, field, "count 1 needs from == to")
                return (a,), node
            return tuple(a + (b - a) * i / (n - 1) for i in range(n)), node
        return (self.number(node, field),), node

    def law(self, node: Node, field: str) -> Law:
        """A model parameter: a number or {uniform: [lo, hi]}."""
        if isinstance(node, MappingNode):
            m = self.mapping(node, field, ("uniform",))
            if "uniform" not in m:
                raise self.fail(node, f"{field}.uniform", "missing")
            seq = m["uniform"][1]
            name = f"{field}.uniform"
            if not isinstance(seq, SequenceNode) or len(seq.value) != 2:
                raise self.fail(seq, name, "expected [lo, hi]")
            lo = self.number(seq.value[0], f"{name}[0]")
            hi = self.number(seq.value[1], f"{name}[1]")
            if lo > hi:
                raise self.fail(seq, name, f"lo {lo} > hi {hi}")
            return Uniform(lo, hi)
        return self.number(node, field)


def _kind(node: Node) -> str:
    return {MappingNode: "mapping", SequenceNode: "list", ScalarNode: "value"}.get(type(node), "node")


def _check_law(r: _Reader, node: Node, field: str, law: Law, ok, allowed: str) -> None:
    for v in (law.lo, law.hi) if isinstance(law, Uniform) else (law,):
        if not ok(v):
            raise r.fail(node, field, f"{v} is out of range: allowed {allowed}")


def parse_sweep(text: str, file: str = "<sweep>") -> Sweep:
    """Parses and validates the text of a sweep file; `file` names it in errors."""
    r = _Reader(file)
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark is not None else 1
        raise SweepError(file, line, "(syntax)", str(e).replace("\n", " ")) from None
    if root is None:
        raise SweepError(file, 1, "scenario", "the file is empty; `scenario` is required")
    top = r.mapping(root, "", _TOP_KEYS)
    if "scenario" not in top:
        raise r.fail(root, "scenario", "missing (the scenario file, relative to the FMU's resources/)")
    scenario = r.string(top["scenario"][1], "scenario")
    robot, robot_line = None, 0
    if "robot" in top:
        robot = r.string(top["robot"][1], "robot")
        robot_line = top["robot"][1].start_mark.line + 1

    planner_seed = None
    if "planner_seed" in top:
        planner_seed = r.integer(top["planner_seed"][1], "planner_seed")
        if planner_seed < -1 or planner_seed > 2**31 - 1:
            raise r.fail(top["planner_seed"][1], "planner_seed", f"{planner_seed} is out of range: -1 or [0, 2^31 - 1]")

    stop_time_s = None
    if "stop_time_s" in top:
        stop_time_s = r.number(top["stop_time_s"][1], "stop_time_s")
        if stop_time_s <= 0:
            raise r.fail(top["stop_time_s"][1], "stop_time_s", f"{stop_time_s} s: expected > 0")

    control_period_s = None
    if "control_period_s" in top:
        node = top["control_period_s"][1]
        control_period_s = r.number(node, "control_period_s")
        if not 0 < control_period_s <= CONTROL_PERIOD_MAX_S:
            raise r.fail(node, "control_period_s", f"{control_period_s} s is out of range: allowed (0, {CONTROL_PERIOD_MAX_S}] s")

    push = None
    if "push" in top:
        pnode = top["push"][1]
        p = r.mapping(pnode, "push", _PUSH_KEYS)
        for k in _PUSH_KEYS:
            if k not in p:
                raise r.fail(pnode, f"push.{k}", "missing (a push grid needs impulse_Ns, direction_deg, onset_s and duration_s)")
        impulse, inode = r.values(p["impulse_Ns"][1], "push.impulse_Ns")
        direction_deg, _ = r.values(p["direction_deg"][1], "push.direction_deg")
        onset, onode = r.values(p["onset_s"][1], "push.onset_s")
        duration, dnode = r.values(p["duration_s"][1], "push.duration_s")
        for v in impulse:
            if v < 0:
                raise r.fail(inode, "push.impulse_Ns", f"{v} N·s: expected >= 0")
        for v in onset:
            if v < 0:
                raise r.fail(onode, "push.onset_s", f"{v} s: expected >= 0")
            if stop_time_s is not None and v >= stop_time_s:
                raise r.fail(onode, "push.onset_s", f"{v} s is not before stop_time_s {stop_time_s} s")
        for v in duration:
            if v <= 0:
                raise r.fail(dnode, "push.duration_s", f"{v} s: expected > 0")
        force = max(impulse) / min(duration)
        if force > PUSH_FORCE_MAX_N:
            raise r.fail(inode, "push.impulse_Ns", f"the force impulse / duration reaches {force:g} N: the FMU allows at most {PUSH_FORCE_MAX_N:g} N")
        push = PushGrid(
            impulse_Ns=impulse,
            direction_rad=tuple(math.radians(d) for d in direction_deg),
            onset_s=onset,
            duration_s=duration,
        )

    friction = mass_scale = None
    com: list = [None, None, None]
    if "model" in top:
        m = r.mapping(top["model"][1], "model", _MODEL_KEYS)
        if "friction" in m:
            node = m["friction"][1]
            friction = r.law(node, "model.friction")
            lo, hi = FRICTION_RANGE
            _check_law(r, node, "model.friction", friction, lambda v: lo < v <= hi, f"({lo}, {hi}]")
        if "mass_scale" in m:
            node = m["mass_scale"][1]
            mass_scale = r.law(node, "model.mass_scale")
            lo, hi = MASS_SCALE_RANGE
            _check_law(r, node, "model.mass_scale", mass_scale, lambda v: lo <= v <= hi, f"[{lo}, {hi}]")
        if "com_offset_m" in m:
            node = m["com_offset_m"][1]
            field = "model.com_offset_m"
            is_axes = isinstance(node, MappingNode) and any(
                isinstance(k, ScalarNode) and k.value in ("x", "y", "z") for k, _ in node.value
            )
            if is_axes:
                axes = r.mapping(node, field, ("x", "y", "z"))
                for i, a in enumerate("xyz"):
                    if a in axes:
                        com[i] = (r.law(axes[a][1], f"{field}.{a}"), axes[a][1], f"{field}.{a}")
            else:
                law = r.law(node, field)
                com = [(law, node, field)] * 3
            for i, entry in enumerate(com):
                if entry is not None:
                    law, lnode, lfield = entry
                    _check_law(r, lnode, lfield, law, lambda v: abs(v) <= COM_OFFSET_MAX_M, f"[-{COM_OFFSET_MAX_M}, {COM_OFFSET_MAX_M}] m")
                    com[i] = law

    samples = 1
    if "samples" in top:
        node = top["samples"][1]
        samples = r.integer(node, "samples")
        if not 1 <= samples <= 10_000_000:
            raise r.fail(node, "samples", f"{samples} is out of range: allowed [1, 10000000]")
    sample_seed = None
    if "sample_seed" in top:
        node = top["sample_seed"][1]
        sample_seed = r.integer(node, "sample_seed")
        if sample_seed < 0:
            raise r.fail(node, "sample_seed", f"{sample_seed}: expected >= 0")

    calibrate = False
    if "calibrate" in top:
        node = top["calibrate"][1]
        calibrate = r.scalar(node, "calibrate")
        if not isinstance(calibrate, bool):
            raise r.fail(node, "calibrate", f"expected true or false, got {calibrate!r}")

    sweep = Sweep(
        path=file,
        text=text,
        scenario=scenario,
        robot=robot,
        robot_line=robot_line,
        planner_seed=planner_seed,
        stop_time_s=stop_time_s,
        control_period_s=control_period_s,
        push=push,
        friction=friction,
        mass_scale=mass_scale,
        com_offset_m=(com[0], com[1], com[2]),
        samples=samples,
        sample_seed=sample_seed,
        calibrate=calibrate,
    )
    if sweep.has_random() and sample_seed is None:
        raise r.fail(top["model"][0], "sample_seed", "missing: random model parameters need a seed")
    if samples > 1 and not sweep.has_random():
        raise r.fail(top["samples"][1], "samples", f"{samples} samples but no `uniform` model parameter to draw")
    return sweep


def load_sweep(path: Union[str, Path]) -> Sweep:
    """Reads and validates a sweep file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise SweepError(str(p), 0, "(file)", f"cannot read: {e.strerror or e}") from None
    return parse_sweep(text, str(p))
