"""Snakemake script: the flume runs' series -> results/validation/flume.csv, scored by
dam_scour.analysis.flume.table_of_runs."""

import json
import logging
from pathlib import Path

import pandas as pd

from dam_scour.analysis.flume import table_of_runs
from dam_scour.output import git_commit
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
runs = [(json.loads(Path(score).read_text())["run"], pd.read_csv(series))
        for score, series in zip(sm.input.scores, sm.input.series, strict=True)]
table = table_of_runs(runs, sm.params.dp)
table["code"] = git_commit()[:7]  # the record's provenance (docs/validation/README.md)
table.to_csv(sm.output[0], index=False, float_format="%.4g")
logging.info("%s", table.to_string(index=False))
