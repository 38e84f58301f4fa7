"""Snakemake script: results/study.nc -> results/optimum.json."""

import json
import sys

from solver.database import open_study, optimum

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
with open_study(sm.input.study) as ds:
    best = optimum(ds, sm.params.figure_of_merit, sm.params.instant, sm.params.confidence,
                   sm.params.margin)
with open(sm.output[0], "w") as f:
    json.dump(best, f, indent=2)
print(best["statement"], file=log)
