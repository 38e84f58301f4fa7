"""What holds under every closure (analysis/robustness.py): the robust verdict of a claim
from its verdicts under the closures, on hand-made tables whose answer is known."""

import numpy as np
import pandas as pd
import pytest

from dam_scour.analysis.robustness import (
    DEPENDS,
    HOLDS_EVERYWHERE,
    REFUTED_EVERYWHERE,
    robust_claims,
    robust_verdict,
)

NR = "not resolved"


@pytest.mark.parametrize("verdicts, robust", [
    (["holds", "holds", "holds"], HOLDS_EVERYWHERE),
    (["refuted", "refuted"], REFUTED_EVERYWHERE),
    (["holds", "refuted", "holds"], DEPENDS),
    (["holds", NR, "refuted"], DEPENDS),  # a contradiction outweighs an open verdict
    (["holds", "holds", NR], NR),  # one closure leaves it open: not robust
    ([NR, NR], NR),
])
def test_the_robust_verdict_of_a_claim(verdicts, robust):
    assert robust_verdict(verdicts) == robust


def _claims(rows):
    return pd.DataFrame([{"closure": c, "claim": claim, "case": case, "quantity": "S",
                          "value": v, "ci_low": v - 1.0, "ci_high": v + 1.0, "units": "mm",
                          "verdict": verdict}
                         for c, claim, case, v, verdict in rows])


def test_robust_claims_counts_verdicts_and_names_the_closures_that_differ():
    table = _claims([
        ("reference", "a low barrier reduces the scour", "L = 0.5 m", -5.0, "holds"),
        ("wong_parker", "a low barrier reduces the scour", "L = 0.5 m", -2.0, "holds"),
        ("nielsen", "a low barrier reduces the scour", "L = 0.5 m", 0.5, NR),
        ("reference", "a too-high barrier scours deeper", "L = 0.5 m", 3.0, "holds"),
        ("wong_parker", "a too-high barrier scours deeper", "L = 0.5 m", -3.0, "refuted"),
        ("nielsen", "a too-high barrier scours deeper", "L = 0.5 m", 4.0, "holds"),
    ])
    robust = robust_claims(table).set_index("claim")
    low = robust.loc["a low barrier reduces the scour"]
    assert low.robust == NR and (low.holds, low.refuted, low.not_resolved) == (2, 0, 1)
    assert low.differs_under == "nielsen" and low.closures == 3
    assert (low.value_min, low.value_max) == (-5.0, 0.5)
    assert (low.ci_low_min, low.ci_high_max) == (-6.0, 1.5)
    high = robust.loc["a too-high barrier scours deeper"]
    assert high.robust == DEPENDS and high.differs_under == "wong_parker"


def test_a_claim_over_the_whole_grid_is_one_row_whatever_case_decides_it():
    """The peak-time claim names the case farthest from it, which differs between
    closures: still one row, over all cases."""
    claim = "the maximum scour occurs near t = 1.2 s (+-0.2 s) in all cases"
    table = _claims([("reference", claim, "farthest case: L = 0.25 m, H = 25 mm", 1.9,
                      "refuted"),
                     ("wong_parker", claim, "farthest case: L = 0.5 m, no barrier", 0.6,
                      "refuted")])
    robust = robust_claims(table)
    assert len(robust) == 1 and robust.case.iloc[0] == "all cases"
    assert robust.robust.iloc[0] == REFUTED_EVERYWHERE


def test_pooled_effect_is_dersimonian_laird_by_hand():
    """Implementation check against DerSimonian & Laird (1986) written out: effects 1, 2,
    3, 0.5 with variances 0.2, 0.3, 0.25, 0.4 (given as 95 % intervals read as normal):
    w = 1/v, Q = sum w (y - y_w)^2, tau^2 = max(0, (Q - 3) / (sum w - sum w^2 / sum w)),
    mu = sum w* y / sum w* with w* = 1 / (v + tau^2), and the prediction interval
    mu +- t(2) sqrt(tau^2 + 1 / sum w*)."""
    from scipy import stats

    from dam_scour.analysis.robustness import pooled_effect

    y = np.array([1.0, 2.0, 3.0, 0.5])
    v = np.array([0.2, 0.3, 0.25, 0.4])
    z = stats.norm.ppf(0.975)
    got = pooled_effect(y, y - z * np.sqrt(v), y + z * np.sqrt(v))
    w = 1 / v
    yw = np.sum(w * y) / w.sum()
    q = np.sum(w * (y - yw) ** 2)
    tau2 = max(0.0, (q - 3) / (w.sum() - np.sum(w**2) / w.sum()))
    ws = 1 / (v + tau2)
    mu = np.sum(ws * y) / ws.sum()
    half = stats.t.ppf(0.975, 2) * np.sqrt(tau2 + 1 / ws.sum())
    assert got["pooled"] == pytest.approx(mu, rel=1e-9)
    assert got["tau"] == pytest.approx(np.sqrt(tau2), rel=1e-9)
    assert (got["prediction_low"], got["prediction_high"]) == pytest.approx(
        (mu - half, mu + half), rel=1e-9)
    assert pooled_effect(y[:2], y[:2] - 1, y[:2] + 1) is None  # two closures: no interval
    # closures that agree better than their errors (Q < k - 1): tau^2 truncated at zero,
    # the fixed-effect mean and its standard error sqrt(1 / sum w) = 0.5
    same = np.array([1.0, 1.1, 0.9, 1.05])
    got = pooled_effect(same, same - z, same + z)
    assert got["tau"] == 0.0 and got["pooled"] == pytest.approx(same.mean())
    assert got["prediction_high"] - got["pooled"] == pytest.approx(
        stats.t.ppf(0.975, 2) * 0.5, rel=1e-9)


def test_the_prediction_interval_covers_a_further_closure():
    """Ten closures whose true effects scatter about -4 mm by tau = 3 mm, each measured
    with a 2 mm standard error: the 95 % prediction interval covers the true effect of an
    eleventh closure in 88-99 % of 400 seeded trials (Higgins et al. 2009 report close to
    nominal coverage at ten studies; 88 % is 3.9 binomial standard errors below 95 %, so a
    coverage that was really 85 % would fail), and gives 'holds for a further closure' to
    'a low barrier reduces the scour' only where the interval lies below zero."""
    from dam_scour.analysis.robustness import pooled_effect, pooled_verdict

    rng = np.random.default_rng(11)
    covered, holds = 0, 0
    n = 400
    for _ in range(n):
        theta = -4.0 + 3.0 * rng.standard_normal(11)
        y = theta[:10] + 2.0 * rng.standard_normal(10)
        p = pooled_effect(y, y - 1.96 * 2.0, y + 1.96 * 2.0)
        covered += p["prediction_low"] <= theta[10] <= p["prediction_high"]
        verdict = pooled_verdict(p, "negative")
        assert (verdict == "holds for a further closure") == (p["prediction_high"] < 0)
        holds += verdict == "holds for a further closure"
    assert 0.88 <= covered / n <= 0.99, covered / n
    assert 0 < holds < n  # -4 +- about 7.5 mm: sometimes below zero, not always


def test_robust_claims_pool_the_closures():
    """A low barrier's effect under five closures, -6 to -3 mm with +-1 mm intervals:
    holds under every closure, and for a further closure (the prediction interval lies
    below zero); with one closure at +8 mm the claim depends on the closure and the
    pooled verdict is not resolved. The time claim is not pooled."""
    claim = "a low barrier reduces the scour"
    rows = [(f"c{k}", claim, "L = 0.5 m", v, "holds")
            for k, v in enumerate([-6.0, -5.0, -4.0, -3.5, -3.0])]
    robust = robust_claims(_claims(rows).assign(holds_if="negative"))
    assert robust.robust.iloc[0] == HOLDS_EVERYWHERE
    assert robust.pooled_verdict.iloc[0] == "holds for a further closure"
    # a further closure's interval is wider than the five seen (they scatter by more
    # than their +-1 mm errors, so tau > 0 and t(3) = 3.18 widens it): it spans -6 to -3
    assert robust.tau.iloc[0] > 0
    assert robust.prediction_low.iloc[0] < -6.0 and -3.0 < robust.prediction_high.iloc[0]
    rows[-1] = ("c4", claim, "L = 0.5 m", 8.0, "refuted")
    robust = robust_claims(_claims(rows).assign(holds_if="negative"))
    assert robust.robust.iloc[0] == DEPENDS and robust.pooled_verdict.iloc[0] == NR
    time = _claims([(f"c{k}", "the maximum scour occurs near t = 1.2 s", "farthest case: x",
                     1.0 + 0.1 * k, "holds") for k in range(4)]).assign(
        holds_if="inside the band")
    assert robust_claims(time).pooled_verdict.iloc[0] == "not pooled"
