"""Snakemake script: the knob runs' summaries -> knobs.csv (one row per run) and
knobs_summary.csv (per setting, against the knob's most conservative setting)."""

import json

import pandas as pd

from dam_scour.analysis.convergence import knob_summary
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
rows = []
for (case, *_, realization), path in zip(sm.params.knobs, sm.input, strict=True):
    with open(path) as f:
        rows.append({"case": case, "realization": realization, **json.load(f)})
runs = pd.DataFrame(rows)
runs.to_csv(sm.output.runs, index=False)
summary = knob_summary(runs, sm.params.base, sm.params.confidence, sm.params.margin)
summary.to_csv(sm.output.summary, index=False)
