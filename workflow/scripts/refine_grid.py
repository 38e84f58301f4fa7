"""Snakemake script: results/study.nc -> results/refine/cases.tsv (the added cases) and
results/refine/placement.json (where they were placed and why)."""

import json
import logging

import pandas as pd

from dam_scour.analysis.database import case_table, figure_of_merit, open_study
from dam_scour.analysis.ensemble import case_samples
from dam_scour.analysis.refinement import lattice_candidates, refinement_cases
from dam_scour.analysis.surface import fit_surface, place_cases
from dam_scour.case import MM_PER_M
from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
grid = {(float(L), float(H)) for L, H in p.grid}
placement = {"mode": p.refine["mode"]}
with open_study(sm.input.study) as ds:
    if p.refine["mode"] == "midpoints":
        added = refinement_cases(case_table(ds, p.figure_of_merit, p.instant), grid, p.dp,
                                 p.refine["max_height_mm"])
        placement["rule"] = "half way between the grid points around the two best cases"
    else:
        samples = case_samples(figure_of_merit(ds, p.figure_of_merit, p.instant))
        surface = fit_surface(samples, p.surface["method"], p.surface["seed"])
        candidates = lattice_candidates(sorted(grid), p.dp)
        picks = place_cases(surface, [(L / MM_PER_M, H / MM_PER_M) for L, H in candidates],
                            p.refine["cases"], p.realizations, p.design_margin,
                            seed=p.surface["seed"])
        added = sorted((round(r["apron_length"] * MM_PER_M), round(r["barrier_height"]
                                                                    * MM_PER_M))
                       for r in picks)
        placement.update(rule="the candidate with the largest min(p, 1 - p) times the "
                              "share of its posterior variance K realizations would "
                              "remove (p: its probability of lying within the design "
                              "margin of the best), each pick believed run before the "
                              "next", candidates=len(candidates), picks=picks)
placement["added_mm"] = [list(c) for c in added]
pd.DataFrame(added, columns=["apron_length_mm", "barrier_height_mm"]).to_csv(
    sm.output.cases, sep="\t", index=False)
with open(sm.output.placement, "w") as f:
    json.dump(placement, f, indent=2)
logging.info("%s", f"added {len(added)} cases: {added}")
