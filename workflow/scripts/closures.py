"""Snakemake script: the closure variants' study.nc -> results/closures/study.nc,
claims.csv, optimum.json and results/robust_claims.csv (analysis/robustness.py)."""

import json
import logging

from dam_scour.analysis.database import open_study, optimum
from dam_scour.analysis.plots import fig8, fig9
from dam_scour.analysis.robustness import (
    closure_claims,
    closure_envelope,
    closure_optimum,
    closure_study,
    closure_surfaces,
    robust_claims,
)
from dam_scour.analysis.study import write_study
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
studies = {name: open_study(path).load()
           for name, path in zip(p.closures, sm.input.studies, strict=True)}
claims = closure_claims(studies, name=p.figure_of_merit, instant=p.instant,
                        confidence=p.confidence, peak_time=p.peak_time,
                        time_band=p.time_band, margin=p.margin,
                        design_margin=p.design_margin)
claims.to_csv(sm.output.claims, index=False, float_format="%.4g")
robust = robust_claims(claims, p.confidence, p.design_margin)
robust.to_csv(sm.output.robust, index=False, float_format="%.4g")
best = closure_optimum(studies, name=p.figure_of_merit, instant=p.instant,
                       confidence=p.confidence, margin=p.margin,
                       design_margin=p.design_margin, cost=dict(p.cost),
                       design_probability=p.design_probability)
s = p.surface
best["surface"] = closure_surfaces(
    studies, name=p.figure_of_merit, instant=p.instant, design_margin=p.design_margin,
    level=p.design_probability, cost=dict(p.cost), confidence=p.confidence,
    method=s["method"], points=s["points"], n_draws=s["draws"], seed=s["seed"])
with open(sm.output.optimum, "w") as f:
    json.dump(best, f, indent=2)
write_study(closure_study(studies, dict(p.variants)), sm.output.study)
# the reference closure's Fig 8/9 with the range of the means over every closure
reference = studies[p.closures[0]]
envelope = closure_envelope(studies, p.figure_of_merit, p.instant)
reference_best = optimum(reference, p.figure_of_merit, p.instant, p.confidence, p.margin,
                         design_margin=p.design_margin, cost=dict(p.cost),
                         design_probability=p.design_probability)
fig8(reference, reference_best, sm.output.vs_height, p.figure_of_merit, p.instant, envelope)
fig9(reference, reference_best, sm.output.vs_length, p.figure_of_merit, p.instant, envelope)
logging.info("%s", robust[["claim", "case", "robust"]].to_string(index=False))
logging.info("%s", best["statement"])
