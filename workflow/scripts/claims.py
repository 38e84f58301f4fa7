"""Snakemake script: results/study.nc -> results/claims.csv."""

import logging

from dam_scour.analysis.claims import claims_table
from dam_scour.analysis.database import open_study
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
with open_study(sm.input.study) as ds:
    table = claims_table(ds, p.figure_of_merit, p.instant, p.confidence, p.peak_time,
                         p.time_band, p.margin,
                         design_margin=p.design_margin)
table.to_csv(sm.output[0], index=False, float_format="%.4g")
logging.info("%s", table.to_string(index=False))
