"""The response surface, its optimum and design region, the recommendation rule and the
surface's refinement, on synthetic studies whose answer is known by construction
(analysis/surface.py, analysis/database.py, analysis/refinement.py)."""

import numpy as np
import pytest
from scipy import stats
from test_ensemble import H, L, study

from dam_scour.analysis.database import optimum, realizations_to_settle, structure_cost
from dam_scour.analysis.ensemble import compare, pooled_variance
from dam_scour.analysis.numbers import decimals, interval, with_interval
from dam_scour.analysis.refinement import lattice_candidates, lattice_step_mm
from dam_scour.analysis.surface import (
    case_checks,
    fit_surface,
    place_cases,
    posterior_summary,
)

COST = {"per_m_apron": 0.1, "per_m_barrier_height": 0.1, "units": "m2"}
# the study's scatter: a realization's S spreads by about 4 mm at dp 8.33 mm, K = 3
SPREAD, K = 0.004, 3
L_STAR, H_STAR = 0.6, 0.04  # the bowl's least point, inside the grid's box


def bowl(apron, barrier):
    """A smooth surface (m) with its least point, 20 mm, at L = 0.6 m, H = 40 mm; 30 mm
    deeper at the ends of the apron lengths' span and 40 mm at the heights'."""
    return (20 + 30 * ((apron - L_STAR) / 0.5) ** 2
            + 40 * ((barrier - H_STAR) / 0.1) ** 2) / 1000


def bowl_samples(seed, k=K, spread=SPREAD):
    rng = np.random.default_rng(seed)
    return {(a, b): bowl(a, b) + spread * rng.standard_normal(k) for a in L for b in H}


def test_pooled_variance_by_hand():
    """Implementation check: sum (K_i - 1) s_i^2 / sum (K_i - 1) over two cases worked by
    hand (s^2 = 1 with 2 dof, s^2 = 4 with 1 dof -> 6 / 3 = 2); none with K = 1."""
    var, dof = pooled_variance({(0.25, 0.0): np.array([1.0, 2.0, 3.0]),
                                (0.5, 0.0): np.array([0.0, 2.0 * np.sqrt(2.0)])})
    assert (var, dof) == (pytest.approx(2.0), 3)
    var1, dof1 = pooled_variance({(0.25, 0.0): np.array([1.0])})
    assert np.isnan(var1) and dof1 == 0


def test_the_optimum_interval_covers_the_true_optimum():
    """The 95 % intervals of L* and H* from the posterior draws cover the bowl's known
    least point (both at once) in at least 26 of 30 seeded studies of K = 3 at the
    study's 4 mm spread. 26: a true joint coverage of 95 % gives fewer with probability
    1.6 % (binomial), while intervals that covered 70 % of the time would pass with
    probability 3 %: the coverage is measured, not assumed."""
    hits = 0
    n, need = 30, 26
    for seed in range(n):
        surface = fit_surface(bowl_samples(100 + seed), "gp", seed)
        out, _ = posterior_summary(surface, 0.002, 0.9, COST, points=(15, 15),
                                   n_draws=600, seed=seed)
        (a, b), (c, d) = out["apron_length_ci"], out["barrier_height_ci"]
        hits += (a <= L_STAR <= b) and (c <= H_STAR <= d)
    assert hits >= need, hits
    assert stats.binom.cdf(need - 1, n, 0.95) < 0.02  # the bound's two claims
    assert stats.binom.sf(need - 1, n, 0.70) < 0.035


def test_the_surface_follows_a_jump_that_a_quadratic_smooths_away():
    """One case 15 mm deeper than the smooth bowl (6.5 standard errors of its mean): the
    Gaussian process passes within that case's own interval (it shortens its length
    scale rather than smooth the jump away), while the quadratic fallback, which cannot
    bend that sharply, misses it and the check names the case, in at least 8 of 10
    seeded studies each (measured 30/30 and 28/30 over 30). On the smooth bowl neither
    is flagged in more than 1 of 10 (the check's false-alarm rate is 5 % over all 15
    cases by its Bonferroni bound)."""
    spike = (0.5, 0.05)
    counts = {"gp": [0, 0], "quadratic": [0, 0]}
    for seed in range(10):
        smooth = bowl_samples(200 + seed)
        jumped = dict(smooth)
        jumped[spike] = smooth[spike] + 0.015
        for method, c in counts.items():
            c[0] += not case_checks(fit_surface(smooth, method, seed))[1]["follows_the_cases"]
            c[1] += list(spike) in case_checks(fit_surface(jumped, method, seed))[1]["missed"]
    assert counts["gp"][1] <= 2 and counts["quadratic"][1] >= 8, counts
    assert counts["gp"][0] <= 1 and counts["quadratic"][0] <= 1, counts


def test_the_cross_validated_error_is_calibrated_on_a_smooth_surface():
    """Leaving one case out, the surface predicts each case of the smooth bowl; its
    z-scores (residual over the prediction's and the mean's standard deviation) are
    N(0, 1) if the surface's uncertainty is honest: over 10 seeded studies (150 cases)
    their variance lies within 0.5-2 (the 150 z's are correlated within a study, so the
    band is wider than a chi-square's 0.77-1.25), and the error is reported beside the
    case means' own standard error."""
    z = []
    for seed in range(10):
        rows, summary = case_checks(fit_surface(bowl_samples(300 + seed), "gp", seed))
        z += [r["z"] for r in rows]
        # the pooled spread over 15 cases x 2 dof has a relative standard error of
        # 1 / sqrt(2 x 30) = 13 %: within 40 % (three of them) of the true 4 mm / sqrt(3)
        assert summary["rmse"] > 0 and summary["realizations_sem_rms"] == pytest.approx(
            SPREAD / np.sqrt(K), rel=0.4)
    assert 0.5 < np.var(z) < 2.0, np.var(z)


def test_the_design_region_holds_the_designs_near_a_sharply_known_best():
    """With a tiny spread (0.1 mm, K = 6) the best is known: the region (within 2 mm of
    the best with probability 0.9) holds the bowl's least point, none of the points
    more than 3 mm worse, and the recommendation from the surface is the cheapest point
    of the region; with the study's spread at K = 3 the region is smaller or empty (the
    less is known, the less is claimed)."""
    surface = fit_surface(bowl_samples(1, k=6, spread=0.0001), "gp", 0)
    out, fields = posterior_summary(surface, 0.002, 0.9, COST, points=(21, 21),
                                    n_draws=800, seed=0)
    LL, HH = np.meshgrid(fields["L"], fields["H"], indexing="ij")
    inside = fields["probability_within_margin"] >= 0.9
    truth = bowl(LL, HH)
    assert inside[np.unravel_index(np.argmin(truth), truth.shape)]
    assert not np.any(inside & (truth > truth.min() + 0.003))
    rec = out["recommended"]
    costs = structure_cost(LL[inside], HH[inside], COST)
    assert structure_cost(rec["apron_length"], rec["barrier_height"], COST) == \
        pytest.approx(costs.min())
    assert rec["probability_within_margin"] >= 0.9
    noisy, _ = posterior_summary(fit_surface(bowl_samples(1), "gp", 0), 0.002, 0.9, COST,
                                 points=(21, 21), n_draws=800, seed=0)
    assert noisy["region"]["points"] < out["region"]["points"]


def test_fewer_realizations_never_recommend_a_cheaper_design_on_average():
    """Seeded synthetic ensembles of a study-like surface (the cheapest cases are deep,
    the best near L = 0.5 m, H = 25 mm), 4 mm spread: the mean cost of the recommended
    design with K = 2 is not below that with K = 8, to 2.5 standard errors of the
    difference of the two means over 80 seeds each. The former rule (the cheapest case
    not distinguishable from the least) fails the same test: with K = 2 nearly every
    case is indistinguishable, and it recommends a cheap one."""
    truth = np.array([[34, 22, 21, 26, 30], [33, 19, 20.5, 24, 28],
                      [30, 19.5, 21, 23, 27]]) / 1000
    costs = {"now": {}, "former": {}}
    for k in (2, 8):
        now, former = [], []
        for seed in range(80):
            best = optimum(study(truth, SPREAD, k, seed=seed), margin=0.0005,
                           design_margin=0.002, cost=COST, n_draws=1000)
            now.append(best["recommended"]["cost"])
            good = [(c["apron_length"], c["barrier_height"])
                    for c in best["indistinguishable"] + best["equivalent_to_least"]]
            former.append(min(structure_cost(*g, COST) for g in good))
        costs["now"][k], costs["former"][k] = np.array(now), np.array(former)

    def cheaper_by(rule):
        a, b = costs[rule][2], costs[rule][8]
        se = np.sqrt(a.var(ddof=1) / a.size + b.var(ddof=1) / b.size)
        return (b.mean() - a.mean()) / se  # > 0: fewer realizations, a cheaper design

    assert cheaper_by("now") < 2.5
    assert cheaper_by("former") > 2.5


def test_the_recommendation_is_the_least_mean_where_nothing_cheaper_is_known():
    """Three realizations of a study whose cheaper cases lie 1-2 mm from the least with
    a 4 mm spread: the recommendation is the least mean unless a cheaper case reached
    the probability 0.9 of lying within 2 mm of the best, and with the least mean it
    lists, for resolve, exactly the cheaper cases that compare() still calls open, each
    with more realizations than it has (implementation check of the listing)."""
    truth = np.full((len(L), len(H)), 0.030)
    truth[2, 1], truth[0, 1], truth[1, 1] = 0.020, 0.022, 0.021
    for seed in range(4):
        ds = study(truth, SPREAD, 3, seed=seed)
        best = optimum(ds, margin=0.0005, design_margin=0.002, cost=COST)
        rec = best["recommended"]
        least = (best["apron_length"], best["barrier_height"])
        key = (rec["apron_length"], rec["barrier_height"])
        p = {(c["apron_length"], c["barrier_height"]): c["probability"]
             for c in best["probability_within_margin"]}
        if key != least:
            assert p[key] >= 0.9 or rec["standing"].startswith("equivalent")
            continue
        assert rec["standing"] == "the least mean"
        samples = {(float(a), float(b)): ds.max_scour_depth.sel(
            apron_length=a, barrier_height=b).values for a in L for b in H}
        open_cheaper = {k for k, v in samples.items()
                        if structure_cost(*k, COST) < structure_cost(*least, COST) - 1e-12
                        and compare(v, samples[least], 0.002) == "not resolved"}
        assert {(c["apron_length"], c["barrier_height"]) for c in rec["to_settle"]} \
            == open_cheaper
        assert all(c["realizations"] is None or c["realizations"] > 3
                   for c in rec["to_settle"])


@pytest.mark.parametrize("difference", [0.0, 0.001, 0.005])
def test_realizations_to_settle_agree_with_compare(difference):
    """Two ensembles of K realizations with exactly the given difference of means and a
    3 mm spread each: compare() settles them (equivalent or different) at the K that
    realizations_to_settle names, and leaves them open at K - 1."""
    spread, margin = 0.003, 0.002
    k = realizations_to_settle(difference, spread, margin)

    def pair(n):
        base = np.arange(n, dtype=float)
        unit = (base - base.mean()) / base.std(ddof=1)
        return 0.02 + difference + spread * unit, 0.02 + spread * unit[::-1]

    assert k is not None and k > 2
    assert compare(*pair(k), margin) != "not resolved"
    assert compare(*pair(k - 1), margin) == "not resolved"


def test_numbers_carry_the_precision_of_their_interval():
    """The issue's example: -4.363 with the interval -9.39 to 0.6638 (half-width 5.0)
    reads -4.4 (-9.4 to 0.7); a half-width of 0.3 gives two decimals, of 25 none."""
    assert with_interval(-4.363, -9.39, 0.6638) == "-4.4 (-9.4 to 0.7)"
    assert decimals(0.3) == 2 and decimals(25.0) == 0 and decimals(float("nan")) == 1
    assert interval(None, 1.0) == "-" and with_interval(2.0, None, None) == "2.0"


def test_lattice_candidates_are_whole_particles_off_the_grid():
    """At the study's dp (25 mm / 3) the least whole-millimetre length on the lattice is
    25 mm, at 5 mm it is 5 mm; the candidates of the test grid at dp 25 mm (L 250, 500;
    H 0, 50) are the apron lengths between in 25 mm steps at both heights, 25 mm being
    one particle: a barrier of one particle is not a barrier."""
    assert lattice_step_mm(0.025 / 3) == 25 and lattice_step_mm(0.005) == 5
    grid = [(250, 0), (250, 50), (500, 0), (500, 50)]
    got = lattice_candidates(grid, 0.025)
    assert got == [(L_mm, H_mm) for L_mm in range(275, 500, 25) for H_mm in (0, 50)]


def test_cases_are_placed_where_the_region_is_uncertain():
    """The surface's refinement on noisy studies of the bowl (K = 3, 4 mm): the picks are
    distinct lattice candidates off the grid, and each lies where the truth is within
    the design margin (2 mm) plus one standard error of a case mean (2.3 mm) of the
    bowl's least value, the edge of the design region, which less than half of the 90
    candidates do (the rest are deep corners that no pick should waste runs on)."""
    grid = [(round(a * 1000), round(b * 1000)) for a in L for b in H]
    candidates = [(a / 1000, b / 1000) for a, b in lattice_candidates(grid, 0.025 / 3)]
    truth = np.array([bowl(a, b) for a, b in candidates])
    edge = truth.min() + 0.002 + SPREAD / np.sqrt(K)
    assert np.mean(truth <= edge) < 0.5
    for seed in range(3):
        surface = fit_surface(bowl_samples(50 + seed), "gp", 0)
        picks = place_cases(surface, candidates, 2, K, 0.002, n_draws=600, seed=0)
        keys = [(p["apron_length"], p["barrier_height"]) for p in picks]
        assert len(set(keys)) == 2 and set(keys) <= set(candidates)
        assert all(bowl(*k) <= edge for k in keys), (keys, edge)
        assert all(0.0 < p["misclassification"] <= 0.5 for p in picks)
