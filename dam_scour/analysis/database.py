"""The experiment database: the gathered study dataset (results/study.nc).

A small API used by the figure scripts, the query command and users:
    ds = open_study("results/study.nc")
    select(ds, L=0.5, H=0.025, time=1.8)        -> an xarray selection
    max_scour_table(ds)                          -> pandas DataFrame, one row per case
    case_table(ds, name, instant)                -> ensemble statistics of a figure of merit
    bed_profile(ds, L=0.5, H=0.025, time=1.8)    -> pandas Series z_b(x) (ensemble mean)
    optimum(ds)                                  -> dict: the least case and its confidence
Short names: L = apron_length, H = barrier_height (0 = no barrier).
"""

import numpy as np
import pandas as pd
import xarray as xr
from scipy import stats

from dam_scour.analysis.ensemble import (
    NOT_RESOLVED,
    case_samples,
    compare,
    equivalence_interval,
    equivalent,
    indistinguishable,
    pooled_variance,
    probability_least,
    probability_within_margin,
    t_interval,
    welch_interval,
)
from dam_scour.case import barrier_label, case_label  # noqa: F401 (part of this API)
from dam_scour.errors import InputError
from dam_scour.scene import suggest

ALIASES = {"L": "apron_length", "H": "barrier_height", "t": "time", "time": "time",
           "apron_length": "apron_length", "barrier_height": "barrier_height", "x": "x",
           "r": "realization", "realization": "realization", "instant": "instant"}


def open_study(path) -> xr.Dataset:
    return xr.open_dataset(path)


EXACT = ("apron_length", "barrier_height", "realization")
UNITS = {"apron_length": "m", "barrier_height": "m", "time": "s", "x": "m", "instant": "s",
         "realization": ""}


def _indexers(ds, where):
    out = {}
    usable = [k for k, d in ALIASES.items() if d in ds.dims]
    for key, value in where.items():
        if value is None:
            continue
        dim = ALIASES.get(key)
        if dim is None or dim not in ds.dims:
            raise InputError(key, f"unknown selector (this dataset has {', '.join(usable)})"
                                  + suggest(key, usable))
        out[dim] = value
    return out


def _exact_value(ds, dim, value, key):
    """The coordinate value of `dim` equal to `value` within round-off, or a clear error
    listing the values there are (and the metres of a value given in millimetres)."""
    have = ds[dim].values
    close = np.isclose(have, value, rtol=1e-9, atol=1e-12)
    if close.any():
        return have[np.argmax(close)]
    listed = ", ".join(f"{v:g}" for v in have)
    hint = ""
    if UNITS[dim] == "m" and np.isclose(have, value / 1000).any():
        hint = f"; lengths are in metres: did you mean {value / 1000:g}?"
    raise InputError(key, f"{value:g} {UNITS[dim]} is not in the study (it has {listed})"
                          + hint)


def _check_in_range(ds, dim, value, key):
    """A nearest-value selector must lie within the stored range (to half a spacing):
    time = 5 in a 2 s run is a mistake, not 2.0."""
    have = np.asarray(ds[dim].values, dtype=float)
    half = 0.5 * float(np.min(np.diff(have))) if have.size > 1 else 0.0
    if not have[0] - half <= value <= have[-1] + half:
        raise InputError(key, f"{value:g} {UNITS[dim]} is outside the stored range "
                              f"[{have[0]:g}, {have[-1]:g}] {UNITS[dim]}".rstrip())
    return value


def select(ds, **where):
    """Select by L / H / r / time / x / instant; L, H and r must be values of the study
    (within round-off), time, x and instant take the nearest within the stored range."""
    idx = _indexers(ds, where)
    keys = {ALIASES[k]: k for k in where if k in ALIASES}
    exact = {d: _exact_value(ds, d, v, keys[d]) for d, v in idx.items() if d in EXACT}
    near = {k: _check_in_range(ds, k, v, keys[k]) for k, v in idx.items() if k not in exact}
    out = ds.sel(exact) if exact else ds
    return out.sel(near, method="nearest") if near else out


def figure_of_merit(ds, name="max_scour_depth", instant=None) -> xr.DataArray:
    """One figure of merit per case and realization (apron_length, barrier_height,
    realization); `instant` (s) picks the instant of the *_at_instant ones."""
    if name not in ds:
        raise InputError("figure_of_merit", f"unknown: '{name}'" + suggest(name, ds.data_vars))
    values = ds[name]
    if "instant" in values.dims:
        if instant is None:
            raise InputError("figure_of_merit_instant", f"'{name}' needs an instant")
        values = values.sel(instant=instant, method="nearest")
    if "realization" not in values.dims:  # a database of single runs
        values = values.expand_dims(realization=[0], axis=-1)
    return values.transpose("apron_length", "barrier_height", "realization")


def case_table(ds, name="max_scour_depth", instant=None, confidence=0.95) -> pd.DataFrame:
    """One row per case: L, H, the ensemble mean, standard deviation, t-interval and
    number of realizations of a figure of merit."""
    mean, std, lo, hi, n = t_interval(figure_of_merit(ds, name, instant), confidence)
    table = xr.Dataset({"mean": mean, "std": std, "ci_low": lo, "ci_high": hi,
                        "n": n}).to_dataframe().reset_index()
    return table.sort_values(["apron_length", "barrier_height"]).reset_index(drop=True)


def max_scour_table(ds) -> pd.DataFrame:
    """One row per case: L, H, the ensemble mean of the max scour depth over the
    analysis window with its spread, and when and where (means over realizations)."""
    table = case_table(ds).rename(columns={"mean": "max_scour_depth",
                                           "std": "max_scour_depth_std",
                                           "ci_low": "max_scour_depth_ci_low",
                                           "ci_high": "max_scour_depth_ci_high",
                                           "n": "realizations"})
    for extra in ("max_scour_time", "max_scour_location", "max_scour_depth_uncertainty"):
        if extra in ds:
            v = ds[extra]
            v = v.mean("realization") if "realization" in v.dims else v
            table = table.merge(v.to_dataframe(name=extra)[[extra]].reset_index(),
                                on=["apron_length", "barrier_height"], how="left")
    return table


def bed_profile(ds, L, H, time, realization=None) -> pd.Series:
    """z_b(x) of one case at one time: one realization, or the ensemble mean."""
    sel = select(ds, L=L, H=H, time=time)["bed_elevation"]
    if "realization" in sel.dims:
        sel = sel.mean("realization") if realization is None else sel.sel(
            realization=realization)
    return sel.to_series().dropna()


def _ratio(L, H):
    return (L / H) if H > 0 else None


def optimum(ds, name="max_scour_depth", instant=None, confidence=0.95, margin=0.0,
            n_draws=10000, seed=0, design_margin=None, cost=None,
            design_probability=0.9) -> dict:
    """The least case by the ensemble mean of a figure of merit, with its confidence:
    the probability that each case is the least (ensemble.probability_least) and the
    cases not distinguishable from it at `confidence` (Welch's t-test) or closer to it
    than `margin`. `resolved` is true only when that set is the best case alone and the
    best case is the least in at least `confidence` of the draws: fourteen pairwise tests
    can each pass while together they leave another case a fair chance of being least."""
    values = figure_of_merit(ds, name, instant)
    samples = case_samples(values)
    table = case_table(ds, name, instant, confidence).dropna(subset=["mean"])
    row = table.loc[table["mean"].idxmin()]
    L, H = float(row["apron_length"]), float(row["barrier_height"])
    prob = probability_least(samples, n_draws, seed)
    same = indistinguishable(samples, (L, H), confidence, margin)
    means = {(float(r.apron_length), float(r.barrier_height)): float(r["mean"])
             for _, r in table.iterrows()}
    scour = case_table(ds, "max_scour_depth", None, confidence)
    best_scour = scour[(scour.apron_length == L) & (scour.barrier_height == H)]["mean"]
    k = int(values.sizes["realization"])
    out = {
        "apron_length": L, "barrier_height": H,
        "max_scour_depth": float(best_scour.iloc[0]),
        "ratio_L_over_H": _ratio(L, H),
        "figure_of_merit": name, "instant": instant,
        "value": float(row["mean"]), "value_std": _finite(row["std"]),
        "value_ci": [_finite(row["ci_low"]), _finite(row["ci_high"])],
        "realizations": k, "confidence": confidence, "equivalence_margin": margin,
        # the chance that this case is the least, from the draws of the case means
        "probability": prob[(L, H)],
        "resolved": len(same) == 1 and (prob[(L, H)] or 0.0) >= confidence,
        "probability_least": [
            {"apron_length": a, "barrier_height": b, "ratio_L_over_H": _ratio(a, b),
             "probability": p}
            for (a, b), p in sorted(prob.items(), key=lambda kv: -(kv[1] or 0.0))],
        "indistinguishable": [
            {"apron_length": a, "barrier_height": b, "ratio_L_over_H": _ratio(a, b),
             "mean": means[(a, b)], "p_value": _finite(p)}
            for (a, b), p in sorted(same.items(), key=lambda kv: means[kv[0]])],
    }
    if design_margin is not None:
        out["design_margin"] = design_margin
        out["equivalent_to_least"] = equivalent_cases(samples, (L, H), means, design_margin,
                                                      confidence)
        out["design_probability"] = design_probability
        within = probability_within_margin(samples, design_margin, n_draws, seed)
        out["probability_within_margin"] = [
            {"apron_length": a, "barrier_height": b, "ratio_L_over_H": _ratio(a, b),
             "mean": means[(a, b)], "probability": p}
            for (a, b), p in sorted(within.items(), key=lambda kv: means[kv[0]])]
    if cost is not None and design_margin is not None:
        out["cost_rule"] = dict(cost)
        out["recommended"] = recommended_case(out, samples, cost, confidence)
    out["statement"] = optimum_statement(out)
    return out


def structure_cost(L, H, cost) -> float:
    """The cost of the structure a case builds by the cost rule (params/study.yaml
    `cost`): per_m_apron per metre of apron plus per_m_barrier_height per metre of
    barrier height."""
    return float(cost["per_m_apron"]) * L + float(cost["per_m_barrier_height"]) * H


def recommended_case(best, samples, cost, confidence=0.95) -> dict:
    """The smallest good design: the cheapest case (structure_cost) among the least-mean
    case, those equivalent to it within the design margin (two one-sided tests) and
    those within the margin of the best with at least `design_probability` (from the
    draws of the case means); a tie in cost goes to the smaller mean. A case that is only
    "not distinguishable" is not good enough: the fewer the realizations, the more cases
    are, and the cheaper the design would get. Where the least-mean case is the
    cheapest good one, `to_settle` lists the cheaper cases with the realizations per
    case that would settle each (different or equivalent) at the measured spread."""
    least = (best["apron_length"], best["barrier_height"])
    margin, level = best["design_margin"], best["design_probability"]
    good = {least: "the least mean"}
    for c in best["probability_within_margin"]:
        if c["probability"] is not None and c["probability"] >= level:
            good.setdefault((c["apron_length"], c["barrier_height"]),
                            f"within +-{margin * 1000:g} mm of the best with probability "
                            f"{c['probability']:.2f} (>= {level:g})")
    for c in best.get("equivalent_to_least", []):
        # equivalence is the stronger statement: it bounds the loss by the margin
        good[(c["apron_length"], c["barrier_height"])] = (
            f"equivalent to the least within +-{margin * 1000:g} mm")
    means = {k: float(v.mean()) for k, v in samples.items()}
    key = min(good, key=lambda k: (round(structure_cost(*k, cost), 12), means[k]))
    d, lo, hi = welch_interval(samples[key], samples[least], confidence)
    c_best, c_key = structure_cost(*least, cost), structure_cost(*key, cost)
    out = {"apron_length": key[0], "barrier_height": key[1],
           "ratio_L_over_H": _ratio(*key), "mean": means[key], "standing": good[key],
           "difference": float(d), "difference_ci": [_finite(lo), _finite(hi)],
           "cost": c_key, "least_cost": c_best,
           "saving": (c_best - c_key) / c_best if c_best > 0 else 0.0,
           "candidates": len(good), "to_settle": [],
           # its chance of lying within the design margin of the best (None at K = 1)
           "probability_within_margin": next(
               (c["probability"] for c in best["probability_within_margin"]
                if (c["apron_length"], c["barrier_height"]) == key), None)}
    if key == least:
        spread = pooled_std(samples)
        for other in sorted(samples, key=lambda k: structure_cost(*k, cost)):
            if round(structure_cost(*other, cost), 12) >= round(c_best, 12) or compare(
                    samples[other], samples[least], margin, confidence) != NOT_RESOLVED:
                continue
            out["to_settle"].append({
                "apron_length": other[0], "barrier_height": other[1],
                "difference": float(means[other] - means[least]),
                "realizations": realizations_to_settle(
                    means[other] - means[least], spread, margin, confidence,
                    fewest=max(samples[other].size, samples[least].size) + 1)})
    return out


def pooled_std(samples) -> float:
    """The realizations' standard deviation pooled over the cases (NaN with K = 1)."""
    return float(np.sqrt(pooled_variance(samples)[0]))


def realizations_to_settle(difference, spread, margin, confidence=0.95, most=1000,
                           fewest=2):
    """The realizations K per case (both cases alike, from `fewest` on) at which a
    difference of the measured size with the measured spread would be settled: the
    (2 confidence - 1) interval inside +-margin (equivalent) or the confidence interval
    clear of zero (different), as ensemble.compare judges; None when beyond `most` or no
    spread is measured."""
    d = abs(float(difference))
    if not np.isfinite(spread) or not np.isfinite(d):
        return None
    if spread == 0:
        return fewest
    for k in range(fewest, most + 1):
        se = spread * np.sqrt(2.0 / k)
        dof = 2 * k - 2
        if stats.t.ppf(confidence, dof) * se < margin - d:
            return k
        if stats.t.ppf(0.5 + 0.5 * confidence, dof) * se < d:
            return k
    return None


def recommended_statement(best) -> str:
    """'L = 0.50 m, H = 25 mm: equivalent to the least within +-2 mm, 30 % less
    structure than the least-mean case (L = ..., H = ...)'."""
    rec = best["recommended"]
    label = case_label(rec["apron_length"], rec["barrier_height"])
    least = case_label(best["apron_length"], best["barrier_height"])
    if rec["standing"] == "the least mean":
        others = rec["candidates"] - 1
        p = rec.get("probability_within_margin")
        within = (f" (within +-{best['design_margin'] * 1000:g} mm of the best with "
                  f"probability {p:.2f})" if p is not None else "")
        text = (f"recommended: {label}, the least mean{within}; " +
                (f"none of the {others} case(s) as good costs less" if others
                 else "no cheaper case is known to be as good"))
        settle = [c for c in rec.get("to_settle", []) if c["realizations"] is not None]
        if settle:
            c = settle[0]
            text += (f" (the cheapest open one, "
                     f"{case_label(c['apron_length'], c['barrier_height'])}, would be settled "
                     f"by about {c['realizations']} realizations a case at the measured "
                     "spread)")
        return text
    units = "mm" if best["figure_of_merit"].endswith(("depth", "height")) else ""
    scale = 1000.0 if units else 1.0
    lo, hi = rec["difference_ci"]
    interval = (f" (difference {rec['difference'] * scale:+.1f} {units}, "
                f"{best['confidence'] * 100:g} % interval [{lo * scale:+.1f}, "
                f"{hi * scale:+.1f}])" if lo is not None and hi is not None else "")
    return (f"recommended: {label}: {rec['standing']}{interval}, "
            f"{rec['saving'] * 100:.0f} % less structure than the least-mean case ({least})")


def _finite(v):
    v = float(v)
    return v if np.isfinite(v) else None


def equivalent_cases(samples, best, means, design_margin, confidence=0.95):
    """The cases equivalent to the best within +-design_margin (two one-sided tests,
    ensemble.equivalent), with the equivalence interval of their difference from it."""
    out = []
    for key, v in sorted(samples.items(), key=lambda kv: means.get(kv[0], np.inf)):
        if key == best or not equivalent(v, samples[best], design_margin, confidence):
            continue
        d, lo, hi = equivalence_interval(v, samples[best], confidence)
        out.append({"apron_length": key[0], "barrier_height": key[1],
                    "ratio_L_over_H": _ratio(*key), "mean": means[key],
                    "difference": d, "equivalence_interval": [lo, hi]})
    return out


def optimum_statement(best) -> str:
    """One sentence a report can quote, with the cases equivalent to the least where a
    design margin was given."""
    text = _ranking_statement(best)
    same = best.get("equivalent_to_least")
    if same:
        text += (f"; {len(same)} case(s) equivalent to it within "
                 f"+-{best['design_margin'] * 1000:g} mm")
    if "recommended" in best:
        text += "; " + recommended_statement(best)
    return text


def _ranking_statement(best) -> str:
    label = case_label(best["apron_length"], best["barrier_height"])
    if best["realizations"] < 2:
        return (f"least {best['figure_of_merit']}: {label} (one realization per case: "
                f"no spread measured, the ranking is not resolved)")
    pct = f"{best['confidence'] * 100:g} %"
    if best["resolved"]:
        return (f"least {best['figure_of_merit']}: {label}, resolved at {pct} from every "
                f"other case")
    others = len(best["indistinguishable"]) - 1
    if others == 0:
        return (f"not resolved: {label} has the least ensemble mean and differs from every "
                f"other case at {pct} (each pair alone), but is the least in only "
                f"{best['probability'] * 100:.0f} % of "
                f"the draws of the case means ({pct} needed)")
    return (f"not resolved: {label} has the least ensemble mean, but {others} other "
            f"case(s) are not distinguishable from it at {pct}")


def parse_where(text: str) -> dict:
    """'L=0.5,H=0.025,time=1.8' -> {'L': 0.5, 'H': 0.025, 'time': 1.8}."""
    out = {}
    if not text:
        return out
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError("--where", f"expected key=value, got '{item}'")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise InputError("--where", f"{key.strip()}: '{value}' is not a number") from None
    return out


def summary(ds) -> str:
    """What a dataset holds, for a query without a selection: dimensions, variables with
    units, the case table of a study, and how to select."""
    lines = ["dimensions: " + ", ".join(f"{d} ({n})" for d, n in ds.sizes.items())]
    for name, values in ds.coords.items():
        if name in ds.dims and values.size:
            unit = values.attrs.get("units", "")
            lines.append(f"  {name}: {float(values.min()):g} to {float(values.max()):g} {unit}")
    lines.append(f"variables ({len(ds.data_vars)}):")
    for name, var in ds.data_vars.items():
        dims = ", ".join(var.dims) or "scalar"
        lines.append(f"  {name} ({dims}) [{var.attrs.get('units', '')}]")
    if "max_scour_depth" in ds and "apron_length" in ds.dims:
        table = case_table(ds)
        lines += ["", "max_scour_depth per case (m):", table.to_string(index=False)]
    lines += ["", "select with --where L=0.5,H=0.025,time=1.8 (m, m, s) and --var NAME; "
                  "--all prints everything"]
    return "\n".join(lines)


def query_table(ds, where=None, var=None) -> pd.DataFrame:
    """The selection as a flat table (one column per variable)."""
    sel = select(ds, **(where or {}))
    if var is not None:
        if var not in sel.data_vars:
            raise InputError("--var", f"unknown variable '{var}'" + suggest(
                var, sel.data_vars))
        sel = sel[[var]]
    if not sel.dims:  # a single value: one row with its coordinates
        row = {c: sel[c].item() for c in sel.coords}
        row.update({v: sel[v].item() for v in sel.data_vars})
        return pd.DataFrame([row])
    return sel.to_dataframe().reset_index()

