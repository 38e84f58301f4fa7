"""run.nc: the per-run dataset with CF-1.8 attributes, written atomically."""

import datetime
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

# name -> (units, long_name); units "1" = dimensionless (CF)
VARIABLES = {
    "front_position": ("m", "surge front position (largest x of connected water)"),
    "free_surface_elevation": ("m", "free-surface elevation of the water"),
    "water_mass": ("kg m-1", "total water mass per unit width"),
    "sediment_mass": ("kg m-1", "total sediment mass per unit width"),
    "kinetic_energy": ("J m-1", "kinetic energy of the fluid per unit width"),
    "potential_energy": ("J m-1", "potential energy of the fluid per unit width (z = 0 datum)"),
    "max_speed": ("m s-1", "maximum fluid particle speed"),
    "max_density_error": ("1", "maximum |rho/rho0 - 1| over fluid particles"),
    "mean_density_error": ("1", "mean |rho/rho0 - 1| over fluid particles"),
    "max_density_error_water": ("1", "maximum |rho/rho0 - 1| over water particles"),
    "density_error_water_p999": ("1", "99.9th percentile of |rho/rho0 - 1| over water "
                                 "particles (the bulk; the max is one particle)"),
    "floor_pressure": ("Pa", "pressure at the probe point (Shepard interpolation)"),
    "bed_elevation": ("m", "bed surface elevation: 0.5 crossing of the kernel-smoothed "
                      "sediment fraction of the connected bed (solver/bed.py)"),
    "scour_depth": ("m", "scour depth, initial minus current bed elevation (erosion > 0)"),
    "max_scour_depth": ("m", "maximum scour depth S(t) over the scour reach"),
    "max_scour_x": ("m", "position of the maximum scour depth"),
    "eroded_area": ("m2", "eroded area per unit width over the scour reach "
                    "(integral of positive scour)"),
    "deposited_area": ("m2", "deposited area per unit width over the scour reach "
                       "(integral of negative scour)"),
    "max_scour_depth_particle_top": ("m", "maximum scour depth by the former measure: top "
                                     "bed-fraction particle of dp-wide bins, whole bed grid"),
    "carried_sediment_area": ("m2", "volume per unit width of sediment that is not bed "
                              "(above the bed surface by more than bed.smoothing_length)"),
    "carried_sediment_x": ("m", "x of the centroid of the carried sediment"),
    "carried_sediment_z": ("m", "z of the centroid of the carried sediment"),
    "n_suspended": ("1", "sediment particles in suspension (c_v below the suspension fraction)"),
    "n_held": ("1", "sediment particles held rigid as unyielded (sediment.unyielded = rigid)"),
    "sediment_momentum_x": ("kg m s-1 m-1", "x-momentum of the sediment per unit width"),
    "sediment_momentum_abs": ("kg m s-1 m-1", "sum of m |u| over the sediment per unit width"),
    "n_releases": ("1", "releases of held sediment particles so far (cumulative)"),
    "n_holds": ("1", "holds of released sediment particles so far (cumulative)"),
    "hold_removed_momentum_x": ("kg m s-1 m-1", "x-momentum removed by holds so far "
                                "(cumulative, per unit width)"),
    "hold_removed_momentum_abs": ("kg m s-1 m-1", "sum of m |u| removed by holds so far "
                                  "(cumulative, per unit width)"),
    "hold_removed_energy": ("J m-1", "kinetic energy removed by holds so far (cumulative)"),
    "deep_bed_displacement": ("m", "median displacement of the lower half of the initial "
                              "bed: creep of unyielded sediment"),
    "step_count": ("1", "time steps taken so far"),
    "n_outside": ("1", "fluid particles outside the tank or inside a solid (must be 0)"),
}


def git_commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             cwd=Path(__file__).resolve().parent, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _attr_value(v):
    """netCDF-friendly attribute (bools become 0/1, None is dropped by the caller)."""
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, list):
        return np.asarray(v, dtype=float).ravel()
    return v


def build_dataset(sim, recorder) -> xr.Dataset:
    time = np.asarray(recorder.series["time"])
    coords = {
        "time": ("time", time, {"units": "s", "long_name": "physical time",
                                "standard_name": "time", "axis": "T"}),
        "x": ("x", recorder.x, {"units": "m", "long_name": "distance from the upstream wall",
                                "axis": "X"}),
    }
    data = {}
    for name, values in recorder.series.items():
        if name == "time":
            continue
        units, long_name = VARIABLES[name]
        data[name] = ("time", np.asarray(values), {"units": units, "long_name": long_name})
    for name, values in recorder.profiles.items():
        units, long_name = VARIABLES[name]
        data[name] = (("time", "x"), np.vstack(values), {"units": units, "long_name": long_name})
    ds = xr.Dataset(data, coords=coords)
    attrs = {k: _attr_value(v) for k, v in sorted(sim.scene.flat.items())}
    m, p = sim.model, sim.p
    attrs.update({
        "Conventions": "CF-1.8",
        "title": f"SPH run of scene {sim.scene.name}",
        "scene": sim.scene.name,
        "dp": m.dp, "h": m.h, "c0": m.c0,
        "n_particles": int(p.n), "n_fluid": int(p.is_fluid.sum()),
        "n_boundary": int((~p.is_fluid).sum()), "n_boundary_layers": sim.geometry.n_layers,
        "n_steps": sim.steps, "n_force_evaluations": sim.force_evaluations,
        "n_neighbour_searches": sim.neighbours.builds,
        "wall_time_s": sim.wall_time_s,
        "dt_initial_s": sim.dt_initial or 0.0, "dt_min_s": sim.dt_min, "dt_max_s": sim.dt_max,
        "max_mach": sim.max_mach,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "solver_version": __version__, "git_commit": git_commit(),
        "config_sha256": sim.scene.sha256,
        "history": f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} "
                   f"{' '.join(sys.argv)}",
    })
    for k, v in sim.criterion_counts.items():
        attrs[f"dt_limit_{k}_steps"] = v
        attrs[f"dt_limit_{k}_fraction"] = v / sim.steps if sim.steps else 0.0
    if sim.geometry.warnings:
        attrs["geometry_warnings"] = "; ".join(sim.geometry.warnings)
    ds.attrs = attrs
    return ds


def write_atomic(ds: xr.Dataset, path: Path):
    """Write to a temporary name in the same folder, then rename (no half-written file)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.partial")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
