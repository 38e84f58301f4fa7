"""The closure ledger's measured column (docs/closures.md): the effect of each closure
variant, or of one constant moved alone, on the figure of merit of a few study cases,
against the reference closure; and the ledger page, rendered from the committed record
of those effects so that no number in it is typed by hand."""

import re

import numpy as np
import pandas as pd

from dam_scour.analysis.database import figure_of_merit
from dam_scour.analysis.ensemble import compare_paired, paired_interval
from dam_scour.analysis.flume import admission_rows
from dam_scour.case import case_label

COLUMNS = ["variant", "settings", "apron_length", "barrier_height", "case", "dp",
           "realizations", "reference_mean", "mean", "effect", "ci_low", "ci_high",
           "verdict"]


def one_at_a_time_effects(studies: dict, settings: dict, name="max_scour_depth",
                          instant=None, confidence=0.95, design_margin=0.002,
                          dp=None) -> pd.DataFrame:
    """studies: {variant: study dataset of the effect cases}, the reference first.
    One row per variant and case: the variant's ensemble mean minus the reference's
    (mm), with its interval at `confidence` and the verdict (different / equivalent
    within +-design_margin / not resolved). Realization r of a variant has the seed of
    the reference's realization r, so the two are compared pair by pair
    (ensemble.paired_interval): what the seed puts into both cancels."""
    names = list(studies)
    reference = _by_realization(studies[names[0]], name, instant)
    rows = []
    for variant in names[1:]:
        samples = _by_realization(studies[variant], name, instant)
        for key in sorted(reference, key=lambda k: (k[0], -k[1])):
            if key not in samples:
                continue
            common = sorted(set(samples[key]) & set(reference[key]))
            a = np.array([samples[key][r] for r in common])
            b = np.array([reference[key][r] for r in common])
            d, lo, hi = paired_interval(a, b, confidence)
            rows.append({"variant": variant, "settings": "; ".join(settings.get(variant, [])),
                         "apron_length": key[0], "barrier_height": key[1],
                         "case": case_label(*key), "dp": dp,
                         "realizations": int(np.isfinite(a - b).sum()),
                         "reference_mean": 1000.0 * np.nanmean(b),
                         "mean": 1000.0 * np.nanmean(a),
                         "effect": 1000.0 * d, "ci_low": 1000.0 * lo,
                         "ci_high": 1000.0 * hi,
                         "verdict": compare_paired(a, b, design_margin, confidence)})
    return pd.DataFrame(rows, columns=COLUMNS)


def _by_realization(ds, name, instant):
    """{(L, H): {realization: value}} of the figure of merit (NaN kept: pairs drop it)."""
    values = figure_of_merit(ds, name, instant)
    return {(float(L), float(H)): {int(r): float(values.sel(apron_length=L, barrier_height=H,
                                                             realization=r))
                                   for r in values.realization.values}
            for L in values.apron_length.values for H in values.barrier_height.values}


# a cell of the ledger's template: {{effect: variant_a, variant_b}}
PLACEHOLDER = re.compile(r"\{\{\s*effect:\s*([a-z0-9_,\s]+?)\s*\}\}")


def _signed(v):
    return f"{v:+.1f}" if np.isfinite(v) else "n/a"


def effect_cell(effects: pd.DataFrame, variants) -> str:
    """The measured effect of the variants on each case, as one table cell: per variant,
    per case (the table's order) 'effect [low, high]' in mm, in bold where the interval
    excludes zero, and 'equivalent' where it lies inside the design margin."""
    parts = []
    for variant in variants:
        rows = effects[effects.variant == variant]
        if rows.empty:
            raise KeyError(f"the effects record has no variant '{variant}'")
        cells = []
        for _, r in rows.iterrows():
            text = f"{_signed(r.effect)} [{_signed(r.ci_low)}, {_signed(r.ci_high)}]"
            if r.verdict == "different":
                text = f"**{text}**"
            elif r.verdict == "equivalent":
                text += " equivalent"
            cells.append(text)
        parts.append(f"`{variant}`: " + " / ".join(cells))
    return "; ".join(parts)


def render_ledger(template: str, effects: pd.DataFrame, admission=None) -> str:
    """The ledger page: the template with each {{effect: ...}} replaced by its cell,
    the record's provenance (cases, dp, K) where {{effect_setup}} stands, and the
    admission record's table (analysis.flume.admission_table) where {{admission}}
    stands."""
    cases = list(dict.fromkeys(effects.case))
    dp = effects.dp.dropna().unique()
    k = int(effects.realizations.min()) if len(effects) else 0
    setup = (f"{' / '.join(cases)}, dp = {dp[0] * 1000:g} mm, K = {k} realizations per "
             "case and variant" if len(dp) else "no record")
    text = template.replace("{{effect_setup}}", setup)
    if "{{admission}}" in text:
        if admission is None:
            raise ValueError("the template has {{admission}} but no admission record")
        runs = admission.run_ids.iloc[0] if "run_ids" in admission else "?"
        text = text.replace("{{admission}}", "\n".join(
            [f"Over flume runs {runs} (`snakemake --cores 2 flume_admission`; validation.md, "
             "\"The admission rule applied\"):", ""] + admission_rows(admission)))
    return PLACEHOLDER.sub(
        lambda m: effect_cell(effects, [v.strip() for v in m.group(1).split(",")]), text)
