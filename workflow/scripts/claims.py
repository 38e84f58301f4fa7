"""Snakemake script: results/study.nc -> results/claims.csv."""

import sys

from solver.claims import claims_table
from solver.database import open_study

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
p = sm.params
with open_study(sm.input.study) as ds:
    table = claims_table(ds, p.figure_of_merit, p.instant, p.confidence, p.peak_time,
                         p.time_band, p.margin)
table.to_csv(sm.output[0], index=False, float_format="%.4g")
print(table.to_string(index=False), file=log)
