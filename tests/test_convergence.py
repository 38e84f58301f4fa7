"""GCI / observed order against manufactured sequences with known order."""

import math

import numpy as np
import pytest

from solver.convergence import coarse_uncertainty, observed_order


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
