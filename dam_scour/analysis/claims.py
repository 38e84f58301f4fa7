"""The paper's claims (docs/study.md), each tested on the study database with its confidence.

Every verdict is computed from the ensemble: "holds" or "refuted" only where the
confidence interval of the measured effect excludes zero (or the stated band) on one side,
else "not resolved at this resolution and K". Nothing here is typed in from the paper.
"""

import numpy as np
import pandas as pd

from dam_scour.analysis.database import figure_of_merit
from dam_scour.analysis.ensemble import (
    DIFFERENT,
    EQUIVALENT,
    NOT_RESOLVED,
    case_samples,
    compare,
    equivalence_interval,
    mean_draws,
    t_half,
    welch_interval,
)
from dam_scour.case import barrier_label


def _verdict(lo, hi, holds_if_negative=True, margin=0.0):
    """holds / refuted / not resolved from the interval of an effect whose sign says:
    resolved only where the whole interval lies beyond +-margin on one side."""
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return NOT_RESOLVED
    if hi < -margin:
        return "holds" if holds_if_negative else "refuted"
    if lo > margin:
        return "refuted" if holds_if_negative else "holds"
    return NOT_RESOLVED


# what the effect of a claim must be for the claim to hold (the `holds_if` column): below
# zero, above zero, inside +-design_margin (a claim of no effect), inside a time band
NEGATIVE, POSITIVE, INSIDE_MARGIN, INSIDE_BAND = ("negative", "positive", "inside the margin",
                                                  "inside the band")


def _row(claim, case, quantity, value, lo, hi, units, verdict, holds_if=NEGATIVE):
    return {"claim": claim, "case": case, "quantity": quantity, "value": value,
            "ci_low": lo, "ci_high": hi, "units": units, "verdict": verdict,
            "holds_if": holds_if}


def _mm(v):
    return v * 1000.0


def claims_table(ds, name="max_scour_depth", instant=None, confidence=0.95,
                 peak_time=1.2, time_band=0.2, margin=0.0, n_boot=10000,
                 seed=0, design_margin=None) -> pd.DataFrame:
    """One row per claim and apron length (and a summary row where a claim spans the
    grid): the measured effect in mm (or s), its confidence interval, and the verdict
    (an effect is resolved only where its interval lies beyond +-margin, in m). With a
    design_margin (m), the claim of no effect ("the apron length matters little") is
    tested for equivalence: `test` says which kind of test gave each verdict."""
    samples = case_samples(figure_of_merit(ds, name, instant))
    Ls = sorted({k[0] for k in samples})
    Hs = sorted({k[1] for k in samples})
    barriers = [h for h in Hs if h > 0]
    rows = []
    what = name if instant is None else f"{name} at {instant:g} s"
    if 0.0 in Hs and barriers:
        low, high = barriers[0], barriers[-1]
        for L in Ls:
            if (L, 0.0) not in samples:
                continue
            if (L, low) in samples:
                d, lo, hi = welch_interval(samples[(L, low)], samples[(L, 0.0)], confidence)
                rows.append(_row(f"a low barrier (H = {low * 1000:g} mm) reduces the scour",
                                 f"L = {L:g} m", f"{what}: S(H = {low * 1000:g} mm) - S(none)",
                                 _mm(d), _mm(lo), _mm(hi), "mm", _verdict(lo, hi, True, margin)))
            if high != low and (L, high) in samples:
                d, lo, hi = welch_interval(samples[(L, high)], samples[(L, 0.0)], confidence)
                rows.append(_row(f"a too-high barrier (H = {high * 1000:g} mm) scours "
                                 "deeper than none", f"L = {L:g} m",
                                 f"{what}: S(H = {high * 1000:g} mm) - S(none)",
                                 _mm(d), _mm(lo), _mm(hi), "mm",
                                 _verdict(lo, hi, False, margin), POSITIVE))
            rows.extend(_optimum_height_rows(samples, L, Hs, what, confidence, margin))
    rows.extend(_length_against_height(samples, Ls, Hs, what, confidence, margin, n_boot,
                                       seed))
    rows.extend(_peak_time_rows(ds, peak_time, time_band, confidence))
    table = pd.DataFrame(rows).assign(test="difference")
    if design_margin is not None:
        extra = pd.DataFrame(_length_matters_little(samples, Ls, Hs, what, confidence,
                                                    design_margin))
        table = pd.concat([table, extra.assign(test="equivalence")], ignore_index=True)
    return table


def _length_matters_little(samples, Ls, Hs, what, confidence, design_margin):
    """A claim of no effect, tested both ways (docs/uncertainty.md): per barrier state,
    S(longest apron) - S(shortest); holds where the two one-sided tests put it inside
    +-design_margin (its 2 confidence - 1 interval, reported here), refuted where its
    `confidence` interval excludes zero, else not resolved."""
    if len(Ls) < 2:
        return []
    rows = []
    short, long = Ls[0], Ls[-1]
    for H in Hs:
        if (short, H) not in samples or (long, H) not in samples:
            continue
        a, b = samples[(long, H)], samples[(short, H)]
        verdict = {DIFFERENT: "refuted", EQUIVALENT: "holds"}.get(
            compare(a, b, design_margin, confidence), NOT_RESOLVED)
        d, lo, hi = equivalence_interval(a, b, confidence)
        rows.append(_row(f"the apron length matters little (within +-"
                         f"{design_margin * 1000:g} mm)", barrier_label(H),
                         f"{what}: S(L = {long:g} m) - S(L = {short:g} m); "
                         f"{(2 * confidence - 1) * 100:g} % interval (two one-sided tests)",
                         _mm(d), _mm(lo), _mm(hi), "mm", verdict, INSIDE_MARGIN))
    return rows


def _optimum_height_rows(samples, L, Hs, what, confidence, margin, near=0.025):
    """An optimum height near 25 mm: S at that height below both neighbours of the grid
    (an interior minimum), each difference resolved."""
    if near not in Hs or Hs.index(near) in (0, len(Hs) - 1):
        return []
    i = Hs.index(near)
    below, above = Hs[i - 1], Hs[i + 1]
    if not all((L, h) in samples for h in (below, near, above)):
        return []
    d1, lo1, hi1 = welch_interval(samples[(L, near)], samples[(L, below)], confidence)
    d2, lo2, hi2 = welch_interval(samples[(L, near)], samples[(L, above)], confidence)
    v1, v2 = _verdict(lo1, hi1, True, margin), _verdict(lo2, hi2, True, margin)
    if v1 == "holds" and v2 == "holds":
        verdict = "holds"
    elif "refuted" in (v1, v2):
        verdict = "refuted"
    else:
        verdict = NOT_RESOLVED
    # the larger of the two differences (the weaker side of the minimum) is reported
    d, lo, hi = (d1, lo1, hi1) if d1 >= d2 else (d2, lo2, hi2)
    return [_row(f"an optimum barrier height exists near {near * 1000:g} mm", f"L = {L:g} m",
                 f"{what}: max(S({near * 1000:g} mm) - S({below * 1000:g} mm), "
                 f"S({near * 1000:g} mm) - S({above * 1000:g} mm))",
                 _mm(d), _mm(lo), _mm(hi), "mm", verdict)]


def _effects(means, Ls, Hs):
    """Range over L of the mean over H, and range over H of the mean over L."""
    grid = np.array([[means[(L, H)] for H in Hs] for L in Ls])
    by_L, by_H = grid.mean(axis=1), grid.mean(axis=0)
    return np.ptp(by_H) - np.ptp(by_L)


def _length_against_height(samples, Ls, Hs, what, confidence, margin, n_boot, seed):
    """The apron length matters less than the barrier height: the spread of the case
    means over H (averaged over L) minus that over L (averaged over H), its interval
    from draws of every case's mean (ensemble.mean_draws)."""
    if len(Ls) < 2 or len(Hs) < 2 or any((L, H) not in samples for L in Ls for H in Hs):
        return []
    means = {k: v.mean() for k, v in samples.items()}
    d = _effects(means, Ls, Hs)
    lo = hi = np.nan
    draws = mean_draws(samples, n_boot, seed)
    if draws is not None:
        effect = np.array([_effects({k: v[b] for k, v in draws.items()}, Ls, Hs)
                           for b in range(n_boot)])
        lo, hi = np.quantile(effect, [0.5 - 0.5 * confidence, 0.5 + 0.5 * confidence])
    return [_row("the apron length matters less than the barrier height", "all",
                 f"{what}: range over H - range over L of the case means",
                 _mm(d), _mm(lo), _mm(hi), "mm", _verdict(lo, hi, False, margin),
                 POSITIVE)]


def _peak_time_rows(ds, peak_time, band, confidence):
    """Max scour near t = 1.2 s in all cases: each case's t-interval of the time of the
    maximum of S(t) inside [peak_time - band, peak_time + band] (holds), one entirely
    outside it (refuted), else not resolved."""
    if "max_scour_time" not in ds:
        return []
    samples = case_samples(figure_of_merit(ds, "max_scour_time"))
    inside, outside, worst = [], [], None
    for key, v in samples.items():
        m, half = float(v.mean()), t_half(v, confidence)
        lo, hi = m - half, m + half
        inside.append(bool(lo >= peak_time - band and hi <= peak_time + band))
        if hi < peak_time - band or lo > peak_time + band:
            outside.append(key)
        if worst is None or abs(m - peak_time) > abs(worst[1] - peak_time):
            worst = (key, m, lo, hi)
    if worst is None:
        return []
    verdict = "refuted" if outside else ("holds" if all(inside) else NOT_RESOLVED)
    (L, H), m, lo, hi = worst
    label = f"L = {L:g} m, " + (f"H = {H * 1000:g} mm" if H > 0 else "no barrier")
    return [_row(f"the maximum scour occurs near t = {peak_time:g} s (+-{band:g} s) in "
                 f"all cases", f"farthest case: {label}",
                 "time of the maximum of S(t) over the analysis window", m, lo, hi, "s",
                 verdict, INSIDE_BAND)]
