"""Snakemake script: the ledger's template, effects and admission records ->
docs/closures.md."""

from pathlib import Path

import pandas as pd

from dam_scour.analysis.ledger import render_ledger
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
page = render_ledger(Path(sm.input.template).read_text(), pd.read_csv(sm.input.effects),
                     pd.read_csv(sm.input.admission))
Path(sm.output[0]).write_text(page)
