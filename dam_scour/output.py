"""run.nc: the per-run dataset with CF-1.8 attributes, written atomically."""

import datetime
import os
import platform
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from dam_scour import __version__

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
                      "sediment fraction of the connected bed (sediment/bed.py)"),
    "scour_depth": ("m", "scour depth, initial minus current bed elevation (erosion > 0)"),
    "max_scour_depth_history": ("m", "maximum scour depth S(t) over the scour reach"),
    "max_scour_x_history": ("m", "position of the maximum scour depth"),
    "steepest_face_angle": ("degree", "steepest bed face of the scour reach over "
                            "bed.face_width (angle from the horizontal)"),
    "steepest_face_x": ("m", "x of the middle of the steepest bed face"),
    "eroded_area": ("m2", "eroded area per unit width over the scour reach "
                    "(integral of positive scour)"),
    "deposited_area": ("m2", "deposited area per unit width over the scour reach "
                       "(integral of negative scour)"),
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
    "bedload_removed_momentum_abs": (
        "kg m s-1 m-1", "sum of m |u| the bed-load limit took off driven bed grains so far "
        "(cumulative, per unit width)"),
    "bedload_removed_momentum_x": (
        "kg m s-1 m-1", "x-momentum the bed-load limit took off driven bed grains so far: "
        "the bed's friction on the moving grain layer (cumulative, per unit width)"),
    "bedload_removed_energy": (
        "J m-1", "kinetic energy the bed-load limit took off so far (cumulative)"),
    "n_settling_exchanges": ("1", "exchanges of a settling suspended sediment particle "
                             "with the water below it so far (cumulative)"),
    "settling_released_energy": ("J m-1", "potential energy the settling exchanges "
                                 "released so far: the work of the drag on the settling "
                                 "grains (cumulative, per unit width)"),
    "deep_bed_displacement": ("m", "median displacement of the lower half of the initial "
                              "bed: creep of unyielded sediment"),
    "step_count": ("1", "time steps taken so far"),
    "n_outside": ("1", "fluid particles outside the tank or inside a solid (must be 0)"),
}


# Simulated time has no calendar date, while CF's time units name one ("seconds since
# <epoch>"): time is elapsed seconds, the one documented exception to CF-1.8
# (docs/interfaces.md); a made-up epoch would make every reader decode dates.
TIME_ATTRS = {"units": "s", "long_name": "simulated time from the start of the run",
              "standard_name": "time", "axis": "T"}
# the tank's Cartesian x: CF names a horizontal x in metres projection_x_coordinate (an
# axis X in m without it is read as a longitude)
X_ATTRS = {"units": "m", "long_name": "distance from the upstream wall", "axis": "X",
           "standard_name": "projection_x_coordinate"}
# cumulative counts stored as integers
COUNTERS = ("n_suspended", "n_held", "n_releases", "n_holds", "n_settling_exchanges",
            "step_count", "n_outside")


# former names of run.nc variables, written beside the new ones for one version: in
# study.nc `max_scour_depth` is the maximum over the analysis window, so the series
# S(t) is max_scour_depth_history in both files
DEPRECATED_NAMES = {"max_scour_depth": "max_scour_depth_history",
                    "max_scour_x": "max_scour_x_history"}


def git_commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             cwd=Path(__file__).resolve().parent, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def machine() -> str:
    """The computer a run ran on, as a reader of its timings needs it: processor, cores,
    system (no host name)."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        model = names[0] if names else model
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}"


def scene_yaml(scene) -> str:
    """The resolved scene as YAML text, every parameter by its dotted name: an attribute
    of run.nc (CF attribute names may not hold the scene's dotted names)."""
    return yaml.safe_dump({"scene": scene.name, "parameters": scene.flat}, sort_keys=True)


def runnable_scene_yaml(scene) -> str:
    """The run's scene.resolved.yaml: a scene file that reproduces the run."""
    header = (f"# The resolved scene of a run of '{scene.name}' (dam-scour {__version__}):\n"
              "# every expression evaluated and every default filled in. Run it again with\n"
              "#   python -m dam_scour run scene.resolved.yaml --out DIR\n")
    return header + yaml.safe_dump(scene.runnable(), sort_keys=False)


def run_parameters(ds) -> dict:
    """The resolved scene parameters of a run.nc dataset, by dotted name."""
    return yaml.safe_load(ds.attrs["scene_yaml"])["parameters"]


def encoding(ds: xr.Dataset) -> dict:
    """netCDF encoding: compressed data variables; coordinates without a fill value
    (CF: a coordinate has no missing values); integer variables as 32-bit."""
    enc = {}
    for name, var in ds.variables.items():
        e = {}
        if name in ds.coords:
            e["_FillValue"] = None
        elif var.ndim:
            e.update(zlib=True, complevel=4)
        if np.issubdtype(var.dtype, np.integer):
            e["dtype"] = "int32"
        enc[name] = e
    return enc


def umask_mode(kind="file") -> int:
    """The permission bits a new file (or folder) gets from the user's umask: what a
    result written through a temporary name must end with (mkstemp makes it 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return (0o777 if kind == "folder" else 0o666) & ~mask


def build_dataset(sim, recorder) -> xr.Dataset:
    time = np.asarray(recorder.series["time"])
    coords = {
        "time": ("time", time, TIME_ATTRS),
        "x": ("x", recorder.x, X_ATTRS),
    }
    data = {}
    for name, values in recorder.series.items():
        if name == "time":
            continue
        units, long_name = VARIABLES[name]
        values = np.asarray(values)
        if name in COUNTERS:
            values = values.astype(np.int32)
        data[name] = ("time", values, {"units": units, "long_name": long_name})
    for old, new in DEPRECATED_NAMES.items():
        if new in data:
            dims, values, attrs = data[new]
            data[old] = (dims, values, {**attrs, "comment": f"deprecated name of {new}, "
                                                            "removed in version 0.4"})
    for name, values in recorder.profiles.items():
        units, long_name = VARIABLES[name]
        data[name] = (("time", "x"), np.vstack(values), {"units": units, "long_name": long_name})
    ds = xr.Dataset(data, coords=coords)
    m, p = sim.model, sim.p
    attrs = {
        "Conventions": "CF-1.8",
        "title": f"SPH run of scene {sim.scene.name}",
        "institution": "dam-scour",
        "source": f"dam-scour {__version__} (2-D weakly compressible SPH)",
        "scene": sim.scene.name,
        "scene_yaml": scene_yaml(sim.scene),
        "t_end": float(sim.scene.values["time"]["t_end"]),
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
        "machine": machine(),
        "config_sha256": sim.scene.sha256,
        "history": f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} "
                   f"{' '.join(sys.argv)}",
    }
    timed = sum(sim.part_time_s.values())
    for k, v in sim.part_time_s.items():  # the first calls include loading the kernels
        attrs[f"time_{k}_s"] = v
        attrs[f"time_{k}_fraction"] = v / timed if timed else 0.0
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
    # a unique temporary name: two writers of one path do not collide
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        try:
            ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding(ds))
        except RuntimeError as exc:  # netCDF-C/HDF5 report a full disk as "HDF error"
            raise OSError(f"{path}: {exc} (is the disk full?)") from None
        os.chmod(tmp, umask_mode())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
