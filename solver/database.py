"""The experiment database: the gathered study dataset (results/study.nc).

A small API used by the figure scripts, the query command and users:
    ds = open_study("results/study.nc")
    select(ds, L=0.5, H=0.025, time=1.8)        -> an xarray selection
    max_scour_table(ds)                          -> pandas DataFrame, one row per case
    bed_profile(ds, L=0.5, H=0.025, time=1.8)    -> pandas Series z_b(x)
    optimum(ds)                                  -> dict of the least-scour case
Short names: L = apron_length, H = barrier_height (0 = no barrier).
"""

import pandas as pd
import xarray as xr

ALIASES = {"L": "apron_length", "H": "barrier_height", "t": "time", "time": "time",
           "apron_length": "apron_length", "barrier_height": "barrier_height", "x": "x"}


def open_study(path) -> xr.Dataset:
    return xr.open_dataset(path)


def _indexers(ds, where):
    out = {}
    for key, value in where.items():
        if value is None:
            continue
        dim = ALIASES.get(key)
        if dim is None or dim not in ds.dims:
            raise KeyError(f"unknown selector '{key}' (use L, H, time or x)")
        out[dim] = value
    return out


def select(ds, **where):
    """Select by L / H / time / x; exact for L and H, nearest for time and x."""
    idx = _indexers(ds, where)
    exact = {k: v for k, v in idx.items() if k in ("apron_length", "barrier_height")}
    near = {k: v for k, v in idx.items() if k not in exact}
    out = ds.sel(exact) if exact else ds
    return out.sel(near, method="nearest") if near else out


def max_scour_table(ds) -> pd.DataFrame:
    """One row per case: L, H, max scour depth over the analysis window, when, where."""
    names = ["max_scour_depth", "max_scour_time", "max_scour_location", "eroded_area_final",
             "max_scour_depth_uncertainty"]
    present = [n for n in names if n in ds]
    df = ds[present].to_dataframe().reset_index()
    return df.sort_values(["apron_length", "barrier_height"]).reset_index(drop=True)


def bed_profile(ds, L, H, time) -> pd.Series:
    sel = select(ds, L=L, H=H, time=time)
    return sel["bed_elevation"].to_series().dropna()


def optimum(ds) -> dict:
    """The case with the least maximum scour depth and its L/H (None without barrier)."""
    table = max_scour_table(ds)
    row = table.loc[table["max_scour_depth"].idxmin()]
    L, H = float(row["apron_length"]), float(row["barrier_height"])
    return {"apron_length": L, "barrier_height": H,
            "max_scour_depth": float(row["max_scour_depth"]),
            "ratio_L_over_H": (L / H) if H > 0 else None}


def parse_where(text: str) -> dict:
    """'L=0.5,H=0.025,time=1.8' -> {'L': 0.5, 'H': 0.025, 'time': 1.8}."""
    out = {}
    if not text:
        return out
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--where: expected key=value, got '{item}'")
        out[key.strip()] = float(value)
    return out


def query_table(ds, where=None, var=None) -> pd.DataFrame:
    """The selection as a flat table (one column per variable)."""
    sel = select(ds, **(where or {}))
    if var is not None:
        if var not in sel:
            raise KeyError(f"unknown variable '{var}'")
        sel = sel[[var]]
    if not sel.dims:  # a single value: one row with its coordinates
        row = {c: sel[c].item() for c in sel.coords}
        row.update({v: sel[v].item() for v in sel.data_vars})
        return pd.DataFrame([row])
    return sel.to_dataframe().reset_index()

