"""The resolve loop's planner (analysis/resolve.py) on hand-made ensembles whose standing
against the least is known: only open cases (and the least) get realizations, within
max_realizations and the core-hour budget, and each case says why it stopped."""

import numpy as np

from dam_scour.analysis.resolve import plan_round

TIGHT = np.array([0.0200, 0.0201, 0.0199])
SETTINGS = {"design_margin": 0.002, "confidence": 0.95, "budget_core_h": 1.0,
            "max_realizations": 9, "step": 2}


def _samples():
    """The least (0.5, 0.025); one case 8 mm worse (different); one 0.1 mm worse with
    the least's spread (equivalent); one 1 mm worse with a 3 mm spread (open)."""
    return {(0.5, 0.025): TIGHT, (0.5, 0.0): TIGHT + 0.008,
            (0.25, 0.025): TIGHT + 0.0001,
            (0.75, 0.025): TIGHT + 0.001 + np.array([0.003, -0.003, 0.0])}


def test_only_the_open_case_and_the_least_get_more_realizations():
    samples = _samples()
    k = dict.fromkeys(samples, 3)
    cases, grow, done, cost = plan_round(samples, k, 0.0, 0.01, SETTINGS)
    assert grow == {(0.75, 0.025): 5, (0.5, 0.025): 5} and not done
    assert cost == 4 * 0.01  # two cases, two realizations each, 0.01 core-h a run
    assert cases[(0.5, 0.0)]["verdict"] == "different"
    assert cases[(0.25, 0.025)]["verdict"] == "equivalent"
    assert cases[(0.75, 0.025)]["verdict"] == "not resolved"
    assert cases[(0.5, 0.025)]["verdict"] == "least mean"
    assert cases[(0.5, 0.0)]["stopped"] == "resolved" and cases[(0.75, 0.025)]["stopped"] is None


def test_the_budget_and_the_cap_stop_the_loop_and_say_so():
    """A budget left for less than the least's and the open case's runs: nothing runs
    (the least alone decides nothing) and the open case stops for the budget; at
    max_realizations it stops for the cap; with every case resolved the loop ends with
    'resolved' everywhere."""
    samples = _samples()
    k = dict.fromkeys(samples, 3)
    cases, grow, done, cost = plan_round(samples, k, 0.97, 0.01, SETTINGS)
    assert grow == {} and done and cost == 0.0
    assert cases[(0.75, 0.025)]["stopped"] == "budget"
    k[(0.75, 0.025)] = 9
    cases, grow, done, _ = plan_round(samples, k, 0.0, 0.01, SETTINGS)
    assert grow == {} and done and cases[(0.75, 0.025)]["stopped"] == "max_realizations"
    settled = {key: v for key, v in samples.items() if key != (0.75, 0.025)}
    cases, grow, done, _ = plan_round(settled, dict.fromkeys(settled, 3), 0.0, 0.01,
                                      SETTINGS)
    assert done and {c["stopped"] for c in cases.values()} == {"resolved"}


def test_a_round_never_plans_past_the_budget():
    """Ten open cases, 0.05 core-h left at 0.01 a run and two realizations each: the
    least (2 runs) and one open case (2 runs) fit, a second would not."""
    samples = {(0.5, 0.025): TIGHT}
    for i in range(10):
        samples[(0.25 + 0.01 * i, 0.05)] = (TIGHT + 0.001 + 0.0001 * i
                                            + np.array([0.003, -0.003, 0.0]))
    cases, grow, done, cost = plan_round(samples, dict.fromkeys(samples, 3), 0.95, 0.01,
                                         SETTINGS)
    assert len(grow) == 2 and (0.5, 0.025) in grow and cost <= 0.05 + 1e-12
    assert sum(c["stopped"] == "budget" for c in cases.values()) == 9
