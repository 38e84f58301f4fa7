"""The answer under every closure (docs/closures.md): the study grid run once per closure
variant of the sediment model, its claims tested under each, and what holds under all.

A claim is robust where its verdict is the same under every closure: "holds under every
closure" or "refuted under every closure". Where one closure says holds and another
refuted, the claim "depends on the closure"; where the verdicts are otherwise mixed with
"not resolved", the claim is "not resolved" (some closure leaves it open). The optimum's
robust statement is the union of the sets of cases not distinguishable from the least
under each closure, and whether one case is the least under every closure.
"""

import json

import numpy as np
import pandas as pd
import xarray as xr

from dam_scour.analysis.claims import NOT_RESOLVED, claims_table
from dam_scour.analysis.database import case_table, optimum
from dam_scour.analysis.surface import (
    MM,
    range_text,
    region_summary,
    study_surface,
    surface_statement,
)
from dam_scour.case import case_label

HOLDS_EVERYWHERE = "holds under every closure"
REFUTED_EVERYWHERE = "refuted under every closure"
DEPENDS = "depends on the closure"
WHOLE_GRID_PREFIX = "farthest case"  # analysis/claims.py: the case a grid-wide claim turns on


def closure_study(studies: dict, variants: dict) -> xr.Dataset:
    """The studies of the closure variants ({name: study dataset}, the grid and K of
    each the same) along a `closure` dimension; `variants`: {name: its --set list}."""
    names = list(studies)
    ds = xr.concat([studies[n] for n in names], dim=pd.Index(names, name="closure"),
                   combine_attrs="override")
    ds["closure"].attrs.update(long_name="closure variant of the sediment model "
                                         "(docs/closures.md)")
    ds.attrs["closure_sets"] = json.dumps({n: list(variants.get(n, [])) for n in names})
    ds.attrs["title"] = ("Dam-break scour behind a protective apron and end barrier: the "
                         "study under each closure of the sediment model")
    return ds


def closure_envelope(studies: dict, name="max_scour_depth", instant=None) -> pd.DataFrame:
    """Per case, the least and the largest ensemble mean of the figure of merit over the
    closure variants (the model's spread beside the realizations')."""
    means = pd.concat([case_table(ds, name, instant).set_index(
        ["apron_length", "barrier_height"])["mean"].rename(n) for n, ds in studies.items()],
        axis=1)
    return pd.DataFrame({"low": means.min(axis=1), "high": means.max(axis=1)}).reset_index()


def closure_claims(studies: dict, **claim_options) -> pd.DataFrame:
    """The claims table (analysis/claims.py) of every closure variant, one column
    `closure` added in front."""
    tables = []
    for name, ds in studies.items():
        table = claims_table(ds, **claim_options)
        table.insert(0, "closure", name)
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


def robust_verdict(verdicts) -> str:
    kinds = set(verdicts)
    if kinds == {"holds"}:
        return HOLDS_EVERYWHERE
    if kinds == {"refuted"}:
        return REFUTED_EVERYWHERE
    if {"holds", "refuted"} <= kinds:
        return DEPENDS
    return NOT_RESOLVED


def robust_claims(table: pd.DataFrame, confidence=0.95, design_margin=None) -> pd.DataFrame:
    """Per claim and case of closure_claims: the robust verdict, how many closures say
    each verdict, the closures that disagree with the first (the reference), the
    effect's range over the closures with the widest interval, and the effect pooled
    over the closures as a random effect with its prediction interval for a further
    closure and the verdict it gives (pooled_effect, pooled_verdict; design_margin in m
    for the claims of no effect)."""
    design_margin_mm = None if design_margin is None else design_margin * 1000.0
    rows = []
    # a claim over the whole grid names, as its case, the case that decides it (the
    # farthest from the claim), which may differ between closures: one row for all
    scope = table.case.where(~table.case.str.startswith(WHOLE_GRID_PREFIX), "all cases")
    for (claim, case), g in table.assign(scope=scope).groupby(["claim", "scope"],
                                                               sort=False):
        reference = g.verdict.iloc[0]
        holds_if = g.holds_if.iloc[0] if "holds_if" in g else None
        # a time of the farthest case differs in case between closures: not pooled
        poolable = holds_if in ("negative", "positive", "inside the margin")
        pooled = (pooled_effect(g.value, g.ci_low, g.ci_high, confidence,
                                2 * confidence - 1 if holds_if == "inside the margin"
                                else None) if poolable else None)
        rows.append({
            "claim": claim, "case": case, "quantity": g.quantity.iloc[0],
            "robust": robust_verdict(g.verdict),
            "holds": int((g.verdict == "holds").sum()),
            "refuted": int((g.verdict == "refuted").sum()),
            "not_resolved": int((g.verdict == NOT_RESOLVED).sum()),
            "closures": len(g),
            "differs_under": ", ".join(g.closure[g.verdict != reference]),
            "value_min": g.value.min(), "value_max": g.value.max(),
            "ci_low_min": g.ci_low.min(), "ci_high_max": g.ci_high.max(),
            "units": g.units.iloc[0],
            "pooled_verdict": pooled_verdict(pooled, holds_if, design_margin_mm),
            **{k: (pooled or {}).get(k, np.nan) for k in (
                "pooled", "pooled_low", "pooled_high", "tau", "prediction_low",
                "prediction_high", "closures_pooled")},
        })
    return pd.DataFrame(rows)


POOLED_HOLDS = "holds for a further closure"
POOLED_REFUTED = "refuted for a further closure"
NOT_POOLED = "not pooled"


def pooled_effect(values, lows, highs, confidence=0.95, interval_confidence=None):
    """The effect pooled over closures with the closure as a random effect: each
    closure's effect with the standard error its interval implies (read as normal, which
    makes it wider than a Student-t reading at K = 3, so the pooled interval errs wide),
    DerSimonian & Laird's (1986) between-closure variance tau^2 (statsmodels'
    combine_effects, method "chi2"), the pooled mean and its interval, and the
    prediction interval for the effect under a further closure of the same kind,
    mu +- t(k - 2) sqrt(tau^2 + se(mu)^2) (Higgins, Thompson & Spiegelhalter 2009,
    J. R. Stat. Soc. A 172:137-159). `interval_confidence`: the level of the given
    intervals (that of an equivalence test's, 2 confidence - 1). None with fewer than
    three closures with an interval."""
    from scipy import stats
    from statsmodels.stats.meta_analysis import combine_effects

    v, lo, hi = (np.asarray(a, dtype=float) for a in (values, lows, highs))
    ok = np.isfinite(v) & np.isfinite(lo) & np.isfinite(hi) & (hi > lo)
    if ok.sum() < 3:
        return None
    z = stats.norm.ppf(0.5 + 0.5 * (interval_confidence or confidence))
    se = (hi[ok] - lo[ok]) / (2.0 * z)
    res = combine_effects(v[ok], se**2, method_re="chi2", use_t=False)
    mu, se_mu, tau2 = float(res.mean_effect_re), float(res.sd_eff_w_re), float(res.tau2)
    if tau2 <= 0.0:  # DerSimonian & Laird truncate at zero; statsmodels does not
        mu, se_mu, tau2 = float(res.mean_effect_fe), float(res.sd_eff_w_fe), 0.0
    k = int(ok.sum())
    q = stats.norm.ppf(0.5 + 0.5 * confidence)
    half = stats.t.ppf(0.5 + 0.5 * confidence, k - 2) * np.sqrt(tau2 + se_mu**2)
    return {"pooled": mu, "pooled_low": mu - q * se_mu, "pooled_high": mu + q * se_mu,
            "tau": float(np.sqrt(tau2)), "prediction_low": float(mu - half),
            "prediction_high": float(mu + half), "closures_pooled": k}


def pooled_verdict(pooled, holds_if, margin_mm=None):
    """The verdict of a claim for a further closure, from its prediction interval: holds
    or refuted where that interval excludes zero on one side (for a claim of no effect:
    holds where it lies inside +-margin, refuted where it excludes zero)."""
    if pooled is None:
        return NOT_POOLED
    lo, hi = pooled["prediction_low"], pooled["prediction_high"]
    if holds_if == "inside the margin":
        if margin_mm is not None and -margin_mm < lo and hi < margin_mm:
            return POOLED_HOLDS
        return POOLED_REFUTED if lo > 0 or hi < 0 else NOT_RESOLVED
    if hi < 0:
        return POOLED_HOLDS if holds_if == "negative" else POOLED_REFUTED
    if lo > 0:
        return POOLED_REFUTED if holds_if == "negative" else POOLED_HOLDS
    return NOT_RESOLVED


def closure_optimum(studies: dict, **optimum_options) -> dict:
    """The optimum under each closure, the union of their indistinguishable sets, and
    the case that is the least under every closure (None where none is)."""
    per = {name: optimum(ds, **optimum_options) for name, ds in studies.items()}
    union, least = {}, set()
    for best in per.values():
        least.add((best["apron_length"], best["barrier_height"]))
        for case in best["indistinguishable"]:
            union[(case["apron_length"], case["barrier_height"])] = case["ratio_L_over_H"]
    always = next(iter(least)) if len(least) == 1 else None
    if always is not None:
        statement = (f"the least mean under every closure: {case_label(*always)}; "
                     f"{len(union)} case(s) not distinguishable from the least under some "
                     "closure")
    else:
        statement = (f"no case is the least under every closure ({len(least)} differ); "
                     f"{len(union)} case(s) not distinguishable from the least under some "
                     "closure")
    recommended = {(b["recommended"]["apron_length"], b["recommended"]["barrier_height"])
                   for b in per.values() if "recommended" in b}
    same_design = (next(iter(recommended)) if len(recommended) == 1
                   and all("recommended" in b for b in per.values()) else None)
    if recommended:
        statement += ("; recommended under every closure: " + case_label(*same_design)
                      if same_design is not None else
                      f"; the recommended design depends on the closure ({len(recommended)} "
                      "differ)")
    return {
        "closures": list(per),
        "least_under_every_closure": (None if always is None else
                                      {"apron_length": always[0],
                                       "barrier_height": always[1]}),
        "recommended_under_every_closure": (None if same_design is None else
                                            {"apron_length": same_design[0],
                                             "barrier_height": same_design[1]}),
        "indistinguishable_union": [{"apron_length": a, "barrier_height": b,
                                     "ratio_L_over_H": r}
                                    for (a, b), r in sorted(union.items())],
        "statement": statement,
        "per_closure": {name: {k: best.get(k) for k in ("apron_length", "barrier_height",
                                                        "value", "resolved", "recommended",
                                                        "statement")}
                        for name, best in per.items()},
    }


def closure_surfaces(studies: dict, **surface_options) -> dict:
    """The response surface of each closure's study (analysis/surface.py): its least
    point and ratio with their intervals and its design region, and the region common
    to every closure (the fine-grid points inside every closure's region; None where
    none is)."""
    per, inside = {}, []
    for name, ds in studies.items():
        summary, fields = study_surface(ds, **surface_options)
        if "case_checks" not in summary:  # one case: no surface
            return {"per_closure": {}, "common_region": None,
                    "statement": summary["statement"]}
        summary["statement"] = surface_statement(summary)
        per[name] = {k: summary[k] for k in (
            "apron_length", "barrier_height", "ratio_L_over_H", "apron_length_ci",
            "barrier_height_ci", "ratio_L_over_H_ci", "probability_no_barrier", "region",
            "recommended", "statement")}
        inside.append(fields["in_design_region"].values.astype(bool))
    common = np.logical_and.reduce(inside)
    LL, HH = np.meshgrid(fields.apron_length.values, fields.barrier_height.values,
                         indexing="ij")
    region = region_summary(LL.ravel(), HH.ravel(), np.flatnonzero(common.ravel()), common.size)
    return {"per_closure": per, "common_region": region,
            "statement": ("a design region common to every closure: L "
                          f"{range_text(region['apron_length'], 1.0, ' m')}, H "
                          f"{range_text(region['barrier_height'], MM, ' mm')}"
                          if region["points"] else
                          "no design region common to every closure")}
