"""Snakemake script: one study run -> results/runs/<case>/r<k>/run.nc."""

import logging
import os
from pathlib import Path

sm = snakemake  # noqa: F821
os.environ.setdefault("NUMBA_CACHE_DIR", sm.params.numba_cache)  # before numba loads

from dam_scour.run import configure_job, execute  # noqa: E402

configure_job(sm.log[0], sm.threads)
p = sm.params
logging.info("kernel cache %s (numba_cache_dir: %s)", os.environ["NUMBA_CACHE_DIR"],
             p.numba_cache)
execute(p.scene, Path(sm.output.run).parent, p.overrides, dp=p.dp, t_end=p.t_end,
        snapshots=getattr(p, "snapshots", False),
        frame_interval=getattr(p, "frame_interval", None),
        allow_long=sm.config.get("allow_long_runs", False))
