"""Snakemake script: one study case -> results/runs/<case>/run.nc."""

import sys
from pathlib import Path

import numba

from solver.cli import execute_run

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")  # noqa: SIM115  (kept open for a traceback at exit)
numba.set_num_threads(sm.threads)  # Snakemake sets no NUMBA_NUM_THREADS
p = sm.params
execute_run(p.scene, Path(sm.output.run).parent, p.overrides, dp=p.dp, t_end=p.t_end,
            progress=True)
