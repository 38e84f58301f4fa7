"""Grid convergence: observed order and Roache's grid-convergence index (GCI) from the
three finest levels of a resolution ladder (Celik et al. 2008, J. Fluids Eng. 130:078001,
procedure for non-constant refinement ratios), and the ladder table."""

import math

import numpy as np
import pandas as pd
import xarray as xr


def observed_order(h, f):
    """Observed order p and GCI of the finest value from three levels.

    h: spacings (any order), f: the values. Returns a dict with p, gci (relative),
    uncertainty (absolute, = gci |f_fine|), extrapolated value, and `kind`:
    'monotone', 'oscillatory' (p from |ratios|, flagged) or 'divergent' (p undefined)."""
    order = np.argsort(h)
    h1, h2, h3 = (float(h[i]) for i in order[:3])
    f1, f2, f3 = (float(f[i]) for i in order[:3])
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    out = {"h": (h1, h2, h3), "f": (f1, f2, f3), "r21": r21, "r32": r32}
    if e21 == 0.0 or e32 == 0.0:
        out.update(p=math.nan, gci=0.0 if e21 == 0.0 else math.nan,
                   uncertainty=0.0 if e21 == 0.0 else math.nan, extrapolated=f1,
                   kind="converged" if e21 == 0.0 else "divergent")
        return out
    s = math.copysign(1.0, e32 / e21)
    p = _solve_order(abs(e32 / e21), r21, r32, s)
    kind = "monotone" if s > 0 else "oscillatory"
    if not math.isfinite(p) or p <= 0.0:
        kind = "divergent"
    ext = (r21**p * f1 - f2) / (r21**p - 1.0) if math.isfinite(p) and p > 0 else math.nan
    rel = abs(e21 / f1) if f1 != 0 else math.nan
    gci = 1.25 * rel / (r21**p - 1.0) if kind != "divergent" else math.nan
    out.update(p=p, gci=gci, uncertainty=gci * abs(f1) if math.isfinite(gci) else math.nan,
               extrapolated=ext, kind=kind)
    return out


def _solve_order(ratio, r21, r32, s, p_max=50.0):
    """Root p > 0 of Celik's p ln r21 = ln ratio + ln((r21^p - s) / (r32^p - s)), i.e. of
    ratio = r21^p (r32^p - s) / (r21^p - s). The right side rises monotonically with p, so
    bisection finds the root wherever one exists (the fixed-point iteration of the paper
    overshoots to p < 0 when r32 > r21, as on this ladder: 0.005 / 0.00625 / 0.01);
    nan where none does (the sequence diverges)."""
    def residual(p):
        return p * math.log(r21) - math.log(ratio) - math.log((r21**p - s) / (r32**p - s))

    lo, hi = 1e-9, p_max
    if residual(lo) >= 0.0 or residual(hi) <= 0.0:
        return math.nan
    for _ in range(100):  # halves the bracket to below machine precision
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if residual(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def coarse_uncertainty(value, extrapolated, fine_uncertainty, safety=1.25):
    """Discretisation uncertainty of a coarser level's value: its distance from the
    Richardson-extrapolated value with Roache's safety factor, plus the uncertainty of the
    extrapolation itself (the GCI of the finest level, absolute)."""
    return safety * abs(value - extrapolated) + fine_uncertainty


def ladder_table(runs, profile_time):
    """runs: iterable of (case, dp, path). One row per run with cost and results, and the
    L2 difference of the bed profile at profile_time from the finest run of the case."""
    rows = []
    profiles = {}
    for case, dp, path in runs:
        with xr.open_dataset(path) as ds:
            hist = ds["max_scour_depth"]
            k = int(hist.fillna(-np.inf).argmax())
            prof = ds["bed_elevation"].sel(time=profile_time, method="nearest")
            profiles[(case, dp)] = prof.to_series().dropna()
            rows.append({"case": case, "dp": dp, "particles": int(ds.attrs["n_particles"]),
                         "steps": int(ds.attrs["n_steps"]),
                         "wall_time_s": float(ds.attrs["wall_time_s"]),
                         "peak_rss_mb": float(ds.attrs.get("peak_rss_mb", np.nan)),
                         "max_scour_depth": float(hist[k]),
                         "max_scour_time": float(ds.time[k]),
                         "max_scour_x": float(ds["max_scour_x"][k]),
                         "eroded_area": float(ds["eroded_area"].sel(time=profile_time,
                                                                    method="nearest"))})
    table = pd.DataFrame(rows).sort_values(["case", "dp"]).reset_index(drop=True)
    l2 = []
    for _, row in table.iterrows():
        finest = table[table.case == row.case].dp.min()
        fine = profiles[(row.case, finest)]
        mine = profiles[(row.case, row.dp)]
        on_fine = np.interp(fine.index.values, mine.index.values, mine.values)
        l2.append(float(np.sqrt(np.mean((on_fine - fine.values) ** 2))))
    table["bed_l2_from_finest"] = l2
    return table


def gci_table(table):
    """Observed order and GCI of the max scour depth per case (three finest levels)."""
    rows = []
    for case, group in table.groupby("case"):
        if len(group) < 3:
            continue
        res = observed_order(group.dp.values, group.max_scour_depth.values)
        rows.append({"case": case, "order": res["p"], "gci": res["gci"],
                     "uncertainty": res["uncertainty"], "extrapolated": res["extrapolated"],
                     "kind": res["kind"], "finest_dp": res["h"][0]})
    return pd.DataFrame(rows)
