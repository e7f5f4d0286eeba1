"""Simulate MultiContactDcm.fmu with fmpy: the default scenario (step_over) on the built-in
plant to the DefaultExperiment's stop time, then the CoM tracking error and whether it fell.
Run: MCDCM_FMU=path/to/MultiContactDcm.fmu python fmu/examples/fmpy_simulate.py"""

import os

import numpy as np
from fmpy import read_model_description, simulate_fmu

fmu = os.environ.get("MCDCM_FMU", "target/fmu/MultiContactDcm.fmu")
stop = float(read_model_description(fmu).defaultExperiment.stopTime)  # the plan + 1 s
result = simulate_fmu(
    fmu,
    stop_time=stop,
    output_interval=0.01,
    start_values={"K_xi": 0.3, "scenario": "scenarios/step_over.yaml"},
    output=["plant.com.x", "plant.com.z", "x_d.x", "x_d.z", "fallen", "stance"],
)
err = np.hypot(result["plant.com.x"] - result["x_d.x"], result["plant.com.z"] - result["x_d.z"])
print(f"{len(result)} points to {result['time'][-1]:.2f} s: max |x - x_d| (x, z) "
      f"{err.max() * 1e3:.1f} mm, fallen {bool(result['fallen'][-1])}, last stance {result['stance'][-1]}")
