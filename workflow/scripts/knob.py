"""Snakemake script: one realization of one knob setting -> summary.json. A setting
the solver stops with its StabilityError is a result of the knob study (status
'unstable' and the reason), not a failed job."""

import json
import os

sm = snakemake  # noqa: F821
os.environ.setdefault("NUMBA_CACHE_DIR", sm.params.numba_cache)  # before numba loads

import numpy as np  # noqa: E402

from dam_scour.errors import StabilityError  # noqa: E402
from dam_scour.run import configure_job, start  # noqa: E402

configure_job(sm.log[0], sm.threads)
p = sm.params
run = start(p.scene, p.overrides, dp=p.dp, t_end=p.t_end)
status, reason = "ok", ""
try:
    run.advance()
except StabilityError as exc:
    status, reason = "unstable", str(exc)
sim, scene, series = run.sim, run.scene, run.recorder.series
summary = {
    "cfl": scene.get("physics.cfl"), "coefsound": scene.get("physics.coefsound"),
    "coefh": scene.get("physics.coefh"),
    "seed": scene.get("realization.seed"),
    "dp": sim.model.dp, "status": status, "reason": reason, "t_reached": sim.t,
    "steps": sim.steps, "wall_time_s": sim.wall_time_s, "max_mach": sim.max_mach,
    "max_scour_depth": float(np.max(series["max_scour_depth_history"])),
    "max_density_error_water": float(np.max(series["max_density_error_water"])),
    "density_error_water_p999": float(np.max(series["density_error_water_p999"])),
}
with open(sm.output[0], "w") as f:
    json.dump(summary, f, indent=1)
