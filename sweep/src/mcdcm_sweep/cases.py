"""Expansion of a sweep into cases: the push grid crossed with the seeded random draws.

For sample s in 0..samples−1 (outermost), onset, duration, direction and impulse (innermost),
one :class:`Case`. The draws come from ``numpy.random.default_rng(sample_seed)``, one array of
``samples`` values per uniform parameter in the fixed order friction, mass scale, CoM offset x,
y, z; a parameter given as a number takes that value in every case; one not given is left at
the FMU's start value (NaN here). So the same file and seed give the same cases bit for bit.

A case's ``case_id`` is ``c<index, 6 digits>-<10 hex digits>``, the hex digits the start of the
SHA-256 of its parameters written exactly (``float.hex``): stable for a file, sorted as the
cases are, and different whenever a parameter differs.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass, fields
from typing import List

import numpy as np

from .sweepfile import Sweep, Uniform

NAN = float("nan")


@dataclass(frozen=True)
class Case:
    """One closed-loop run. NaN: not set (the FMU's start value, or no push)."""

    index: int
    case_id: str
    scenario: str
    planner_seed: int  # -1: the scenario's own
    stop_time_s: float  # NaN: `mcdcm run`'s, the case's plan + 1 s (>= 5 s after a push)
    control_period_s: float  # NaN: the FMU's start value
    sample: int
    push_impulse_Ns: float  # N·s; NaN: no push
    push_direction_rad: float  # rad, from +x towards +y, horizontal
    push_onset_s: float  # s
    push_duration_s: float  # s
    friction: float  # Coulomb mu of every contact of the plant
    mass_scale: float  # scale of every body's mass and inertia
    com_offset_x_m: float  # torso CoM shift in the torso frame (m)
    com_offset_y_m: float
    com_offset_z_m: float
    calibrate: bool = False  # the FMU's `calibrate`: the standing calibration before the plan

    def has_push(self) -> bool:
        return math.isfinite(self.push_impulse_Ns)

    def params(self) -> dict:
        return asdict(self)


PARAM_FIELDS = [f.name for f in fields(Case)]


def _exact(v) -> str:
    return float(v).hex() if isinstance(v, float) else repr(v)


def case_id(index: int, params: dict) -> str:
    """The stable id of a case with the parameters `params` (without index and case_id);
    ``calibrate`` false is left out, so the ids of sweeps without it are those they had."""
    params = {k: v for k, v in params.items() if not (k == "calibrate" and v is False)}
    text = ";".join(f"{k}={_exact(params[k])}" for k in sorted(params))
    return f"c{index:06d}-{hashlib.sha256(text.encode()).hexdigest()[:10]}"


def make_case(index: int, **params) -> Case:
    """A case from its parameters (missing ones NaN / defaults), with its id."""
    full = {
        "scenario": "scenarios/step_over.yaml",
        "planner_seed": -1,
        "stop_time_s": NAN,
        "control_period_s": NAN,
        "sample": 0,
        "push_impulse_Ns": NAN,
        "push_direction_rad": NAN,
        "push_onset_s": NAN,
        "push_duration_s": NAN,
        "friction": NAN,
        "mass_scale": NAN,
        "com_offset_x_m": NAN,
        "com_offset_y_m": NAN,
        "com_offset_z_m": NAN,
        "calibrate": False,
    }
    unknown = set(params) - set(full)
    if unknown:
        raise TypeError(f"unknown case parameters {sorted(unknown)}")
    full.update(params)
    for k, v in full.items():
        if k == "calibrate":
            full[k] = bool(v)
        elif k not in ("scenario", "planner_seed", "sample"):
            full[k] = float(v)
    return Case(index=index, case_id=case_id(index, full), **full)


def _draws(sweep: Sweep) -> List[np.ndarray]:
    rng = np.random.default_rng(sweep.sample_seed if sweep.sample_seed is not None else 0)
    out = []
    for law in (sweep.friction, sweep.mass_scale) + tuple(sweep.com_offset_m):
        if isinstance(law, Uniform):
            out.append(rng.uniform(law.lo, law.hi, sweep.samples))
        elif law is None:
            out.append(np.full(sweep.samples, NAN))
        else:
            out.append(np.full(sweep.samples, float(law)))
    return out


def expand(sweep: Sweep) -> List[Case]:
    """All cases of the sweep, in index order."""
    friction, mass, cx, cy, cz = _draws(sweep)
    if sweep.push is not None:
        p = sweep.push
        pushes = [
            (imp, d, on, dur)
            for on in p.onset_s
            for dur in p.duration_s
            for d in p.direction_rad
            for imp in p.impulse_Ns
        ]
    else:
        pushes = [(NAN, NAN, NAN, NAN)]
    stop = NAN if sweep.stop_time_s is None else sweep.stop_time_s
    h = NAN if sweep.control_period_s is None else sweep.control_period_s
    seed = -1 if sweep.planner_seed is None else sweep.planner_seed
    cases = []
    for s in range(sweep.samples):
        for imp, d, on, dur in pushes:
            cases.append(
                make_case(
                    len(cases),
                    scenario=sweep.scenario,
                    planner_seed=seed,
                    stop_time_s=stop,
                    control_period_s=h,
                    sample=s,
                    push_impulse_Ns=imp,
                    push_direction_rad=d,
                    push_onset_s=on,
                    push_duration_s=dur,
                    friction=float(friction[s]),
                    mass_scale=float(mass[s]),
                    com_offset_x_m=float(cx[s]),
                    com_offset_y_m=float(cy[s]),
                    com_offset_z_m=float(cz[s]),
                    calibrate=sweep.calibrate,
                )
            )
    return cases
