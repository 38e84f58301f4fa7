"""Snakemake script: all runs -> results/study.nc and results/catalogue.csv."""

import sys

from solver.output import write_atomic
from solver.study import catalogue, gather

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
cases = [(L, H, path) for (L, H), path in zip(sm.params.cases, sm.input.runs, strict=True)]
ds = gather(cases, sm.params.window, dict(sm.params.config))
write_atomic(ds, sm.output.study)
catalogue(cases).to_csv(sm.output.catalogue, index=False)
print(f"gathered {len(cases)} runs", file=log)
