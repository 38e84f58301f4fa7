"""The onset of motion held to measurements (analysis/onset.py): the model's critical
Shields number and each bed-load law's own threshold against the incipient-motion
observations of flume studies near the grain's D* (an independent reference: the
thresholds come from formulas and fits, the observations from the packaged compilation)."""

import pytest

from dam_scour.analysis.onset import (
    d_star,
    materials_of_scenes,
    observations,
    observed_band,
    onset_table,
)


def test_d_star_of_the_study_grain_by_hand():
    """PVC, d = 3.5 mm, rho_s = 1540 kg/m3 in water at 20 C: D* = 0.0035 (0.54 x 9.81 /
    1e-12)^(1/3) = 61.0 (implementation check of the formula)."""
    assert d_star(0.0035, 1540.0) == pytest.approx(0.0035 * (0.54 * 9.81 / 1e-12) ** (1 / 3))
    assert d_star(0.0035, 1540.0) == pytest.approx(61.0, abs=0.1)


def test_the_compilation_is_the_published_one():
    """The packaged file holds the 511 observations of the compilation, with Shields
    stresses of 0.008-0.3 (the range of flume thresholds) and a citation on every row."""
    data = observations()
    assert len(data) == 511
    assert data.citation.notna().all()
    assert 0.005 < data.theta_c.min() and data.theta_c.max() < 0.35


def test_every_threshold_of_the_model_lies_in_the_observed_scatter():
    """For the study's PVC (D* 61) and the validation sand (D* 46), the default theta_c
    (Soulsby & Whitehouse 1997) and the thresholds of Meyer-Peter & Mueller, Wong &
    Parker and Nielsen lie inside the central 80 % of the 80-100 flume observations with
    D* within a factor two (the scatter of the observations is the uncertainty of
    theta_c itself: definitions of motion differ by a factor of about two). The
    observations' median, 0.033-0.034, lies below every one of them: if anything the
    model's grains start to move late."""
    table = onset_table(materials_of_scenes())
    assert set(table.material) == {"pvc", "sand"}
    assert (table.observations >= 50).all()  # enough observations for a 10-90 % band
    assert table.inside.all(), table[~table.inside]
    assert (table.observed_median < table.theta_c).all()


@pytest.mark.parametrize("theta", [0.012, 0.12])
def test_a_threshold_off_by_a_factor_three_is_not_supported(theta):
    """The companion: a theta_c a factor of three below or above the model's lies outside
    the observed band near the PVC's D*, so the check above can fail."""
    band = observed_band(d_star(0.0035, 1540.0))
    assert not band["low"] <= theta <= band["high"]
