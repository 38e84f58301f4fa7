"""Snakemake script: the study figures (docs/study.md Fig 5/6, 7, 8, 9 styles, S(t), the map
of the figure of merit and the close-up of the scour hole), PNG and PDF."""

import json
from pathlib import Path

from dam_scour.analysis.database import open_study
from dam_scour.analysis.plots import (
    fig5_6,
    fig7,
    fig8,
    fig9,
    scour_history,
    scour_hole_closeup,
    scour_map,
)
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
best = json.loads(Path(sm.input.optimum).read_text())
with open_study(sm.input.surface) as surface:
    surface = surface.load()
fom = (sm.params.figure_of_merit, sm.params.instant)
with open_study(sm.input.study) as ds:
    ds = ds.load()
pattern = str(Path(sm.output.snapshots[0]).parent / "fig5_6_snapshots_L{L}.png")
fig5_6(ds, sm.params.snapshot_times, pattern)
fig7(ds, sm.params.profile_time, sm.output.profiles)
fig8(ds, best, sm.output.vs_height, *fom, surface=surface)
fig9(ds, best, sm.output.vs_length, *fom, surface=surface)
scour_history(ds, sm.output.history)
scour_map(ds, best, sm.output.map, *fom, surface=surface)
scour_hole_closeup(ds, sm.params.profile_time, sm.output.closeup)
