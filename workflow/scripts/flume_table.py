"""Snakemake script: the flume runs' scores -> results/validation/flume.csv."""

import json
import logging
from pathlib import Path

import pandas as pd

from dam_scour.output import git_commit
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
table = pd.DataFrame([json.loads(Path(path).read_text()) for path in sm.input])
table["code"] = git_commit()  # the record's provenance (docs/validation/README.md)
table.to_csv(sm.output[0], index=False, float_format="%.4g")
logging.info("%s", table.to_string(index=False))
