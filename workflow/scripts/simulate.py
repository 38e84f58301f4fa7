"""Snakemake script: one study case -> results/runs/<case>/run.nc."""

import sys
from pathlib import Path

import numba

from solver.cli import execute_run

with open(snakemake.log[0], "w") as log:  # noqa: F821
    sys.stderr = log
    numba.set_num_threads(snakemake.threads)  # noqa: F821  (Snakemake sets no NUMBA env)
    p = snakemake.params  # noqa: F821
    execute_run(p.scene, Path(snakemake.output.run).parent, p.overrides,  # noqa: F821
                dp=p.dp, t_end=p.t_end, progress=True)
