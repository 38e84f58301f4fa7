"""Ensemble statistics of the study's figures of merit (docs/uncertainty.md).

Each case runs as K realizations that differ only in a seeded, negligible perturbation
of the initial particle positions; the surge is chaotic, so each run is one sample of the
case's figure of merit. Here: the ensemble mean, standard deviation and Student-t
confidence interval of each case; the probability that each case is the least (a
bootstrap over the realizations of every case); the cases not distinguishable from the
least at the confidence level (Welch's two-sample t-test).
"""

import numpy as np
import xarray as xr
from scipy import stats

CASE_DIMS = ("apron_length", "barrier_height")


def t_interval(values, confidence=0.95, dim="realization"):
    """Mean, sample standard deviation (ddof 1), and the Student-t confidence interval of
    the mean over `dim`, ignoring NaN; with fewer than two samples std and interval are
    NaN (one realization has no spread)."""
    n = values.count(dim)
    mean = values.mean(dim)
    std = values.std(dim, ddof=1).where(n >= 2)
    t = xr.apply_ufunc(lambda k: stats.t.ppf(0.5 + 0.5 * confidence, np.maximum(k - 1, 1)),
                       n)
    half = (t * std / np.sqrt(n)).where(n >= 2)
    return mean, std, mean - half, mean + half, n


# the scalar coordinate the statistics over realizations name in their cell_methods: CF
# wants a dimension or coordinate of the variable there, and a statistic has no
# realization dimension left
ENSEMBLE = "ensemble"


def add_statistics(ds, names, confidence=0.95):
    """<name>_mean, _std, _ci_low, _ci_high over realization for each name, with the units
    and long name of their variable and CF cell_methods ("ensemble: mean", ensemble a
    scalar coordinate of standard_name realization), and n_realizations (finite samples
    per case)."""
    ensemble = xr.DataArray(np.int32(ds.sizes.get("realization", 1)), attrs={
        "standard_name": "realization", "units": "1",
        "long_name": "realizations of each case the ensemble statistics are taken over"})
    for name in names:
        mean, std, lo, hi, _ = t_interval(ds[name], confidence)
        units = ds[name].attrs.get("units", "1")
        long_name = ds[name].attrs.get("long_name", name)
        pct = f"{confidence * 100:g} %"
        interval = f"end of the {pct} t-interval of the mean of"
        for suffix, value, what, method in (
                ("mean", mean, "ensemble mean of", "mean"),
                ("std", std, "ensemble standard deviation of", "standard_deviation"),
                ("ci_low", lo, f"lower {interval}", "mean"),
                ("ci_high", hi, f"upper {interval}", "mean")):
            stat = value.assign_coords({ENSEMBLE: ensemble}).assign_attrs(
                units=units, long_name=f"{what} {long_name}",
                cell_methods=f"{ENSEMBLE}: {method}")
            stat.encoding["coordinates"] = ENSEMBLE
            ds[f"{name}_{suffix}"] = stat
    if names:
        ds["n_realizations"] = ds[names[0]].count("realization").astype("int32").assign_attrs(
            units="1", long_name="realizations with a finite value per case")
    for var in ds.data_vars.values():  # the ensemble coordinate is the statistics' only
        if var.encoding.get("coordinates") != ENSEMBLE:
            var.encoding["coordinates"] = None
    ds.attrs["confidence_level"] = confidence
    return ds


def case_samples(values):
    """A DataArray (apron_length, barrier_height, realization) -> {(L, H): finite samples}."""
    out = {}
    for L in values.apron_length.values:
        for H in values.barrier_height.values:
            v = values.sel(apron_length=L, barrier_height=H).values
            v = v[np.isfinite(v)]
            if v.size:
                out[(float(L), float(H))] = v
    return out


def pooled_variance(samples):
    """The realizations' variance pooled over the cases, sum (K_i - 1) s_i^2 / sum
    (K_i - 1), and its degrees of freedom (0 where no case has two realizations)."""
    dof = sum(v.size - 1 for v in samples.values() if v.size > 1)
    if dof == 0:
        return np.nan, 0
    ss = sum((v.size - 1) * v.var(ddof=1) for v in samples.values() if v.size > 1)
    return float(ss / dof), int(dof)


def mean_draws(samples, n_draws=10000, seed=0):
    """Draws of every case's true mean given its K realizations: the sample mean plus
    s / sqrt(K) times a Student-t variate of K - 1 degrees of freedom, the posterior of
    a normal mean under the usual uninformative prior. Unlike resampling the
    realizations (a bootstrap), it widens properly for K = 2 or 3. None where a case
    has fewer than two realizations (no spread to draw from)."""
    if any(v.size < 2 for v in samples.values()):
        return None
    rng = np.random.default_rng(seed)
    return {key: v.mean() + v.std(ddof=1) / np.sqrt(v.size)
            * rng.standard_t(v.size - 1, n_draws) for key, v in samples.items()}


def probability_least(samples, n_draws=10000, seed=0):
    """P(case has the least true mean): the fraction of draws of the case means
    (mean_draws) in which the case is the least. None for every case where some case
    has one realization."""
    draws = mean_draws(samples, n_draws, seed)
    if draws is None:
        return dict.fromkeys(samples)
    keys = list(draws)
    wins = np.bincount(np.argmin(np.column_stack([draws[k] for k in keys]), axis=1),
                       minlength=len(keys))
    return {key: float(w) / n_draws for key, w in zip(keys, wins, strict=True)}


def probability_within_margin(samples, margin, n_draws=10000, seed=0):
    """P(the case's true mean is within `margin` of the least true mean of all the
    cases), from the draws of the case means (mean_draws): the chance that the case is as
    good as the best for a design. A case known only vaguely has a wide draw and a low
    probability, so ignorance never makes a case look good. None for every case where
    some case has one realization."""
    draws = mean_draws(samples, n_draws, seed)
    if draws is None:
        return dict.fromkeys(samples)
    keys = list(draws)
    table = np.column_stack([draws[k] for k in keys])
    inside = table - table.min(axis=1, keepdims=True) <= margin
    return {key: float(p) for key, p in zip(keys, inside.mean(axis=0), strict=True)}


def welch_p(a, b):
    """Two-sided p-value of Welch's t-test that two cases have the same mean; NaN where
    either has fewer than two samples; 1 where both have no spread and equal means."""
    if a.size < 2 or b.size < 2:
        return np.nan
    if np.ptp(a) == 0 and np.ptp(b) == 0:
        return 1.0 if np.mean(a) == np.mean(b) else 0.0
    return float(stats.ttest_ind(a, b, equal_var=False).pvalue)


def indistinguishable(samples, best, confidence=0.95, margin=0.0):
    """The cases whose mean differs from the best case's by less than the confidence
    level resolves (Welch p > 1 - confidence), or by less than `margin` whatever the
    spread (a difference too small to matter or to measure), the best included; every
    case where the test cannot be made (fewer than two realizations)."""
    out = {}
    best_mean = samples[best].mean()
    for key, v in samples.items():
        p = 1.0 if key == best else welch_p(samples[best], v)
        # NaN (untestable) counts as not resolved
        if not p <= 1.0 - confidence or abs(v.mean() - best_mean) < margin:
            out[key] = p
    return out


def equivalence_interval(a, b, confidence=0.95):
    """mean(a) - mean(b) and the interval of two one-sided tests at `confidence`
    (Schuirmann 1987): the Welch interval at 2 confidence - 1 (90 % for 95 %)."""
    return welch_interval(a, b, 2.0 * confidence - 1.0)


def equivalent(a, b, margin, confidence=0.95):
    """Two cases are equivalent within +-margin when both one-sided tests reject a
    difference of margin or more: the equivalence interval lies inside (-margin, margin).
    False where it cannot be made (fewer than two realizations)."""
    _, lo, hi = equivalence_interval(a, b, confidence)
    return bool(np.isfinite(lo) and np.isfinite(hi) and -margin < lo and hi < margin)


DIFFERENT = "different"
EQUIVALENT = "equivalent"
NOT_RESOLVED = "not resolved"


def compare(a, b, design_margin, confidence=0.95):
    """The standing of two ensembles (docs/uncertainty.md): 'equivalent' where the two
    one-sided tests put mean(a) - mean(b) inside +-design_margin, 'different' where its
    confidence interval excludes zero, else 'not resolved'. A difference both resolved
    and inside the margin is equivalent: for a design it is too small to matter."""
    return _standing(welch_interval, a, b, design_margin, confidence)


def _standing(interval, a, b, design_margin, confidence):
    """compare()'s verdict from an interval function (Welch's or the paired one)."""
    _, elo, ehi = interval(a, b, 2.0 * confidence - 1.0)
    if np.isfinite(elo) and np.isfinite(ehi) and -design_margin < elo and ehi < design_margin:
        return EQUIVALENT
    _, lo, hi = interval(a, b, confidence)
    if np.isfinite(lo) and np.isfinite(hi) and (lo > 0.0 or hi < 0.0):
        return DIFFERENT
    return NOT_RESOLVED


def paired_interval(a, b, confidence=0.95):
    """mean(a - b) and its Student-t interval over pairs (a[i], b[i]) that share a seed:
    a closure variant against the reference, realization by realization. Pairs with a
    NaN are dropped; NaN ends with fewer than two pairs."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    d = d[np.isfinite(d)]
    if d.size < 2:
        return (float(d.mean()) if d.size else np.nan), np.nan, np.nan
    half = stats.t.ppf(0.5 + 0.5 * confidence, d.size - 1) * d.std(ddof=1) / np.sqrt(d.size)
    return float(d.mean()), float(d.mean() - half), float(d.mean() + half)


def compare_paired(a, b, design_margin, confidence=0.95):
    """compare() for samples paired by seed (paired_interval)."""
    return _standing(paired_interval, a, b, design_margin, confidence)


def welch_interval(a, b, confidence=0.95):
    """mean(a) - mean(b) and its Welch t-interval (NaN ends where either sample has
    fewer than two values)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return welch_interval_of_moments(
        np.mean(a), np.std(a, ddof=1) if a.size > 1 else np.nan, a.size,
        np.mean(b), np.std(b, ddof=1) if b.size > 1 else np.nan, b.size, confidence)


def welch_interval_of_moments(mean_a, std_a, n_a, mean_b, std_b, n_b, confidence=0.95):
    """welch_interval from each sample's mean, standard deviation (ddof 1) and size, for
    tables that keep only those (the resolution ladder's levels)."""
    return welch_interval_of_combination([1.0, -1.0], [mean_a, mean_b], [std_a, std_b],
                                         [n_a, n_b], confidence)


def welch_interval_of_combination(weights, means, stds, sizes, confidence=0.95):
    """sum(w_i mean_i) over independent samples and its t-interval, with the standard
    error sqrt(sum w_i^2 s_i^2 / n_i) and the Welch-Satterthwaite degrees of freedom
    (Satterthwaite 1946): for two samples and weights (1, -1) Welch's interval; for four,
    the change of a difference between two levels of a ladder. NaN ends where a sample
    has fewer than two values or no finite spread."""
    w, m, s, n = (np.asarray(v, dtype=float) for v in (weights, means, stds, sizes))
    d = float(np.sum(w * m))
    if np.any(n < 2) or not np.all(np.isfinite(s)):
        return d, np.nan, np.nan
    v = w**2 * s**2 / n
    se = np.sqrt(v.sum())
    if se == 0:
        return d, d, d
    dof = v.sum() ** 2 / np.sum(v**2 / (n - 1))
    half = stats.t.ppf(0.5 + 0.5 * confidence, dof) * se
    return d, float(d - half), float(d + half)


def t_half(v, confidence=0.95):
    """Half-width of the Student-t interval of the mean of the samples v (NaN for one)."""
    if v.size < 2:
        return np.nan
    return float(stats.t.ppf(0.5 + 0.5 * confidence, v.size - 1) * np.std(v, ddof=1)
                 / np.sqrt(v.size))
