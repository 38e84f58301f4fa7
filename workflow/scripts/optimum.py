"""Snakemake script: results/study.nc -> results/optimum.json (the grid's optimum and, under
`surface`, the response surface's) and results/surface.nc (the surface on its fine grid)."""

import json
import logging

from dam_scour.analysis.database import open_study, optimum
from dam_scour.analysis.study import write_study
from dam_scour.analysis.surface import study_surface, surface_statement
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
with open_study(sm.input.study) as ds:
    ds = ds.load()
best = optimum(ds, p.figure_of_merit, p.instant, p.confidence, p.margin,
               design_margin=p.design_margin, cost=dict(p.cost),
               design_probability=p.design_probability)
s = p.surface
best["surface"], fields = study_surface(
    ds, p.figure_of_merit, p.instant, p.design_margin, p.design_probability, dict(p.cost),
    p.confidence, s["method"], s["points"], s["draws"], s["seed"])
if "case_checks" in best["surface"]:  # a surface was fitted (two cases or more)
    best["surface"]["statement"] = surface_statement(best["surface"])
write_study(fields, sm.output.surface)
with open(sm.output.optimum, "w") as f:
    json.dump(best, f, indent=2)
logging.info("%s", best["statement"])
logging.info("%s", best["surface"]["statement"])
