"""Gather per-case run.nc files into the study database (results/study.nc) and the
run catalogue (CSV), with CF attributes and provenance."""

import datetime
import hashlib
import json

import numpy as np
import pandas as pd
import xarray as xr

from . import __version__
from .output import VARIABLES, git_commit

PROFILE_VARS = ("bed_elevation", "scour_depth", "free_surface_elevation")
SERIES_VARS = ("max_scour_depth", "max_scour_x", "eroded_area", "deposited_area",
               "front_position", "water_mass", "sediment_mass", "max_density_error",
               "max_density_error_water", "density_error_water_p999", "kinetic_energy",
               "n_suspended", "deep_bed_displacement")
GEOMETRY_ATTRS = ("dam.x", "floor.level", "barrier.length", "tank.length", "column.height")
# the sediment model the database was computed with (its answer depends on it)
MODEL_ATTRS = ("sediment.material", "sediment.unyielded", "sediment.mu0_factor",
               "sediment.friction_angle_deg")
RUN_ATTRS = ("dp", "n_particles", "n_steps", "wall_time_s", "c0", "max_mach")


def case_dataset(run: xr.Dataset, apron_length, barrier_height, window):
    """One case as a dataset with length-1 apron_length / barrier_height dimensions."""
    keep = [v for v in PROFILE_VARS + SERIES_VARS if v in run]
    ds = run[keep].rename({"max_scour_depth": "max_scour_depth_history",
                           "max_scour_x": "max_scour_x_history"})
    t0, t1 = window
    in_window = (run.time >= t0 - 1e-9) & (run.time <= t1 + 1e-9)
    hist = run["max_scour_depth"].where(in_window)
    k = int(hist.fillna(-np.inf).argmax())
    ds["max_scour_depth"] = float(hist[k])
    ds["max_scour_time"] = float(run.time[k])
    ds["max_scour_location"] = float(run["max_scour_x"][k])
    for name in RUN_ATTRS:
        ds[name] = float(run.attrs.get(name, np.nan))
    return ds.expand_dims(apron_length=[float(apron_length)],
                          barrier_height=[float(barrier_height)])


ATTRS = {
    "max_scour_depth_history": ("m", "maximum scour depth over the bed at each instant"),
    "max_scour_x_history": ("m", "position of the maximum scour depth at each instant"),
    "max_scour_depth": ("m", "maximum scour depth over the analysis window"),
    "max_scour_time": ("s", "time of the maximum scour depth"),
    "max_scour_location": ("m", "position of the maximum scour depth"),
    "dp": ("m", "initial particle spacing"),
    "n_particles": ("1", "number of particles"),
    "n_steps": ("1", "number of time steps"),
    "wall_time_s": ("s", "wall-clock time of the run"),
    "c0": ("m s-1", "numerical sound speed"),
    "max_mach": ("1", "largest max|u|/c0 of the run"),
    "apron_length": ("m", "length L of the rigid apron downstream of the dam"),
    "barrier_height": ("m", "height H of the end barrier above the apron (0: no barrier)"),
}


def gather(cases, window, config=None) -> xr.Dataset:
    """cases: iterable of (apron_length, barrier_height, path to run.nc)."""
    parts = []
    geometry = {}
    for L, H, path in cases:
        with xr.open_dataset(path) as run:
            parts.append(case_dataset(run.load(), L, H, window))
            geometry = {k: run.attrs[k] for k in GEOMETRY_ATTRS + MODEL_ATTRS
                        if k in run.attrs}
    ds = xr.combine_by_coords(parts, combine_attrs="drop")
    for name in ds.variables:
        units, long_name = ATTRS.get(name) or VARIABLES.get(name, (None, None))
        if units is not None:
            ds[name].attrs.update(units=units, long_name=long_name)
    ds["time"].attrs.update(units="s", long_name="physical time", standard_name="time")
    ds["x"].attrs.update(units="m", long_name="distance from the upstream wall")
    text = json.dumps(config or {}, sort_keys=True, default=str)
    ds.attrs = {
        "Conventions": "CF-1.8",
        "title": "Dam-break scour behind a protective apron and end barrier: study database",
        "solver_version": __version__, "git_commit": git_commit(),
        "config_sha256": hashlib.sha256(text.encode()).hexdigest(), "config": text,
        "analysis_window_s": np.asarray(window, dtype=float),
        "history": f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} "
                   f"gathered {len(parts)} runs",
        **geometry,
    }
    return ds


def catalogue(cases) -> pd.DataFrame:
    """One row per run: parameters, cost, status and result."""
    rows = []
    for L, H, path in cases:
        with xr.open_dataset(path) as run:
            a = run.attrs
            hist = run["max_scour_depth"].values
            rows.append({
                "apron_length": float(L), "barrier_height": float(H),
                "dp": a.get("dp"), "particles": a.get("n_particles"),
                "steps": a.get("n_steps"), "wall_time_s": a.get("wall_time_s"),
                "status": "ok" if np.all(np.isfinite(hist)) else "nan",
                "max_scour_depth": float(np.nanmax(hist)),
                "solver_version": a.get("solver_version"),
                "config_sha256": a.get("config_sha256"), "run": str(path)})
    return pd.DataFrame(rows).sort_values(["apron_length", "barrier_height"])
