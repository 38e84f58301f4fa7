"""Snakemake script: every closure variant's flume scores -> the admission table
(dam_scour.analysis.flume.admission_table)."""

import json
from pathlib import Path

import pandas as pd

from dam_scour.analysis.flume import admission_table
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
rows = []
for path in map(Path, sm.input):
    with open(path) as f:
        rows.append({"variant": path.parent.name, **json.load(f)})
table = admission_table(pd.DataFrame(rows), sm.params.variants)
table["run_ids"] = " ".join(str(r) for r in sm.params.runs)
table.to_csv(sm.output[0], index=False)
