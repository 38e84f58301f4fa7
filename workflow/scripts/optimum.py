"""Snakemake script: results/study.nc -> results/optimum.json."""

import json
import logging

from dam_scour.analysis.database import open_study, optimum
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
with open_study(sm.input.study) as ds:
    best = optimum(ds, sm.params.figure_of_merit, sm.params.instant, sm.params.confidence,
                   sm.params.margin, design_margin=sm.params.design_margin,
                   cost=dict(sm.params.cost))
with open(sm.output[0], "w") as f:
    json.dump(best, f, indent=2)
logging.info("%s", best["statement"])
