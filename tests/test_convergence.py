"""GCI / observed order against manufactured sequences with known order; the ladder table
on synthetic runs."""

import math

import numpy as np
import pytest
import xarray as xr
import yaml

from dam_scour.analysis.convergence import (
    coarse_uncertainty,
    gci_sampling_interval,
    knob_summary,
    ladder_steps,
    ladder_table,
    observed_order,
    spread_uncertainty,
)
from dam_scour.analysis.ensemble import welch_interval_of_moments


@pytest.mark.parametrize("p_true", [1.0, 2.0, 1.5])
def test_recovers_known_order_with_non_constant_ratio(p_true):
    h = np.array([0.005, 0.0075, 0.01])
    f = 0.04 + 3.0 * h**p_true  # f_exact = 0.04
    res = observed_order(h, f)
    assert res["p"] == pytest.approx(p_true, rel=1e-6)
    assert res["extrapolated"] == pytest.approx(0.04, rel=1e-6)
    assert res["kind"] == "monotone"
    # GCI brackets the true error of the fine value (Fs = 1.25 > 1)
    assert res["uncertainty"] > abs(f[0] - 0.04)


@pytest.mark.parametrize("p_true", [0.8, 2.0, 3.2, 6.0])
def test_recovers_known_order_on_the_ladder_spacings(p_true):
    """The study's ladder (5, 6.25, 10 mm) has r32 = 1.6 > r21 = 1.25, where the plain
    fixed-point iteration for p overshoots to p < 0: the order must still be recovered."""
    h = np.array([0.005, 0.00625, 0.01])
    for sign in (1.0, -1.0):
        f = 0.08 + sign * 40.0 * h**p_true
        res = observed_order(h, f)
        assert res["p"] == pytest.approx(p_true, rel=1e-6)
        assert res["extrapolated"] == pytest.approx(0.08, rel=1e-6)
        assert res["kind"] == "monotone"


@pytest.mark.parametrize("p_true", [1.0, 2.0, 3.2])
def test_coarse_uncertainty_brackets_the_true_error_of_a_coarser_level(p_true):
    """Study value at dp = 12.5 mm, ladder 5 / 6.25 / 10 mm: the bar covers its true error."""
    h = np.array([0.005, 0.00625, 0.01])
    f_exact, c = 0.08, 40.0
    res = observed_order(h, f_exact + c * h**p_true)
    study = f_exact + c * 0.0125**p_true
    assert coarse_uncertainty(study, res["extrapolated"], res["uncertainty"]) > abs(study - f_exact)


def test_oscillatory_and_converged_sequences_are_flagged():
    assert observed_order([1, 2, 4], [1.0, 1.1, 0.95])["kind"] == "oscillatory"
    res = observed_order([1, 2, 4], [1.0, 1.0, 1.2])
    assert res["kind"] == "converged" and res["gci"] == 0.0
    assert math.isnan(observed_order([1, 2, 4], [1.0, 2.0, 2.1])["gci"])  # diverging


LADDER = np.array([0.005, 0.008333, 0.0125])  # the default ladder's three finest levels


def test_gci_interval_collapses_without_spread():
    """Levels with no realization spread: every draw is the ladder itself, so the
    interval of the order and of the GCI is the point value (the companion below shows it
    can widen)."""
    f = 0.04 + 3.0 * LADDER**2
    point = observed_order(LADDER, f, 2.0)
    res = gci_sampling_interval(LADDER, f, [0.0, 0.0, 0.0], [3, 3, 3], 2.0, draws=200)
    assert res["order_ci"] == pytest.approx((point["p"], point["p"]), rel=1e-9)
    assert res["uncertainty_ci"] == pytest.approx((point["uncertainty"],) * 2, rel=1e-9)
    assert res["monotone_fraction"] == 1.0


def test_gci_interval_recovers_the_order_when_the_spread_is_small():
    """A second-order ladder whose level means are known to 0.25 % of the finest
    difference (K = 3: the t draws with 2 degrees of freedom reach 4.3 standard errors
    at 95 %, about 1 % of e21): the ratio of the level differences moves by ~2 %, the
    order by ~0.05, so its 95 % interval lies within 2 +- 0.1, and every draw is
    monotone."""
    f = 0.04 + 3.0 * LADDER**2
    sd = 0.0025 * (f[1] - f[0]) * math.sqrt(3)  # standard error of a mean: 0.25 % of e21
    res = gci_sampling_interval(LADDER, f, [sd] * 3, [3, 3, 3], 2.0)
    lo, hi = res["order_ci"]
    assert 1.9 < lo < 2.0 < hi < 2.1
    assert res["monotone_fraction"] == 1.0


def test_gci_interval_widens_when_the_spread_matches_the_level_differences():
    """The study's situation: the two finest means 4 mm apart, each with a standard
    error of 1.4 mm (K = 3, s = 2.4 mm), so their difference has a standard error of
    about half itself. At 95 % that difference ranges from about zero to twice itself,
    and the GCI, proportional to it at a fixed order, must range at least from half to
    twice the point value; some draws are no longer monotone."""
    f = np.array([0.0426, 0.0468, 0.0548])
    point = observed_order(LADDER, f, 2.0)
    res = gci_sampling_interval(LADDER, f, [0.0024] * 3, [3, 3, 3], 2.0)
    lo, hi = res["uncertainty_ci"]
    assert lo < 0.5 * point["uncertainty"] and hi > 2.0 * point["uncertainty"]
    assert 0.3 < res["monotone_fraction"] < 0.99


def test_gci_interval_needs_a_spread_at_every_level():
    f = 0.04 + 3.0 * LADDER**2
    res = gci_sampling_interval(LADDER, f, [np.nan] * 3, [1, 1, 1], 2.0)
    assert all(math.isnan(v) for v in (*res["order_ci"], *res["uncertainty_ci"]))


def test_spread_uncertainty_spans_every_finer_level():
    """Without an observed order the error bar of a coarser value reaches the farthest
    finer-level value (and is zero only where they all agree with it)."""
    levels = [0.043, 0.032, 0.035]
    u = spread_uncertainty(0.0396, levels)
    assert all(0.0396 - u <= f + 1e-15 and f <= 0.0396 + u + 1e-15 for f in levels)
    assert u == pytest.approx(0.0396 - 0.032)
    assert spread_uncertainty(0.04, [0.04, 0.04, 0.04]) == 0.0


@pytest.mark.parametrize("p_true, safety", [(2.0, 1.25), (2.1, 1.25), (3.2, 3.0), (1.0, 3.0)])
def test_factor_of_safety_gci_against_the_formal_order(p_true, safety):
    """Oberkampf & Roy's factor-of-safety GCI with formal order 2: Fs = 1.25 where the
    observed order is within 10 % of it, else 3 with the order limited to [0.5, 2]; it
    never falls below the plain GCI and still brackets the true error."""
    h = np.array([0.005, 0.00625, 0.01])
    f = 0.04 + 30.0 * h**p_true
    plain, limited = observed_order(h, f), observed_order(h, f, formal_order=2.0)
    assert limited["p"] == pytest.approx(p_true, rel=1e-6)
    assert limited["safety"] == safety
    assert limited["p_gci"] == pytest.approx(min(p_true, 2.0), rel=1e-6)
    assert limited["gci"] >= plain["gci"] * (1 - 1e-12)
    assert limited["uncertainty"] > abs(f[0] - 0.04)


def test_very_high_observed_order_does_not_buy_a_vanishing_gci():
    """Two nearly equal fine values and a far coarse one (as the no-barrier ladder:
    35.1 / 35.0 / 51.1 mm) give p ~ 10; the limited GCI uses p = 2 and Fs = 3."""
    h = np.array([0.005, 0.00625, 0.01])
    f = np.array([0.0351, 0.0350, 0.0511])
    plain, limited = observed_order(h, f), observed_order(h, f, formal_order=2.0)
    assert plain["p"] > 5.0
    expected = 3.0 * abs((0.0350 - 0.0351) / 0.0351) / (1.25**2 - 1.0)
    assert limited["gci"] == pytest.approx(expected, rel=1e-9)
    assert limited["gci"] > 10 * plain["gci"]


def _fake_run(path, bump_at):
    """A minimal run.nc: a flat bed with a 5 cm mound at x = bump_at (None: no mound)."""
    x = np.arange(1.5025, 3.0, 0.005)
    t = np.array([0.0, 1.8])
    bed = np.full((2, x.size), 0.1)
    if bump_at is not None:
        bed[1, np.abs(x - bump_at) < 0.05] += 0.05
    ds = xr.Dataset({"bed_elevation": (("time", "x"), bed),
                     "max_scour_depth_history": ("time", [0.0, 0.01]),
                     "max_scour_x_history": ("time", [1.6, 1.6]),
                     "eroded_area": ("time", [0.0, 0.001])},
                    coords={"time": t, "x": x},
                    attrs={"n_particles": 10, "n_steps": 5, "wall_time_s": 1.0,
                           "scene_yaml": yaml.safe_dump(
                               {"parameters": {"dam.x": 1.0, "apron.length": 0.5}})})
    ds.to_netcdf(path)
    return path


def test_scour_zone_l2_sees_only_the_scour_zone(tmp_path):
    """Bed-profile RMS differences from the finest run: a mound near the end wall (x = 2.8,
    beyond apron end + 1 m = 2.5) counts over the whole reach but not in the scour zone; a
    mound in the zone (x = 1.8) counts in both, more in the shorter window."""
    fine = _fake_run(tmp_path / "fine.nc", None)
    wall = _fake_run(tmp_path / "wall.nc", 2.8)
    zone = _fake_run(tmp_path / "zone.nc", 1.8)
    table = ladder_table([("A", 0.005, 0, fine), ("A", 0.01, 0, wall),
                          ("B", 0.005, 0, fine), ("B", 0.01, 0, zone)], 1.8, scour_reach=1.0)
    a, b = (table[(table.case == c) & (table.dp == 0.01)].iloc[0] for c in "AB")
    assert a.bed_l2_from_finest > 0.005 and a.bed_l2_scour_zone == 0.0
    assert b.bed_l2_scour_zone > b.bed_l2_from_finest > 0.005
    assert np.all(table[table.dp == 0.005][["bed_l2_from_finest", "bed_l2_scour_zone"]] == 0)


def _levels():
    """A manufactured ladder: S = 0.04 + 3 dp^2 (order 2, S_exact = 0.04) at three dp,
    with a known ensemble spread at each level (2, 1, 0.5 mm, shrinking with dp) and a
    cost per run of 10, 80, 640 s."""
    import pandas as pd

    rows = []
    for dp, s, wall in ((0.02, 0.002, 10.0), (0.01, 0.001, 80.0), (0.005, 0.0005, 640.0)):
        for r, e in enumerate((-1.0, 0.0, 1.0)):  # sample std of (-1, 0, 1) is 1
            rows.append({"case": "A", "dp": dp, "realization": r, "particles": 1,
                         "steps": 1, "wall_time_s": wall,
                         "max_scour_depth": 0.04 + 3 * dp**2 + e * s})
    return pd.DataFrame(rows)


def _samples(mean, std, n):
    """n values with exactly this mean and sample standard deviation (ddof 1)."""
    z = np.linspace(-1.0, 1.0, n)
    return mean + std * (z - z.mean()) / np.std(z, ddof=1)


def test_welch_interval_of_moments_is_scipy_s_welch_interval_of_the_samples():
    """The ladder keeps each level's mean, spread and size only: the interval from those
    must be the one scipy's Welch test gives on the samples themselves."""
    from scipy import stats

    a, b = _samples(0.0268, 0.0018, 6), _samples(0.0263, 0.0020, 12)
    ci = stats.ttest_ind(a, b, equal_var=False).confidence_interval(0.95)
    d, lo, hi = welch_interval_of_moments(0.0268, 0.0018, 6, 0.0263, 0.0020, 12)
    # the same formula evaluated in another order: only rounding (t quantiles to ~1e-12)
    assert d == pytest.approx(0.0005, rel=1e-12)
    assert (lo, hi) == pytest.approx((ci.low, ci.high), rel=1e-9)


# the measured no-barrier ladder (12.5 / 8.33 / 5 mm, K = 12 / 12 / 6): the two finest
# levels 0.4 mm apart with 2 mm spreads, the coarsest 6.2 mm above them
MEASURED = {"mean": [0.026755, 0.026348, 0.032565], "std": [0.00182, 0.00204, 0.00598],
            "k": [6, 12, 12]}


def test_two_finest_levels_within_their_spread_read_as_converged_not_oscillatory():
    """The means alone call this ladder oscillatory (the finest step has the other sign),
    but that step is a tenth of its own standard error: the ladder has converged within
    the spread from the middle level on, and its error bound is the GCI of the largest
    finest step the 95 % interval allows, at the formal order with Fs = 3."""
    from scipy import stats

    res = ladder_steps(LADDER, MEASURED["mean"], MEASURED["std"], MEASURED["k"], 2.0)
    assert observed_order(LADDER, MEASURED["mean"], 2.0)["kind"] == "oscillatory"
    assert res["verdict"] == "converged within spread"
    assert not res["finest_step_resolved"] and res["coarse_step_resolved"]
    assert res["converged_from_dp"] == LADDER[1]  # the middle level agrees, the top not
    ci = stats.ttest_ind(_samples(0.026348, 0.00204, 12), _samples(0.026755, 0.00182, 6),
                         equal_var=False).confidence_interval(0.95)
    r21 = LADDER[1] / LADDER[0]
    expected = 3.0 * max(abs(ci.low), abs(ci.high)) / (r21**2 - 1.0)
    # scipy's interval against the one from moments: equal up to rounding
    assert res["uncertainty_bound"] == pytest.approx(expected, rel=1e-9)


def test_a_resolved_ladder_keeps_the_kind_of_its_means():
    """Steps far outside the spread: a second-order ladder is monotone with its GCI as the
    bound; with the finest step reversed (a tenth of the coarse one, still 45 standard
    errors) the ladder is oscillatory, with no bound."""
    f = 0.04 + 3.0 * LADDER**2
    sd = [1e-6] * 3
    res = ladder_steps(LADDER, f, sd, [6, 6, 6], 2.0)
    assert res["verdict"] == "monotone" and res["finest_step_resolved"]
    assert res["uncertainty_bound"] == pytest.approx(observed_order(LADDER, f, 2.0)
                                                     ["uncertainty"], rel=1e-12)
    f_osc = np.array([f[1] + 0.1 * (f[2] - f[1]), f[1], f[2]])  # e21 = -e32 / 10
    res = ladder_steps(LADDER, f_osc, sd, [6, 6, 6], 2.0)
    assert res["verdict"] == "oscillatory" and math.isnan(res["uncertainty_bound"])


def test_a_resolved_finest_step_above_an_unresolved_one_is_not_converged():
    """The bed scope's barrier ladder (20.0 / 20.9 / 24.9 mm at 12.5 / 8.33 / 5 mm, sd 1.2
    / 0.9 / 2.3 mm, K = 6): S rises by 4.0 mm at the finest step (resolved) after 0.9 mm
    (inside the spread). It still changes at the finest level, so it has not converged,
    whatever order the means suggest, and there is no bound."""
    res = ladder_steps(LADDER, [0.0249, 0.0209, 0.0200], [0.0023, 0.0009, 0.0012],
                       [6, 6, 6], 2.0)
    assert res["finest_step_resolved"] and not res["coarse_step_resolved"]
    assert res["verdict"] == "not converged" and math.isnan(res["uncertainty_bound"])


def test_three_finest_levels_within_their_spread_converge_from_the_third():
    """A fourth, coarser level whose step is resolved (the no-barrier ladder's 12.5 mm
    level, 6.2 mm above the finer ones) over three finer levels that agree within their
    spread: converged from the third finest level on, and the bound is still that of the
    finest step. With one run at the finest level that step has no interval: nothing can
    be bounded, so 'not resolved', whatever the coarser steps show."""
    h = np.array([0.0025, 0.005, 0.008333, 0.0125])
    mean = [0.0266, 0.026755, 0.026348, 0.032565]
    std = [0.0018, 0.00182, 0.00204, 0.00598]
    res = ladder_steps(h, mean, std, [6, 6, 12, 12], 2.0)
    assert not res["finest_step_resolved"] and not res["coarse_step_resolved"]
    assert res["verdict"] == "converged within spread"
    assert res["converged_from_dp"] == h[2]
    d, lo, hi = welch_interval_of_moments(mean[1], std[1], 6, mean[0], std[0], 6)
    assert res["uncertainty_bound"] == pytest.approx(
        3.0 * max(abs(lo), abs(hi)) / ((h[1] / h[0]) ** 2 - 1.0), rel=1e-12)
    res = ladder_steps(h, mean, [np.nan] + std[1:], [1, 6, 12, 12], 2.0)
    assert res["verdict"] == "not resolved" and math.isnan(res["uncertainty_bound"])
    # the same with only three levels: the coarse step resolved is not enough either
    res = ladder_steps(h[1:], mean[1:], [np.nan] + std[2:], [1, 12, 12], 2.0)
    assert res["verdict"] == "not resolved" and math.isnan(res["converged_from_dp"])


@pytest.mark.parametrize("std, k", [([0.006] * 3, [6, 6, 6]), ([np.nan] * 3, [1, 1, 1])])
def test_a_ladder_the_spread_hides_or_without_spread_is_not_resolved(std, k):
    """The measured means with the coarsest level's spread at every level (neither step
    outside its interval), or one run a level (no interval at all): nothing to call."""
    res = ladder_steps(LADDER, MEASURED["mean"], std, k, 2.0)
    assert res["verdict"] == "not resolved" and math.isnan(res["uncertainty_bound"])
    assert not res["finest_step_resolved"] and not res["coarse_step_resolved"]


def test_budget_of_a_ladder_converged_within_spread_uses_the_step_bound():
    """Finest level: the bound of its step; a coarser one: 1.25 x its distance from the
    finest mean plus that bound (coarse_uncertainty about the finest mean)."""
    import pandas as pd

    from dam_scour.analysis.convergence import budget_table, gci_table

    levels = pd.DataFrame({"case": "A", "dp": LADDER, "realizations": MEASURED["k"],
                           "max_scour_depth": MEASURED["mean"],
                           "max_scour_depth_std": MEASURED["std"], "wall_time_s": 1.0})
    gci = gci_table(levels, formal_order=2.0)
    assert gci.verdict[0] == "converged within spread"
    bound = gci.uncertainty_bound[0]
    budget = budget_table(levels, gci)
    finest = budget[(budget.dp == LADDER[0]) & (budget.k == 1)].iloc[0]
    assert finest.discretisation == pytest.approx(bound, rel=1e-12)
    coarse = budget[(budget.dp == LADDER[2]) & (budget.k == 1)].iloc[0]
    assert coarse.discretisation == pytest.approx(
        1.25 * (MEASURED["mean"][2] - MEASURED["mean"][0]) + bound, rel=1e-12)


def test_ladder_summary_is_the_ensemble_of_each_level():
    from dam_scour.analysis.convergence import ladder_summary

    levels = ladder_summary(_levels())
    row = levels[levels.dp == 0.01].iloc[0]
    assert row.realizations == 3 and row.max_scour_depth == pytest.approx(0.04 + 3e-4)
    assert row.max_scour_depth_std == pytest.approx(0.001)
    assert row.sampling_uncertainty == pytest.approx(4.302653 * 0.001 / math.sqrt(3),
                                                     rel=1e-6)


def test_budget_table_combines_the_two_errors():
    """With an observed order, the discretisation uncertainty of the finest level is its
    GCI, of a coarse level 1.25 x its distance from the extrapolated 0.04 plus that GCI;
    sampling is 1.96 s / sqrt(k); the total their root sum of squares; k runs cost k
    times one."""
    from dam_scour.analysis.convergence import budget_table, gci_table, ladder_summary

    levels = ladder_summary(_levels())
    gci = gci_table(levels, formal_order=2.0)
    assert gci.kind[0] == "monotone" and gci.extrapolated[0] == pytest.approx(0.04)
    assert gci.ensemble_std_finest[0] == pytest.approx(0.0005)
    budget = budget_table(levels, gci)
    assert len(budget) == 9
    coarse = budget[(budget.dp == 0.02) & (budget.k == 2)].iloc[0]
    assert coarse.discretisation == pytest.approx(1.25 * 3 * 0.02**2 + gci.uncertainty[0])
    assert coarse.sampling == pytest.approx(1.96 * 0.002 / math.sqrt(2))
    assert coarse.total == pytest.approx(math.hypot(coarse.discretisation, coarse.sampling))
    assert coarse.cost_core_s == pytest.approx(20.0)
    finest = budget[(budget.dp == 0.005) & (budget.k == 1)].iloc[0]
    assert finest.discretisation == pytest.approx(gci.uncertainty[0])


def _knob_runs(values, knob, base, rng, n=6, sd=0.002):
    """n runs of each (value, mean S) of one knob, the other knobs at `base`."""
    rows = []
    for value, mean in values:
        setting = {**base, knob: value}
        for _ in range(n):
            rows.append({**setting, "status": "ok",
                         "max_scour_depth": mean + sd * rng.standard_normal(),
                         "steps": 100 / setting["cfl"],
                         "wall_time_s": 10 / setting["cfl"] * setting.get("coefh", 1.0) ** 2,
                         "max_density_error_water": 0.01 * setting["coefsound"] / 20})
    return rows


def test_knob_summary_judges_each_setting_against_the_most_conservative():
    """A shift of 10 sd is resolved, one of 0.1 sd with 6 runs a side is not (the Welch
    interval then spans about +-1.3 sd); one of 10 sd but under the equivalence margin
    is not either; an unstable run is counted and left out of the statistics."""
    import pandas as pd
    rng = np.random.default_rng(3)
    base = {"cfl": 0.3, "coefsound": 20}
    rows = _knob_runs([(0.1, 0.050), (0.2, 0.0502), (0.3, 0.070)], "cfl", base, rng)
    rows += _knob_runs([(10, 0.050), (40, 0.030)], "coefsound", base, rng)
    rows.append({"cfl": 0.2, "coefsound": 20, "status": "unstable", "max_scour_depth": 9.0,
                 "steps": 1, "wall_time_s": 1.0, "max_density_error_water": 0.5})
    table = knob_summary(pd.DataFrame(rows), base)
    cfl = table[table.knob == "cfl"].set_index("value")
    assert list(cfl.verdict) == ["reference", "not resolved", "resolved"]
    assert cfl.loc[0.2, "runs"] == 7 and cfl.loc[0.2, "unstable"] == 1
    # six samples of sd 2 mm: the mean's standard error is 0.8 mm, 2 mm is 2.5 of it
    assert cfl.loc[0.2, "max_scour_depth_mean"] == pytest.approx(0.0502, abs=0.002)
    assert cfl.loc[0.3, "difference_ci_low"] > 0.0
    assert cfl.loc[0.3, "speedup_over_reference"] == pytest.approx(3.0)
    cs = table[table.knob == "coefsound"].set_index("value")
    # the reference of the sound speed is its largest value; cs 20 is the base
    # setting, the runs of cfl 0.3
    assert list(cs.index) == [10, 20, 40] and cs.loc[40, "verdict"] == "reference"
    assert cs.loc[20, "max_scour_depth_mean"] == cfl.loc[0.3, "max_scour_depth_mean"]
    assert cs.loc[10, "verdict"] == "resolved"
    # a difference of two such means: standard error 1.2 mm, 3 mm is 2.6 of it
    assert cs.loc[10, "difference_from_reference"] == pytest.approx(0.02, abs=0.003)
    wide = knob_summary(pd.DataFrame(rows), base, margin=0.05)
    assert set(wide.verdict) == {"reference", "not resolved"}


def test_knob_summary_takes_the_smoothing_length_against_its_largest_value():
    """A third knob, coefh: its reference is the largest h (the smoothest kernel), its
    rows are the runs with the other two knobs at base, and a run of another CFL at
    the base coefh does not enter them. The speed-up is the wall times' ratio (here
    coefh^2, as the pairs a particle sums)."""
    import pandas as pd
    rng = np.random.default_rng(5)
    base = {"cfl": 0.3, "coefsound": 20, "coefh": 1.0}
    rows = _knob_runs([(0.85, 0.050), (1.0, 0.0501)], "coefh", base, rng)
    rows += _knob_runs([(0.2, 0.080)], "cfl", base, rng)
    table = knob_summary(pd.DataFrame(rows), base)
    h = table[table.knob == "coefh"].set_index("value")
    assert list(h.index) == [0.85, 1.0] and h.loc[1.0, "verdict"] == "reference"
    assert h.loc[0.85, "verdict"] == "not resolved" and np.all(h.runs == 6)
    assert h.loc[0.85, "speedup_over_reference"] == pytest.approx(1.0 / 0.85 ** 2)
    assert h.loc[0.85, "cfl"] == 0.3 and h.loc[0.85, "coefsound"] == 20
    cfl = table[table.knob == "cfl"].set_index("value")
    assert cfl.loc[0.2, "verdict"] == "reference" and cfl.loc[0.3, "verdict"] == "resolved"


def test_welch_interval_of_four_equal_samples_has_their_pooled_degrees_of_freedom():
    """Four samples of one size n and spread s, weights (1, -1, -1, 1): standard error
    2 s / sqrt(n), and Welch-Satterthwaite gives the pooled 4 (n - 1) degrees of freedom
    exactly when the variances are equal."""
    from scipy import stats

    from dam_scour.analysis.ensemble import welch_interval_of_combination

    n, s = 6, 0.002
    d, lo, hi = welch_interval_of_combination([1, -1, -1, 1], [0.03, 0.02, 0.025, 0.018],
                                              [s] * 4, [n] * 4)
    # the same sums in another order: equal up to rounding
    assert d == pytest.approx(0.003, rel=1e-12)
    half = stats.t.ppf(0.975, 4 * (n - 1)) * 2.0 * s / math.sqrt(n)
    assert (lo, hi) == pytest.approx((d - half, d + half), rel=1e-12)
    # one sample of one run: no interval
    assert np.isnan(welch_interval_of_combination([1, -1], [0.0, 0.0], [s, np.nan],
                                                  [n, 1])[1])


def _two_case_levels(none, barrier, std, k=6):
    """A ladder summary of a no-barrier and a 25 mm barrier case at L = 0.5 m; std and k
    one value for every level, or (no barrier, barrier) pairs of per-level lists."""
    import pandas as pd

    if np.isscalar(std):
        std = ([std] * 3, [std] * 3)
    if np.isscalar(k):
        k = ([k] * 3, [k] * 3)
    rows = []
    for i, (case, height, means) in enumerate((("L500_H0", 0.0, none),
                                               ("L500_H25", 0.025, barrier))):
        for dp, m, sd, n in zip(LADDER, means, std[i], k[i], strict=True):
            rows.append({"case": case, "dp": dp, "realizations": n, "apron_length": 0.5,
                         "barrier_height": height, "max_scour_depth": m,
                         "max_scour_depth_std": sd})
    return pd.DataFrame(rows)


def test_effect_ladder_of_a_converging_difference():
    """S of both cases second-order in dp, the difference between them too (its own
    second-order series, -7 mm + 20 dp^2), with spreads far below its steps: the effect's
    ladder is monotone, its bound is the GCI of the difference's series, and the 7 mm
    effect lies beyond that bound and has one sign at every level."""
    from dam_scour.analysis.convergence import effect_table

    none = 0.026 + 200.0 * LADDER**2
    barrier = none - 0.007 + 20.0 * LADDER**2
    effect = effect_table(_two_case_levels(none, barrier, 1e-6), formal_order=2.0)
    row = effect.iloc[0]
    assert (row.case, row.reference) == ("L500_H25", "L500_H0")
    # rel 1e-9: the difference of two sums of rounded floats, 1e-16 each of ~0.03
    assert row.effect_finest == pytest.approx(-0.007 + 20.0 * LADDER[0] ** 2, rel=1e-9)
    assert row.verdict == "monotone" and row.finest_step_resolved
    expected = observed_order(LADDER, barrier - none, 2.0)["uncertainty"]
    # the same order solve on means that differ by rounding: rel 1e-9 is rounding-sized
    assert row.uncertainty_bound == pytest.approx(expected, rel=1e-9)
    assert row.same_sign_every_level and row.beyond_bound


def test_effect_ladder_the_spread_hides_and_one_that_changes_sign():
    """The measured ladder (5 / 8.33 / 12.5 mm, K = 6 / 12 / 12): the effect reads
    -7.0 / -7.8 / -11.8 mm. Its finest step (0.8 mm) is inside its interval, and so is
    the coarse one (4.0 mm, -8.3 to +0.3 mm: the 12.5 mm level's spreads of 6.0 and
    3.1 mm), so there is no bound; but the effect is resolved, negative, at every level.
    With the 12.5 mm spreads at 2 mm the coarse step is resolved (standard error 1.2 mm),
    and the effect converges within its spread from 8.33 mm on. An effect of -3 / +3 /
    -3 mm is resolved at every level, with no one sign."""
    from dam_scour.analysis.convergence import effect_table

    none = np.array([0.026755, 0.026348, 0.032565])
    barrier = np.array([0.019726, 0.018573, 0.020778])
    std = ([0.00182, 0.00203, 0.00598], [0.00197, 0.00175, 0.00307])
    k = ([6, 12, 12], [6, 12, 12])
    row = effect_table(_two_case_levels(none, barrier, std, k), 2.0).iloc[0]
    # the coarser level's effect minus the finer one's, as for S
    assert row.coarse_step == pytest.approx((barrier[2] - none[2]) - (barrier[1] - none[1]),
                                            rel=1e-12)
    assert not row.finest_step_resolved and not row.coarse_step_resolved
    assert row.verdict == "not resolved" and math.isnan(row.uncertainty_bound)
    assert row.effect_finest_resolved and row.same_sign_every_level
    assert not row.beyond_bound  # no bound to be beyond
    tight = ([0.00182, 0.00203, 0.002], [0.00197, 0.00175, 0.002])
    row = effect_table(_two_case_levels(none, barrier, tight, k), 2.0).iloc[0]
    assert row.coarse_step_resolved and row.verdict == "converged within spread"
    assert row.converged_from_dp == LADDER[1] and np.isfinite(row.uncertainty_bound)
    flip = none + np.array([-0.003, 0.003, -0.003])
    row = effect_table(_two_case_levels(none, flip, 0.0005, k=12), 2.0).iloc[0]
    assert row.effect_finest_resolved and not row.same_sign_every_level


def test_effect_ladder_needs_a_case_without_barrier():
    """Only barrier cases: no reference, no rows, and the table keeps its columns."""
    from dam_scour.analysis.convergence import effect_table

    levels = _two_case_levels([0.03] * 3, [0.02] * 3, 0.002)
    effect = effect_table(levels[levels.barrier_height > 0], 2.0)
    assert effect.empty and "uncertainty_bound" in effect.columns
