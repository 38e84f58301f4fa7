"""Ensemble statistics, the optimum with its confidence and the claims verdicts, on
synthetic studies whose answer is known by construction."""

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from dam_scour.analysis.claims import claims_table
from dam_scour.analysis.database import case_table, optimum
from dam_scour.analysis.ensemble import (
    indistinguishable,
    probability_least,
    t_interval,
    welch_interval,
)

L = np.array([0.25, 0.5, 0.75])
H = np.array([0.0, 0.025, 0.05, 0.075, 0.1])


def study(means, spread, k, times=None, seed=1):
    """max_scour_depth(L, H, realization) = means + spread * N(0, 1) noise."""
    rng = np.random.default_rng(seed)
    values = means[:, :, None] + spread * rng.standard_normal((len(L), len(H), k))
    data = {"max_scour_depth": (("apron_length", "barrier_height", "realization"), values,
                                {"units": "m"})}
    if times is not None:
        data["max_scour_time"] = (("apron_length", "barrier_height", "realization"),
                                  times + 0.01 * rng.standard_normal(values.shape),
                                  {"units": "s"})
    return xr.Dataset(data, coords={"apron_length": L, "barrier_height": H,
                                    "realization": np.arange(k)})


def test_t_interval_matches_the_textbook():
    """Mean, sample std and the 95 % t-interval of three numbers by hand:
    mean 2, s = 1, t(0.975, 2) = 4.303 -> 2 +- 4.303 / sqrt(3)."""
    v = xr.DataArray([1.0, 2.0, 3.0], dims="realization")
    mean, std, lo, hi, n = t_interval(v)
    assert float(mean) == 2.0 and float(std) == 1.0 and int(n) == 3
    assert float(hi) - 2.0 == pytest.approx(4.302653 / np.sqrt(3), rel=1e-6)
    assert float(lo) == pytest.approx(4.0 - float(hi))
    _, std1, lo1, _, _ = t_interval(xr.DataArray([1.0], dims="realization"))
    assert np.isnan(float(std1)) and np.isnan(float(lo1))  # one sample: no spread


def test_t_interval_covers_the_true_mean_95_percent_of_the_time():
    """4000 samples of K = 3 from N(0, 1): the interval covers 0 in 95 % of them within
    3 binomial standard errors (sqrt(0.95 * 0.05 / 4000) = 0.34 %)."""
    rng = np.random.default_rng(7)
    v = xr.DataArray(rng.standard_normal((4000, 3)), dims=("trial", "realization"))
    _, _, lo, hi, _ = t_interval(v)
    cover = float(((lo <= 0) & (hi >= 0)).mean())
    assert cover == pytest.approx(0.95, abs=3 * np.sqrt(0.95 * 0.05 / 4000))


def test_welch_interval_against_scipy():
    """The interval's ends agree with the p-value of scipy's Welch test: at the
    confidence level where the interval just touches zero, p = 1 - confidence."""
    rng = np.random.default_rng(3)
    a, b = rng.normal(1.0, 1.0, 5), rng.normal(0.0, 2.0, 7)
    p = stats.ttest_ind(a, b, equal_var=False).pvalue
    d, lo, hi = welch_interval(a, b, confidence=1.0 - p)
    assert d == pytest.approx(a.mean() - b.mean())
    assert min(abs(lo), abs(hi)) == pytest.approx(0.0, abs=1e-9)


def _known_means():
    """Least at L = 0.5 m, H = 25 mm by 5 mm; S grows with H above 25 mm."""
    means = 0.040 + 0.0 * L[:, None] + np.array([0.010, 0.0, 0.008, 0.015, 0.020])[None, :]
    means = means + np.array([0.006, 0.0, 0.005])[:, None]
    return means


def test_a_clear_optimum_is_resolved():
    """Spread 0.5 mm against a 5 mm lead, K = 4: the best case is found, resolved, with
    probability near one, its set is itself, and its L/H is 0.5 / 0.025 = 20."""
    best = optimum(study(_known_means(), 0.0005, 4), margin=0.0005)
    assert (best["apron_length"], best["barrier_height"]) == (0.5, 0.025)
    assert best["resolved"] and best["ratio_L_over_H"] == pytest.approx(20.0)
    assert [(c["apron_length"], c["barrier_height"]) for c in best["indistinguishable"]] == [
        (0.5, 0.025)]
    assert best["probability_least"][0]["probability"] > 0.99
    assert sum(c["probability"] for c in best["probability_least"]) == pytest.approx(1.0)


def test_a_tie_comes_out_not_resolved():
    """Two cases with the same true mean (0.25 / 25 mm made equal to the best) and a
    spread of 3 mm, K = 3: whichever comes first, both are in the indistinguishable set,
    each has a fair share of the probability, and the statement says 'not resolved'."""
    means = _known_means()
    means[0, 1] = means[1, 1]
    best = optimum(study(means, 0.003, 3, seed=11))
    assert not best["resolved"]
    same = {(c["apron_length"], c["barrier_height"]) for c in best["indistinguishable"]}
    assert {(0.25, 0.025), (0.5, 0.025)} <= same
    prob = {(c["apron_length"], c["barrier_height"]): c["probability"]
            for c in best["probability_least"]}
    # each of the two equal cases would get one half if they alone competed; the third
    # 25 mm case (5 mm worse, 2.9 standard errors of a K = 3 mean at 3 mm spread) takes
    # a little, so a tenth is a floor that only a case clearly worse than the best fails
    assert prob[(0.25, 0.025)] > 0.1 and prob[(0.5, 0.025)] > 0.1
    assert best["statement"].startswith("not resolved")


def test_a_difference_below_the_margin_is_not_resolved():
    """No spread at all but a 0.1 mm difference: inside a 0.5 mm margin, a tie."""
    means = _known_means()
    means[0, 1] = means[1, 1] + 0.0001
    best = optimum(study(means, 0.0, 3), margin=0.0005)
    assert not best["resolved"] and len(best["indistinguishable"]) == 2


def test_one_realization_resolves_nothing():
    """K = 1: the least case is still named, but nothing is resolved and it says why."""
    best = optimum(study(_known_means(), 0.0, 1))
    assert (best["apron_length"], best["barrier_height"]) == (0.5, 0.025)
    assert not best["resolved"] and len(best["indistinguishable"]) == 15
    assert "one realization" in best["statement"]
    assert all(c["probability"] is None for c in best["probability_least"])


def test_probability_least_of_identical_cases_splits_evenly():
    """Three cases with the same samples: each is the least in a third of the draws
    (6000 draws: binomial SE 0.006, so 3 SE = 0.018)."""
    base = np.random.default_rng(5).standard_normal(6)
    samples = {(0.0, k): base.copy() for k in range(3)}
    prob = probability_least(samples, n_draws=6000)
    for p in prob.values():
        assert p == pytest.approx(1 / 3, abs=0.018)


def test_probability_least_against_the_normal_difference():
    """Two cases, K = 30 each (the t draws are then nearly normal): P(a is least) is
    Phi(-(mean_a - mean_b) / se) of the difference, to the draws' noise (20000 draws:
    SE 0.0035, 3 SE ~ 0.01) and the t's heavier tails (~0.01 at 29 dof)."""
    rng = np.random.default_rng(9)
    a, b = rng.normal(0.0, 1.0, 30), rng.normal(0.4, 1.0, 30)
    se = np.sqrt(a.var(ddof=1) / 30 + b.var(ddof=1) / 30)
    expected = stats.norm.cdf((b.mean() - a.mean()) / se)
    prob = probability_least({"a": a, "b": b}, n_draws=20000)
    assert prob["a"] == pytest.approx(expected, abs=0.02)


def test_indistinguishable_needs_two_samples():
    samples = {(0.5, 0.0): np.array([0.03]), (0.5, 0.025): np.array([0.05])}
    assert set(indistinguishable(samples, (0.5, 0.0))) == set(samples)


def test_case_table_reads_the_ensemble():
    ds = study(_known_means(), 0.001, 5)
    table = case_table(ds)
    assert len(table) == 15 and set(table["n"]) == {5}
    row = table[(table.apron_length == 0.5) & (table.barrier_height == 0.025)].iloc[0]
    assert row["mean"] == pytest.approx(float(ds.max_scour_depth.sel(
        apron_length=0.5, barrier_height=0.025).mean()))
    assert row.ci_low < row["mean"] < row.ci_high


def _verdicts(table, claim_start):
    rows = table[table.claim.str.startswith(claim_start)]
    return list(rows.verdict)


def test_claims_verdicts_follow_the_constructed_effects():
    """The known means: a 25 mm barrier lowers S by 10, 6 and 5 mm at the three L (holds);
    the 100 mm barrier scours 10 mm deeper than none (holds); 25 mm is an interior
    minimum (holds); H spans 20 mm, L 5.7 mm (holds); the peak at 1.2 s (holds)."""
    ds = study(_known_means(), 0.0005, 4, times=1.2)
    table = claims_table(ds, margin=0.0005)
    assert _verdicts(table, "a low barrier") == ["holds"] * 3
    assert _verdicts(table, "a too-high barrier") == ["holds"] * 3
    assert _verdicts(table, "an optimum barrier height") == ["holds"] * 3
    assert _verdicts(table, "the apron length matters less") == ["holds"]
    assert _verdicts(table, "the maximum scour occurs") == ["holds"]
    low = table[table.claim.str.startswith("a low barrier") & (table.case == "L = 0.5 m")]
    assert float(low.value.iloc[0]) == pytest.approx(-10.0, abs=1.0)  # mm, 0.5 mm noise


def test_claims_refuted_and_not_resolved():
    """Reversed effects are refuted; the same effects under a spread 20 x larger with
    K = 2 are not resolved; a peak at 1.8 s refutes 'near 1.2 s'."""
    means = _known_means()
    reversed_means = means.max() - means
    table = claims_table(study(reversed_means, 0.0005, 4, times=1.8), margin=0.0005)
    assert _verdicts(table, "a low barrier") == ["refuted"] * 3
    assert _verdicts(table, "a too-high barrier") == ["refuted"] * 3
    assert _verdicts(table, "the maximum scour occurs") == ["refuted"]
    noisy = claims_table(study(means, 0.02, 2, seed=2), margin=0.0005)
    assert set(noisy.verdict) == {"not resolved"}


def test_pairwise_differences_alone_do_not_resolve_the_optimum():
    """K = 3: the best case nearly without spread, six rivals each 5 standard errors
    worse with a wide spread. Every Welch test rejects at 95 % (t = 5 at ~2 dof: p ~
    0.04), yet each rival's mean has a ~2 % chance to lie under the best's (the t tail at
    2 dof), so together ~10 %: the best is the least in under 95 % of the draws, and the
    optimum is not resolved, saying why."""
    means = np.full((len(L), len(H)), 0.100)  # the other cases far off
    ds = study(means, 0.001, 3)
    base = np.array([-1.0, 0.0, 1.0])  # sample sd 1
    ds.max_scour_depth.loc[0.75, 0.025] = 0.048 + 1e-5 * base
    for H_rival in (0.0, 0.05, 0.075, 0.1):
        ds.max_scour_depth.loc[0.75, H_rival] = 0.048 + 5 * 0.002 / np.sqrt(3) + 0.002 * base
    for L_rival in (0.25, 0.5):
        ds.max_scour_depth.loc[L_rival, 0.025] = 0.048 + 5 * 0.002 / np.sqrt(3) + 0.002 * base
    best = optimum(ds)
    assert (best["apron_length"], best["barrier_height"]) == (0.75, 0.025)
    assert len(best["indistinguishable"]) == 1  # every pairwise test resolves
    assert 0.80 < best["probability"] < 0.95  # six rivals at ~2 % each
    assert not best["resolved"]
    assert "least in only" in best["statement"] and "95 % needed" in best["statement"]


def test_two_one_sided_tests_call_equal_cases_equivalent_and_open_ones_not():
    """Equivalence within +-2 mm (ensemble.equivalent): two tight ensembles 0.2 mm apart
    are equivalent; the same 0.2 mm apart with a 3 mm spread are not (the 90 % interval
    reaches past the margin: not resolved, not equivalent); two tight ensembles 5 mm apart
    are not, although they differ. The equivalence interval is Welch's at 90 %, checked
    against scipy's t quantile by hand."""
    from scipy import stats

    from dam_scour.analysis.ensemble import equivalence_interval, equivalent

    tight = np.array([0.0200, 0.0201, 0.0199, 0.0200])
    assert equivalent(tight + 0.0002, tight, 0.002)
    noisy = tight + np.array([0.003, -0.003, 0.0015, -0.0015])
    assert not equivalent(noisy + 0.0002, tight, 0.002)
    assert not equivalent(tight + 0.005, tight, 0.002)
    assert not equivalent(tight[:1], tight, 0.002)  # one realization: no interval
    a, b = noisy, tight
    d, lo, hi = equivalence_interval(a, b, 0.95)
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    dof = (va + vb) ** 2 / (va**2 / (a.size - 1) + vb**2 / (b.size - 1))
    half = stats.t.ppf(0.95, dof) * np.sqrt(va + vb)
    assert (lo, hi) == pytest.approx((d - half, d + half), rel=1e-12)


def test_compare_gives_the_three_verdicts_of_a_design_decision():
    """ensemble.compare against hand-made ensembles whose standing is known: 5 mm apart
    with a 0.1 mm spread (different), 0.2 mm apart with the same spread (equivalent
    within +-2 mm, although resolved: too small to matter), 0.2 mm apart with a 3 mm
    spread (neither: not resolved)."""
    from dam_scour.analysis.ensemble import compare

    tight = np.array([0.0200, 0.0201, 0.0199, 0.0200])
    assert compare(tight + 0.005, tight, 0.002) == "different"
    assert compare(tight + 0.0002, tight, 0.002) == "equivalent"
    noisy = tight + np.array([0.003, -0.003, 0.0015, -0.0015])
    assert compare(noisy + 0.0002, tight, 0.002) == "not resolved"


def test_the_recommended_design_is_the_cheapest_of_those_as_good_as_the_least():
    """Least at L = 0.75 m, H = 25 mm; L = 0.25 m, H = 25 mm 0.3 mm worse with a tight
    spread (equivalent within 2 mm) and every other case 10 mm worse. By the cost rule
    0.1 L + 0.1 H (m2) the recommended case is L = 0.25 m, H = 25 mm, saving
    (0.0775 - 0.0275) / 0.0775 = 65 % of the structure; with the apron free and only
    the barrier costing, the least case itself (H = 25 mm at every L costs the same,
    the tie goes to the smaller mean)."""
    means = np.full((len(L), len(H)), 0.060)
    means[2, 1] = 0.040
    means[0, 1] = 0.0403
    ds = study(means, 0.0001, 4)
    best = optimum(ds, margin=0.0005, design_margin=0.002,
                   cost={"per_m_apron": 0.1, "per_m_barrier_height": 0.1, "units": "m2"})
    rec = best["recommended"]
    assert (rec["apron_length"], rec["barrier_height"]) == (0.25, 0.025)
    assert rec["standing"].startswith("equivalent")
    assert rec["saving"] == pytest.approx(0.05 / 0.0775, rel=1e-12)
    assert "65 % less structure" in best["statement"]
    barrier_only = optimum(ds, margin=0.0005, design_margin=0.002,
                           cost={"per_m_apron": 0.0, "per_m_barrier_height": 1.0})
    rec = barrier_only["recommended"]
    assert (rec["apron_length"], rec["barrier_height"]) == (0.75, 0.025)
    assert rec["standing"] == "the least mean" and rec["saving"] == 0.0
    assert "recommended: L = 0.75 m, H = 25 mm, the least mean (within +-2 mm of the best " \
        "with probability 1.00); none of the" in barrier_only["statement"]


def test_a_claim_of_no_effect_is_tested_for_equivalence():
    """'The apron length matters little' (within +-2 mm): S independent of L with a
    0.1 mm spread holds (equivalent) at every barrier state; S 6 mm deeper at the
    longest apron is refuted (different); a 0.5 mm effect with realizations 4 mm either
    side of the mean, K = 2, is not resolved. The interval reported is the 90 % one of the test."""
    flat = np.tile(np.array([0.05, 0.04, 0.045, 0.05, 0.055]), (len(L), 1))

    def rows(table):
        return table[table.claim.str.startswith("the apron length matters little")]

    same = rows(claims_table(study(flat, 0.0001, 4), design_margin=0.002))
    assert list(same.verdict) == ["holds"] * len(H) and set(same.test) == {"equivalence"}
    assert (same.ci_high - same.ci_low < 2 * 2.0).all()  # mm: inside the margin
    steep = flat + np.array([0.0, 0.003, 0.006])[:, None]
    assert list(rows(claims_table(study(steep, 0.0001, 4), design_margin=0.002)).verdict) \
        == ["refuted"] * len(H)
    open_ = study(flat + np.array([0.0, 0.0, 0.0005])[:, None], 0.0, 2)
    open_["max_scour_depth"] = open_.max_scour_depth + xr.DataArray([-0.004, 0.004],
                                                                     dims="realization")
    assert set(rows(claims_table(open_, design_margin=0.002)).verdict) == {"not resolved"}
    assert rows(claims_table(study(flat, 0.0001, 4))).empty  # no margin: no such claim
