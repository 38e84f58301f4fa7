"""Realizations where they decide (snakemake --cores 2 resolve, docs/uncertainty.md).

The study starts with K realizations per case. Each round compares every case with the
least-mean case (ensemble.compare: different, equivalent within the design margin, or
not resolved) and adds realizations only to the cases left not resolved, and to the
least case itself while any is open (its spread is in every comparison), until each case
is different or equivalent, reaches max_realizations, or the core-hour budget of the
added runs is spent. A case's realizations keep their seeds, so the study's runs are the
first round's and a run is never computed twice.
"""

import numpy as np

from dam_scour.analysis.ensemble import (
    NOT_RESOLVED,
    compare,
    equivalence_interval,
    welch_interval,
)
from dam_scour.case import Case, case_label

LEAST = "least mean"
# why a case gets no more realizations
STOPPED_RESOLVED = "resolved"
STOPPED_MAX = "max_realizations"
STOPPED_BUDGET = "budget"


def standings(samples, design_margin, confidence=0.95):
    """{case key: (verdict, difference, ci, equivalence ci)} of every case against the
    least-mean case (verdict LEAST for that case)."""
    means = {k: float(v.mean()) for k, v in samples.items()}
    least = min(means, key=means.get)
    out = {}
    for key, v in samples.items():
        if key == least:
            out[key] = (LEAST, 0.0, (0.0, 0.0), (0.0, 0.0))
            continue
        d, lo, hi = welch_interval(v, samples[least], confidence)
        _, elo, ehi = equivalence_interval(v, samples[least], confidence)
        out[key] = (compare(v, samples[least], design_margin, confidence), d, (lo, hi),
                    (elo, ehi))
    return least, out


def plan_round(samples, realizations, spent_added_core_h, core_h_per_run, settings):
    """The next round from this one's samples ({(L, H): values}) and realizations
    ({(L, H): K}, the runs this round gathered). settings: design_margin, confidence,
    budget_core_h, max_realizations, step. Returns (cases, next_k, done): per case its
    standing and why it stopped (None while it goes on), the realizations each case
    runs next round (only the cases that grow), whether the loop ends, and the
    estimated core-hours of the next round's added runs."""
    margin, confidence = settings["design_margin"], settings["confidence"]
    cap, step = int(settings["max_realizations"]), int(settings["step"])
    least, standing = standings(samples, margin, confidence)
    open_cases = [k for k, s in standing.items() if s[0] == NOT_RESOLVED]
    grow = [k for k in open_cases if realizations[k] < cap]
    if grow and realizations[least] < cap:
        grow.append(least)
    # the budget: add runs, the most open case first (the widest interval relative to
    # the margin), while the added runs' estimated cost fits in what is left
    left = settings["budget_core_h"] - spent_added_core_h
    order = sorted(grow, key=lambda k: (k != least, -_openness(standing[k], margin)))
    next_k, cost = {}, 0.0
    for key in order:
        add = min(step, cap - realizations[key])
        if cost + add * core_h_per_run > left + 1e-12:
            continue
        cost += add * core_h_per_run
        next_k[key] = realizations[key] + add
    if next_k and least in next_k and not any(k != least for k in next_k):
        next_k, cost = {}, 0.0  # the least alone decides nothing
    cases = {}
    for key, (verdict, d, ci, eci) in standing.items():
        if key in next_k:
            stopped = None
        elif verdict == NOT_RESOLVED or (verdict == LEAST and open_cases):
            stopped = STOPPED_MAX if realizations[key] >= cap else STOPPED_BUDGET
        else:
            stopped = STOPPED_RESOLVED
        cases[key] = {"apron_length": key[0], "barrier_height": key[1],
                      "case": Case(*key).name, "label": case_label(*key),
                      "realizations": int(realizations[key]),
                      "mean": float(samples[key].mean()), "verdict": verdict,
                      "difference": _finite(d), "ci": [_finite(ci[0]), _finite(ci[1])],
                      "equivalence_ci": [_finite(eci[0]), _finite(eci[1])],
                      "stopped": stopped}
    return cases, next_k, not next_k, cost


def _openness(standing, margin):
    """How far a case is from a verdict: the width of its equivalence interval over
    the margin (NaN, no spread yet, counts as the most open)."""
    lo, hi = standing[3]
    width = hi - lo
    return np.inf if not np.isfinite(width) else width / max(margin, 1e-12)


def _finite(v):
    v = float(v)
    return v if np.isfinite(v) else None
