"""Snakemake script: resolution ladder + knobs -> tables, convergence.nc and a figure."""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from solver.convergence import gci_table, ladder_table  # noqa: E402

sm = snakemake  # noqa: F821
sys.stderr = log = open(sm.log[0], "w")  # noqa: SIM115  (open for a traceback at exit)
runs = [(c, d / 1e6, p) for (c, d), p in zip(sm.params.ladder, sm.input.ladder,
                                                strict=True)]
table = ladder_table(runs, sm.params.profile_time, sm.params.scour_reach)
table.to_csv(sm.output.ladder, index=False)
gci = gci_table(table, sm.params.formal_order)
gci.to_csv(sm.output.gci, index=False)
ds = xr.Dataset.from_dataframe(table.set_index(["case", "dp"]))
units = {"particles": "1", "steps": "1", "wall_time_s": "s", "peak_rss_mb": "MB",
         "max_scour_depth": "m", "max_scour_time": "s", "max_scour_x": "m",
         "eroded_area": "m2", "bed_l2_from_finest": "m", "bed_l2_scour_zone": "m",
         "dp": "m"}
for name, u in units.items():
    if name in ds.variables:
        ds[name].attrs["units"] = u
ds.attrs.update(Conventions="CF-1.8", title="resolution ladder of the study case",
                gci=gci.to_json(orient="records"))
ds.to_netcdf(sm.output.netcdf)
rows = []
for (case, _, _, _), path in zip(sm.params.knobs, sm.input.knobs, strict=True):
    with open(path) as f:
        rows.append({"case": case, **json.load(f)})
pd.DataFrame(rows).to_csv(sm.output.knobs, index=False)
fig, ax = plt.subplots(figsize=(6, 4))
for case, group in table.groupby("case"):
    finest = group.loc[group.dp.idxmin()]
    coarse = group[group.dp > finest.dp]
    err = np.abs(coarse.max_scour_depth - finest.max_scour_depth) * 1000
    ax.loglog(coarse.wall_time_s / 3600, np.maximum(err, 1e-3), "o-", label=case)
    for _, r in coarse.iterrows():
        ax.annotate(f"dp={r.dp * 1000:g} mm", (r.wall_time_s / 3600,
                    max(abs(r.max_scour_depth - finest.max_scour_depth) * 1000, 1e-3)),
                    fontsize=7)
ax.set_xlabel("wall time of one case [h] (this machine)")
ax.set_ylabel("|max scour - finest| [mm]")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sm.output.figure, dpi=150)
