"""Snakemake script: one knob setting -> summary.json. A setting the solver stops with
its StabilityError is a result of the knob study (status 'unstable' and the reason),
not a failed job."""

import json
import sys

import numba
import numpy as np

from solver.diagnostics import Recorder
from solver.errors import StabilityError
from solver.scene import load_scene
from solver.simulation import Simulation

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # noqa: SIM115
numba.set_num_threads(sm.threads)
p = sm.params
scene = load_scene(p.scene, p.overrides, dp=p.dp, t_end=p.t_end)
sim = Simulation(scene)
rec = Recorder(sim)
status, reason = "ok", ""
try:
    sim.run(scene.values["time"]["t_end"], scene.values["time"]["output_interval"],
            on_output=rec.sample, progress=True)
except StabilityError as exc:
    status, reason = "unstable", str(exc)
summary = {
    "cfl": scene.get("physics.cfl"), "coefsound": scene.get("physics.coefsound"),
    "dp": sim.model.dp, "status": status, "reason": reason, "t_reached": sim.t,
    "steps": sim.steps, "wall_time_s": sim.wall_time_s, "max_mach": sim.max_mach,
    "max_scour_depth": float(np.max(rec.series["max_scour_depth"])),
    "max_density_error_water": float(np.max(rec.series["max_density_error_water"])),
    "density_error_water_p999": float(np.max(rec.series["density_error_water_p999"])),
}
with open(sm.output[0], "w") as f:
    json.dump(summary, f, indent=1)
