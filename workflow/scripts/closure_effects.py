"""Snakemake script: the effect cases' runs under every variant ->
results/closures/effects.csv (analysis/ledger.py)."""

import logging

from dam_scour.analysis.ledger import one_at_a_time_effects
from dam_scour.analysis.study import gather
from dam_scour.run import configure_job
from dam_scour.scene import load_scene

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
by_variant = {}
for (variant, r, overrides), path in zip(p.runs, sm.input.runs, strict=True):
    sha = load_scene(p.scene, overrides, dp=p.dp, t_end=p.t_end).sha256
    by_variant.setdefault(variant, []).append((r, path, sha))
studies = {v: gather(runs, p.window, None, p.instants, p.confidence)
           for v, runs in by_variant.items()}
table = one_at_a_time_effects(studies, dict(p.settings), p.figure_of_merit, p.instant,
                              p.confidence, p.design_margin, dp=p.dp)
table.to_csv(sm.output.effects, index=False, float_format="%.4g")
logging.info("%s", table.to_string(index=False))
