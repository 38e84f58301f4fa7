"""Snakemake script: all runs -> results/study.nc and results/catalogue.csv."""

import sys

from solver.output import write_atomic
from solver.study import catalogue, gather

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
runs = [(*run, path) for run, path in zip(sm.params.runs, sm.input.runs, strict=True)]
ds = gather(runs, sm.params.window, dict(sm.params.config), sm.params.instants,
            sm.params.confidence)
write_atomic(ds, sm.output.study)
catalogue(runs).to_csv(sm.output.catalogue, index=False)
print(f"gathered {len(runs)} runs", file=log)
