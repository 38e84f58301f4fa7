"""Gather per-case run.nc files into the study database (results/study.nc) and the
run catalogue (CSV), with CF attributes and provenance."""

import datetime
import hashlib
import json

import numpy as np
import pandas as pd
import xarray as xr

from . import __version__
from .ensemble import add_statistics
from .output import VARIABLES, git_commit

PROFILE_VARS = ("bed_elevation", "scour_depth", "free_surface_elevation")
SERIES_VARS = ("max_scour_depth", "max_scour_x", "eroded_area", "deposited_area",
               "max_scour_depth_particle_top", "carried_sediment_area",
               "carried_sediment_x", "carried_sediment_z",
               "front_position", "water_mass", "sediment_mass", "max_density_error",
               "max_density_error_water", "density_error_water_p999", "kinetic_energy",
               "n_suspended", "deep_bed_displacement")
GEOMETRY_ATTRS = ("dam.x", "floor.level", "barrier.length", "tank.length", "column.height",
                  "bed.smoothing_length", "bed.scour_reach", "realization.amplitude")
# the sediment model the database was computed with (its answer depends on it)
MODEL_ATTRS = ("sediment.material", "sediment.unyielded", "sediment.mu0_factor",
               "sediment.released_mu0_factor", "sediment.yield_criterion",
               "sediment.friction_angle_deg", "sediment.critical_shields",
               "sediment.shear_height", "sediment.surface_smoothing",
               "sediment.rest_speed", "sediment.hold_ratio")
RUN_ATTRS = ("dp", "n_particles", "n_steps", "wall_time_s", "c0", "max_mach")
# the figures of merit of one run (docs/uncertainty.md); ensemble statistics of each
FIGURES_OF_MERIT = ("max_scour_depth", "max_scour_time", "max_scour_location",
                    "max_scour_depth_at_instant", "eroded_area_at_instant",
                    "max_scour_depth_particle_top_max")


def check_identity(run, path, apron_length, barrier_height, seed, window):
    """A run.nc must be the case, realization and duration it stands for."""
    a = run.attrs
    for key, want in (("apron.length", apron_length), ("barrier.height", barrier_height)):
        if key in a and not np.isclose(float(a[key]), want):
            raise ValueError(f"{path}: {key} = {a[key]} but the study expects {want}")
    if seed is not None and int(a.get("realization.seed", -1)) != int(seed):
        raise ValueError(f"{path}: realization.seed = {a.get('realization.seed')} but the "
                         f"study expects {seed}")
    if float(run.time[-1]) < window[1] - 1e-9:
        raise ValueError(f"{path}: ends at t = {float(run.time[-1]):g} s, before the "
                         f"analysis window's end {window[1]:g} s")


def case_dataset(run: xr.Dataset, apron_length, barrier_height, window, instants=(),
                 realization=0):
    """One run as a dataset with length-1 apron_length / barrier_height / realization
    dimensions: its histories and profiles, and its figures of merit."""
    keep = [v for v in PROFILE_VARS + SERIES_VARS if v in run]
    ds = run[keep].rename({"max_scour_depth": "max_scour_depth_history",
                           "max_scour_x": "max_scour_x_history"})
    t0, t1 = window
    in_window = (run.time >= t0 - 1e-9) & (run.time <= t1 + 1e-9)
    hist = run["max_scour_depth"].where(in_window)
    k = int(hist.fillna(-np.inf).argmax(dim="time"))
    ds["max_scour_depth"] = float(hist[k])
    ds["max_scour_time"] = float(run.time[k])
    ds["max_scour_location"] = float(run["max_scour_x"][k])
    if "max_scour_depth_particle_top" in run:
        ds["max_scour_depth_particle_top_max"] = float(
            run["max_scour_depth_particle_top"].where(in_window).max())
    if len(instants):
        at = run.sel(time=list(instants), method="nearest")
        ds["max_scour_depth_at_instant"] = ("instant", at["max_scour_depth"].values)
        ds["eroded_area_at_instant"] = ("instant", at["eroded_area"].values)
        ds = ds.assign_coords(instant=("instant", np.asarray(instants, dtype=float)))
    for name in RUN_ATTRS:
        ds[name] = float(run.attrs.get(name, np.nan))
    ds["seed"] = int(run.attrs.get("realization.seed", -1))
    return ds.expand_dims(apron_length=[float(apron_length)],
                          barrier_height=[float(barrier_height)],
                          realization=[int(realization)])


ATTRS = {
    "max_scour_depth_history": ("m", "maximum scour depth S(t) over the scour reach"),
    "max_scour_x_history": ("m", "position of the maximum scour depth at each instant"),
    "max_scour_depth": ("m", "maximum of S(t) over the analysis window"),
    "max_scour_time": ("s", "time of the maximum of S(t) over the analysis window"),
    "max_scour_location": ("m", "position of the maximum of S(t) over the analysis window"),
    "max_scour_depth_at_instant": ("m", "maximum scour depth S at the instant"),
    "eroded_area_at_instant": ("m2", "eroded area per unit width over the scour reach at "
                               "the instant"),
    "max_scour_depth_particle_top_max": ("m", "maximum over the analysis window of the "
                                         "former measure (top bed-fraction particle)"),
    "instant": ("s", "instants at which figures of merit are taken"),
    "realization": ("1", "index of the realization (seeded initial perturbation)"),
    "seed": ("1", "seed of the realization's initial perturbation"),
    "dp": ("m", "initial particle spacing"),
    "n_particles": ("1", "number of particles"),
    "n_steps": ("1", "number of time steps"),
    "wall_time_s": ("s", "wall-clock time of the run"),
    "c0": ("m s-1", "numerical sound speed"),
    "max_mach": ("1", "largest max|u|/c0 of the run"),
    "apron_length": ("m", "length L of the rigid apron downstream of the dam"),
    "barrier_height": ("m", "height H of the end barrier above the apron (0: no barrier)"),
}


def gather(cases, window, config=None, instants=(), confidence=0.95) -> xr.Dataset:
    """cases: iterable of (apron_length, barrier_height, realization, seed, path)."""
    parts = []
    geometry = {}
    for L, H, r, seed, path in cases:
        with xr.open_dataset(path) as run:
            check_identity(run, path, L, H, seed, window)
            parts.append(case_dataset(run.load(), L, H, window, instants, r))
            geometry = {k: run.attrs[k] for k in GEOMETRY_ATTRS + MODEL_ATTRS
                        if k in run.attrs}
    ds = xr.combine_by_coords(parts, combine_attrs="drop")
    ds = add_statistics(ds, [f for f in FIGURES_OF_MERIT if f in ds], confidence)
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
        "confidence_level": confidence,
        "history": f"{datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds')} "
                   f"gathered {len(parts)} runs",
        **geometry,
    }
    return ds


def catalogue(cases) -> pd.DataFrame:
    """One row per run: parameters, cost, status and result."""
    rows = []
    for L, H, r, seed, path in cases:
        with xr.open_dataset(path) as run:
            a = run.attrs
            hist = run["max_scour_depth"].values
            rows.append({
                "apron_length": float(L), "barrier_height": float(H), "realization": int(r),
                "seed": int(seed),
                "dp": a.get("dp"), "particles": a.get("n_particles"),
                "steps": a.get("n_steps"), "wall_time_s": a.get("wall_time_s"),
                "status": "ok" if np.all(np.isfinite(hist)) else "nan",
                "max_scour_depth": float(np.nanmax(hist)),
                "solver_version": a.get("solver_version"),
                "config_sha256": a.get("config_sha256"), "run": str(path)})
    return pd.DataFrame(rows).sort_values(["apron_length", "barrier_height", "realization"])
