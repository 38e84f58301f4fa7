"""Snakemake script: one measured flume run (under a closure variant's settings, if
given) -> its score (.json) and its series (dam_scour/analysis/flume.py)."""

import json
import logging
import os

sm = snakemake  # noqa: F821
os.environ.setdefault("NUMBA_CACHE_DIR", sm.params.numba_cache)  # before numba loads

from dam_scour.analysis.flume import run_flume  # noqa: E402
from dam_scour.run import configure_job  # noqa: E402

configure_job(sm.log[0], sm.threads)
score, series = run_flume(int(sm.wildcards.run), dp=sm.params.dp,
                          overrides=getattr(sm.params, "overrides", []))
logging.info("%s", score)
# written last: a failed run leaves no score (and Snakemake removes what a failed job
# wrote)
series.to_csv(sm.output.series, index=False, float_format="%.6g")
with open(sm.output.score, "w") as out:
    json.dump(score, out, indent=1)
