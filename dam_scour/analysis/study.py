"""Gather per-case run.nc files into the study database (results/study.nc) and the
run catalogue (CSV), with CF attributes and provenance."""

import datetime
import hashlib
import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from dam_scour import __version__
from dam_scour.analysis.ensemble import add_statistics
from dam_scour.case import Case
from dam_scour.errors import InputError
from dam_scour.output import TIME_ATTRS, VARIABLES, X_ATTRS, git_commit, run_parameters

PROFILE_VARS = ("bed_elevation", "scour_depth", "free_surface_elevation")
SERIES_VARS = ("max_scour_depth_history", "max_scour_x_history", "eroded_area", "deposited_area",
               "carried_sediment_area",
               "carried_sediment_x", "carried_sediment_z",
               "front_position", "water_mass", "sediment_mass", "max_density_error",
               "max_density_error_water", "density_error_water_p999", "kinetic_energy",
               "n_suspended", "deep_bed_displacement", "steepest_face_angle")
INTEGER_ATTRS = ("n_particles", "n_steps")
RUN_ATTRS = ("dp", "n_particles", "n_steps", "wall_time_s", "c0", "max_mach")
# the figures of merit of one run (docs/uncertainty.md); ensemble statistics of each
FIGURES_OF_MERIT = ("max_scour_depth", "max_scour_time", "max_scour_location",
                    "max_scour_depth_at_instant", "eroded_area_at_instant",
                    "steep_face_fraction", "steep_face_longest")
# a bed face this much steeper than the friction angle is one a cohesionless bed under
# water cannot hold (the yardstick for standing walls and spikes)
STEEP_FACE_EXCESS_DEG = 10.0


def case_of(run) -> tuple[float, float]:
    """(apron length, barrier height) in m of a run, from its own resolved scene."""
    case = Case.of_run(run_parameters(run))
    return case.apron_length, case.barrier_height


def open_run(path) -> xr.Dataset:
    """A run.nc, loaded; a file that cannot be read (truncated by a killed writer or a
    full disk) is removed so that the workflow runs that case again, and reported."""
    try:
        with xr.open_dataset(path) as run:
            return run.load()
    except (OSError, ValueError, RuntimeError) as exc:
        Path(path).unlink(missing_ok=True)
        raise InputError(str(path), f"unreadable run ({exc.__class__.__name__}); removed, "
                                    "run the workflow again to recompute it") from None


def check_identity(run, path, expected_sha256=None, window=None):
    """A run.nc must be the run the study asked for: the same resolved scene (its
    config_sha256 covers the case, the seed, dp and t_end) and long enough."""
    if "scene_yaml" not in run.attrs:
        raise InputError(str(path), "not a run.nc of this solver (no scene_yaml attribute)")
    if expected_sha256 is not None and run.attrs.get("config_sha256") != expected_sha256:
        L, H = case_of(run)
        raise InputError(str(path), f"is not the run the study expects (it holds L = {L:g} "
                                    f"m, H = {H:g} m, t_end = {run.attrs.get('t_end')} s, "
                                    "another configuration); remove it and rerun")
    if window is not None and float(run.time[-1]) < window[1] - 1e-9:
        raise InputError(str(path), f"ends at t = {float(run.time[-1]):g} s, before the "
                                    f"analysis window's end {window[1]:g} s")


def case_dataset(run: xr.Dataset, apron_length, barrier_height, window, instants=(),
                 realization=0):
    """One run as a dataset with length-1 apron_length / barrier_height / realization
    dimensions: its histories and profiles, and its figures of merit."""
    keep = [v for v in PROFILE_VARS + SERIES_VARS if v in run]
    ds = run[keep]
    t0, t1 = window
    in_window = (run.time >= t0 - 1e-9) & (run.time <= t1 + 1e-9)
    hist = run["max_scour_depth_history"].where(in_window)
    k = int(hist.fillna(-np.inf).argmax(dim="time"))
    ds["max_scour_depth"] = float(hist[k])
    ds["max_scour_time"] = float(run.time[k])
    ds["max_scour_location"] = float(run["max_scour_x_history"][k])
    if len(instants):
        at = run.sel(time=list(instants), method="nearest")
        ds["max_scour_depth_at_instant"] = ("instant", at["max_scour_depth"].values)
        ds["eroded_area_at_instant"] = ("instant", at["eroded_area"].values)
        ds = ds.assign_coords(instant=("instant", np.asarray(instants, dtype=float)))
    if "steepest_face_angle" in run:
        fraction, longest = steep_face_persistence(run, window)
        ds["steep_face_fraction"], ds["steep_face_longest"] = fraction, longest
    for name in RUN_ATTRS:
        value = run.attrs.get(name, np.nan)
        ds[name] = int(value) if name in INTEGER_ATTRS else float(value)
    ds["seed"] = int(run_parameters(run).get("realization.seed", -1))
    return ds.expand_dims(apron_length=[float(apron_length)],
                          barrier_height=[float(barrier_height)],
                          realization=[int(realization)])


def steep_face_persistence(run, window):
    """How often and how long the scour reach holds a face steeper than the friction
    angle plus STEEP_FACE_EXCESS_DEG over the analysis window: the fraction of the
    outputs that do, and the longest stretch of consecutive such outputs (s, counted as
    output intervals)."""
    phi = float(run_parameters(run).get("sediment.friction_angle_deg", np.nan))
    t0, t1 = window
    inside = (run.time >= t0 - 1e-9) & (run.time <= t1 + 1e-9)
    angle = run["steepest_face_angle"].where(inside, drop=True).values
    steep = np.nan_to_num(angle, nan=0.0) > phi + STEEP_FACE_EXCESS_DEG
    if not steep.size:
        return np.nan, np.nan
    runs = np.diff(np.flatnonzero(np.diff(np.concatenate([[0], steep.astype(int), [0]]))))
    longest = int(runs[::2].max()) if runs.size else 0
    interval = float(np.median(np.diff(run.time.values))) if run.time.size > 1 else 0.0
    return float(steep.mean()), longest * interval


ATTRS = {
    "max_scour_depth_history": ("m", "maximum scour depth S(t) over the scour reach"),
    "max_scour_x_history": ("m", "position of the maximum scour depth at each instant"),
    "max_scour_depth": ("m", "maximum of S(t) over the analysis window"),
    "max_scour_time": ("s", "time of the maximum of S(t) over the analysis window"),
    "max_scour_location": ("m", "position of the maximum of S(t) over the analysis window"),
    "max_scour_depth_at_instant": ("m", "maximum scour depth S at the instant"),
    "eroded_area_at_instant": ("m2", "eroded area per unit width over the scour reach at "
                               "the instant"),
    "instant": ("s", "instants at which figures of merit are taken"),
    "steepest_face_angle": ("degree", "steepest bed face of the scour reach over "
                            "bed.face_width (angle from the horizontal)"),
    "steep_face_fraction": ("1", "fraction of the outputs of the analysis window with a "
                            "bed face steeper than the friction angle + 10 degrees"),
    "steep_face_longest": ("s", "longest stretch of the analysis window with a bed face "
                           "steeper than the friction angle + 10 degrees"),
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


REJECTED_NAME = "run.rejected.nc"


def set_aside(path) -> Path:
    """Move a run.nc that is not the run its place asks for out of the way (kept for
    inspection as run.rejected.nc beside it), so that the workflow computes the right one
    when run again."""
    path = Path(path)
    aside = path.with_name(REJECTED_NAME)
    os.replace(path, aside)
    return aside


def gather(runs, window, config=None, instants=(), confidence=0.95,
           reject=False) -> xr.Dataset:
    """runs: iterable of (realization, path, expected config_sha256 or None). The case
    of each run is read from the run itself. reject: a run that is not the one its
    place asks for is set aside (set_aside) before the error is raised."""
    parts, scenes = [], {}
    for r, path, sha in runs:
        run = open_run(path)
        try:
            check_identity(run, path, sha, window)
        except InputError as exc:
            if not reject:
                raise
            aside = set_aside(path)
            raise InputError(exc.parameter, f"{exc.problem.split('; remove it')[0]}; "
                                            f"moved to {aside.name} beside it: run the "
                                            "workflow again to compute it") from None
        L, H = case_of(run)
        parts.append(case_dataset(run, L, H, window, instants, r))
        scenes[(L, H, r)] = run.attrs["scene_yaml"]
    if not parts:
        raise InputError("grid", "the study has no runs to gather")
    if len(scenes) < len(parts):
        raise InputError("grid", "two runs are the same case and realization")
    ds = xr.combine_by_coords(parts, combine_attrs="drop")
    # the attributes first: the statistics take the units and name of their variable
    for name in ds.variables:
        units, long_name = ATTRS.get(name) or VARIABLES.get(name, (None, None))
        if units is not None:
            ds[name].attrs.update(units=units, long_name=long_name)
    ds["realization"].attrs["standard_name"] = "realization"
    ds = add_statistics(ds, [f for f in FIGURES_OF_MERIT if f in ds], confidence)
    ds["time"].attrs.update(TIME_ATTRS)
    ds["x"].attrs.update(X_ATTRS)
    for name in ("apron_length", "barrier_height", "realization", "instant"):
        if name in ds.coords:
            ds[name].attrs.pop("_FillValue", None)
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
        # the scene of one run: the geometry and model every run shares (the case's L,
        # H and seed differ between runs and are the coordinates here)
        "scene_yaml": next(iter(scenes.values())),
    }
    return ds


def write_study(ds, path):
    """study.nc with the package's netCDF encoding (compressed, CF coordinates)."""
    from dam_scour.output import write_atomic

    write_atomic(ds, path)


def catalogue(runs) -> pd.DataFrame:
    """One row per run: parameters, cost, status and result."""
    rows = []
    for r, path, _ in runs:
        with xr.open_dataset(path) as run:
            a = run.attrs
            L, H = case_of(run)
            hist = run["max_scour_depth_history"].values
            rows.append({
                "apron_length": L, "barrier_height": H, "realization": int(r),
                "seed": int(run_parameters(run).get("realization.seed", -1)),
                "dp": a.get("dp"), "particles": a.get("n_particles"),
                "steps": a.get("n_steps"), "wall_time_s": a.get("wall_time_s"),
                "status": "ok" if np.all(np.isfinite(hist)) else "nan",
                "max_scour_depth": float(np.nanmax(hist)),
                "solver_version": a.get("solver_version"),
                "config_sha256": a.get("config_sha256"), "run": str(path)})
    return pd.DataFrame(rows).sort_values(["apron_length", "barrier_height", "realization"])
