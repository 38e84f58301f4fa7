"""The closure ledger's measured column (analysis/ledger.py): one-at-a-time effects on
hand-made studies whose effect is known, and the page rendered from them. These check
the implementation (the effect and its verdict), not the sediment model."""

import numpy as np
import pytest
import xarray as xr

from dam_scour.analysis.ledger import one_at_a_time_effects, render_ledger

OFFSETS = np.array([-0.0001, 0.0, 0.0001])  # m, per realization of the reference
SHUFFLED = np.array([0.0001, -0.0001, 0.0])  # m: a variant's own offsets, K = 3


def _study(with_barrier, without, offsets=OFFSETS):
    values = np.array([[[without + o for o in offsets], [with_barrier + o for o in offsets]]])
    return xr.Dataset({"max_scour_depth": (("apron_length", "barrier_height", "realization"),
                                           values, {"units": "m"})},
                      coords={"apron_length": [0.5], "barrier_height": [0.0, 0.025],
                              "realization": np.arange(3)})


def _effects():
    studies = {"reference": _study(0.020, 0.030), "deeper": _study(0.026, 0.030, SHUFFLED),
               "same": _study(0.0202, 0.0301)}
    return one_at_a_time_effects(studies, {"deeper": ["sediment.x=1"]}, dp=0.0125)


def test_an_effect_is_the_variant_minus_the_reference_with_its_verdict():
    """Paired by realization (one seed each): +6 mm on the barrier case, the pairs'
    differences 6 + (0.2, -0.1, -0.1) mm, so its interval is +-t(0.975, 2) s / sqrt(3)
    with s = sqrt(0.03) mm (by hand: 0.430 mm), different; on the case without, the
    differences (0.2, -0.1, -0.1) mm: not resolved against 0 and inside +-2 mm
    (equivalent); a variant off by 0.2 / 0.1 mm in every pair: equivalent."""
    from scipy import stats

    table = _effects()
    deeper = table[table.variant == "deeper"].set_index("barrier_height")
    assert deeper.loc[0.025, "effect"] == pytest.approx(6.0, abs=1e-9)
    half = stats.t.ppf(0.975, 2) * np.sqrt(0.03) / np.sqrt(3)
    assert deeper.loc[0.025, "ci_high"] - 6.0 == pytest.approx(half, rel=1e-9)
    assert deeper.loc[0.025, "verdict"] == "different"
    assert deeper.loc[0.0, "effect"] == pytest.approx(0.0, abs=1e-9)
    assert deeper.loc[0.0, "verdict"] == "equivalent"
    assert set(table[table.variant == "same"].verdict) == {"equivalent"}
    assert list(table.case.drop_duplicates()) == ["L = 0.50 m, H = 25 mm",
                                                  "L = 0.50 m, no barrier"]


def test_the_page_puts_each_variants_effects_in_its_cell():
    """{{effect: a, b}} becomes one cell with both variants, bold where resolved;
    {{effect_setup}} states the cases, dp and K; an unknown variant is an error."""
    table = _effects()
    page = render_ledger("| k | {{effect: deeper, same}} |\n{{effect_setup}}\n", table)
    assert "`deeper`: **+6.0 [" in page and "`same`: +0.2 [" in page
    assert "dp = 12.5 mm, K = 3" in page and "{{" not in page
    with pytest.raises(KeyError, match="nowhere"):
        render_ledger("{{effect: nowhere}}", table)


def test_the_page_puts_the_admission_record_where_the_template_asks():
    """{{admission}} becomes the admission table, one row a variant with its verdict
    and, for a variant outside a band, which check it fails; a template that asks for
    it without a record is an error, not a page with the placeholder left in."""
    import pandas as pd
    admission = pd.DataFrame([
        {"variant": "reference", "runs": 1, "steady_runs": 1, "velocity_ratio": 0.61,
         "velocity_inside": False, "stress_ratio": 1.0, "stress_inside": True,
         "flux_ratio": 1.1, "flux_inside": True, "admitted": False, "why": "velocity",
         "run_ids": "1083"}])
    page = render_ledger("{{admission}}\n", _effects(), admission)
    assert "| `reference` | 1 of 1 | 0.61 (outside) | 1.00 | 1.10 | no: velocity |" in page
    assert "runs 1083" in page and "{{" not in page
    with pytest.raises(ValueError, match="admission"):
        render_ledger("{{admission}}\n", _effects())
