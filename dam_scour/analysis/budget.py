"""The speed-accuracy trade of the ladder: discretisation error and sampling error of
each level and ensemble size against its cost, and the time-step and sound-speed knobs
judged as ensembles."""

import math

import numpy as np
import pandas as pd

from dam_scour.analysis.ensemble import welch_interval
from dam_scour.analysis.gci import coarse_uncertainty


def discretisation_error(summary, gci):
    """Per (case, dp): the estimated discretisation uncertainty of the ensemble mean.
    Where the ladder has an observed order: the GCI at the finest level, and at a coarser
    one coarse_uncertainty (1.25 x its distance from the extrapolated value plus the
    finest level's GCI), so that the estimate never favours a coarser level for the
    safety factor the finest one carries. Where the two finest levels agree within their
    spread (ladder_steps: 'converged within spread'): the bound of their step at the
    finest level, and coarse_uncertainty about the finest mean at a coarser one. Else the
    distance from the finest level's mean (the finest level's own error is then unknown:
    NaN)."""
    out = []
    for _, row in summary.iterrows():
        g = gci[gci.case == row.case]
        ext = float(g.extrapolated.iloc[0]) if len(g) else np.nan
        finest = summary[summary.case == row.case].dp.min()
        if len(g) and g.verdict.iloc[0] == "converged within spread":
            # the two finest levels agree: the bound of their step is the finest level's
            # error, and a coarser level is judged against the finest mean
            fine = float(g.uncertainty_bound.iloc[0])
            ref = float(summary[(summary.case == row.case)
                                & (summary.dp == finest)].max_scour_depth.iloc[0])
            err = fine if row.dp == finest else coarse_uncertainty(row.max_scour_depth,
                                                                     ref, fine)
        elif np.isfinite(ext) and g.kind.iloc[0] in ("monotone", "converged"):
            fine = float(g.uncertainty.iloc[0])
            err = fine if row.dp == finest else coarse_uncertainty(row.max_scour_depth,
                                                                     ext, fine)
        else:
            ref = summary[(summary.case == row.case) & (summary.dp == finest)]
            err = (np.nan if row.dp == finest
                   else abs(row.max_scour_depth - float(ref.max_scour_depth.iloc[0])))
        out.append(err)
    return np.asarray(out)


def budget_table(summary, gci, z=1.96):
    """The speed-accuracy trade with two knobs: for each case, level dp and ensemble size
    k = 1..K measured there, the cost of k runs (core-seconds: one thread each) and the
    total uncertainty of the ensemble mean, sqrt(discretisation^2 + sampling^2), with the
    sampling part z s_dp / sqrt(k) from the level's measured spread s_dp."""
    rows = []
    disc = discretisation_error(summary, gci)
    for (_, row), d in zip(summary.iterrows(), disc, strict=True):
        for k in range(1, int(row.realizations) + 1):
            sampling = z * row.max_scour_depth_std / math.sqrt(k)
            rows.append({"case": row.case, "dp": row.dp, "k": k,
                         "cost_core_s": k * row.wall_time_s,
                         "discretisation": d, "sampling": sampling,
                         "total": math.hypot(d, sampling)})
    return pd.DataFrame(rows)


# each knob and its most conservative value: the smallest time step, the stiffest water,
# the smoothest kernel
KNOB_REFERENCE = {"cfl": min, "coefsound": max, "coefh": max}


def knob_summary(runs, base, confidence=0.95, margin=0.0):
    """The speed-accuracy knobs judged as ensembles: for each knob of `base` (cfl,
    coefsound, coefh) and value, with the other knobs at their base setting (base: the
    scene's), the number of runs and of unstable ones, the mean and spread of the maximum
    scour depth, its difference from the knob's most conservative value
    (KNOB_REFERENCE) with the Welch interval, whether that difference is resolved (the
    interval excludes zero and the difference exceeds `margin`), the water's largest and
    99.9th-percentile density errors, and the cost (steps, wall time, the speed-up over
    the conservative value).

    `runs`: one row per run with a column per knob of `base`, status, max_scour_depth,
    steps, wall_time_s, max_density_error_water (the knob study's summary.json)."""
    rows = []
    for knob in base:
        others = [k for k in base if k != knob]
        same = runs[np.logical_and.reduce([np.isclose(runs[k], base[k]) for k in others])]
        reference = KNOB_REFERENCE[knob](same[knob].unique())
        ok = same[same.status == "ok"]
        ref = ok[np.isclose(ok[knob], reference)]
        for value, group in same.groupby(knob):
            good = ok[np.isclose(ok[knob], value)]
            s = good.max_scour_depth.to_numpy()
            d, lo, hi = (welch_interval(s, ref.max_scour_depth.to_numpy(), confidence)
                         if s.size and len(ref) else (np.nan, np.nan, np.nan))
            if value == reference:
                verdict = "reference"
            elif not (np.isfinite(lo) and np.isfinite(hi)):
                verdict = "not resolved"  # fewer than two stable runs on a side
            else:
                verdict = ("resolved" if (lo > 0.0 or hi < 0.0) and abs(d) > margin
                           else "not resolved")
            rows.append({
                "knob": knob, "value": value, **{k: base[k] for k in others},
                "runs": len(group),
                "unstable": int((group.status != "ok").sum()),
                "max_scour_depth_mean": s.mean() if s.size else np.nan,
                "max_scour_depth_std": s.std(ddof=1) if s.size > 1 else np.nan,
                "difference_from_reference": d, "difference_ci_low": lo,
                "difference_ci_high": hi, "verdict": verdict,
                "max_density_error_water": good.max_density_error_water.max(),
                # the bulk's (99.9th percentile): the figure a knob degrades first
                "density_error_water_p999": (good.density_error_water_p999.max()
                                             if "density_error_water_p999" in good
                                             else np.nan),
                "steps_mean": good.steps.mean(), "wall_time_s_mean": good.wall_time_s.mean(),
                "speedup_over_reference": ref.wall_time_s.mean() / good.wall_time_s.mean(),
            })
    return pd.DataFrame(rows)
