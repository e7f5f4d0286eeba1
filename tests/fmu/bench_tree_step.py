"""Benchmark (not a test): one plant step of each URDF robot's own tree in rapier
(`mcdcm bench --tree-step`) beside MuJoCo's `mj_step` on the MJCF `mcdcm robot --mjcf` writes
for the same robot, in one run: standing on its soles at the nominal posture (MuJoCo: keyframe
`init`), no torques, 2000 steps of 1 ms, best of 3. Prints µs per step and the ratio
rapier / MuJoCo (the target of issue 24: ≤ 2).

    MCDCM_CLI=target/release/mcdcm .venv/bin/python tests/fmu/bench_tree_step.py

(tests/run's venv has MuJoCo and example-robot-data.)"""

import importlib.metadata
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco

REPO = Path(__file__).resolve().parents[2]
CLI = os.environ.get("MCDCM_CLI", str(REPO / "target" / "release" / "mcdcm"))
SHARE = str(importlib.metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share"))
ROBOTS = ["g1", "talos", "toro_urdf"]
STEPS = 2000


def mujoco_step(mjcf):
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    d = mujoco.MjData(m)
    best = float("inf")
    for _ in range(3):
        mujoco.mj_resetDataKeyframe(m, d, 0)
        start = time.perf_counter()
        for _ in range(STEPS):
            mujoco.mj_step(m, d)
        best = min(best, (time.perf_counter() - start) / STEPS)
    return best, m.opt.timestep


def main():
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in ROBOTS:
            mjcf = Path(tmp) / f"{name}.xml"
            subprocess.run([CLI, "robot", f"scenarios/robots/{name}.yaml", "--robot-path", SHARE,
                            "--mjcf", str(mjcf)], cwd=REPO, check=True, capture_output=True)
            rows.append((name, *mujoco_step(mjcf)))
    args = [CLI, "bench", "--robot-path", SHARE]
    for name in ROBOTS:
        args += ["--tree-step", f"scenarios/robots/{name}.yaml"]
    out = subprocess.run(args, cwd=REPO, check=True, capture_output=True, text=True).stdout
    rapier = [float(x) for x in re.findall(r"([0-9.]+) µs per step", out)]
    print(out.splitlines()[0])
    print(f"{'robot':<10} {'rapier (µs)':>12} {'MuJoCo (µs)':>12} {'ratio':>6}")
    for (name, mj, dt), r in zip(rows, rapier):
        assert abs(dt - 1e-3) < 1e-12, f"{name}: MuJoCo timestep {dt}"
        print(f"{name:<10} {r:>12.1f} {mj * 1e6:>12.1f} {r / (mj * 1e6):>6.2f}")


if __name__ == "__main__":
    sys.exit(main())
