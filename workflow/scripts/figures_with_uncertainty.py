"""Snakemake script: Fig 8 / 9 with GCI error bars where the resolution ladder exists."""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from solver.database import open_study
from solver.plots import fig8, fig9

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
best = json.loads(Path(sm.input.optimum).read_text())
gci = pd.read_csv(sm.input.gci)
with open_study(sm.input.study) as ds:
    ds = ds.load()
unc = np.full(ds.max_scour_depth.shape, np.nan)
for _, row in gci.iterrows():
    L_mm, H_mm = (int(v) for v in row.case[1:].split("_H"))
    i = np.nonzero(np.isclose(ds.apron_length.values, L_mm / 1000))[0]
    j = np.nonzero(np.isclose(ds.barrier_height.values, H_mm / 1000))[0]
    if len(i) and len(j):
        # relative GCI of the ladder applied to the study's value of that case
        unc[i[0], j[0]] = row.gci * float(ds.max_scour_depth[i[0], j[0]])
ds["max_scour_depth_uncertainty"] = (("apron_length", "barrier_height"), unc,
                                     {"units": "m", "long_name": "GCI uncertainty"})
fig8(ds, best, sm.output.vs_height)
fig9(ds, best, sm.output.vs_length)
