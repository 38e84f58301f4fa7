"""Snakemake script: one round of the resolve loop -> results/resolve/round<n>.json
(analysis/resolve.py)."""

import json
import logging

from dam_scour.analysis.database import figure_of_merit, optimum
from dam_scour.analysis.ensemble import case_samples
from dam_scour.analysis.resolve import plan_round
from dam_scour.analysis.study import catalogue, gather
from dam_scour.case import Case
from dam_scour.run import configure_job
from dam_scour.scene import load_scene

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
p = sm.params
runs = [(r, path, load_scene(p.scene, overrides, dp=p.dp, t_end=p.t_end).sha256)
        for (r, overrides), path in zip(p.runs, sm.input.runs, strict=True)]
ds = gather(runs, p.window, None, p.instants, p.confidence, reject=True)
samples = case_samples(figure_of_merit(ds, p.figure_of_merit, p.instant))
runs_table = catalogue(runs)
per_case = runs_table.groupby(["apron_length", "barrier_height"]).size()
realizations = {(float(L), float(H)): int(k) for (L, H), k in per_case.items()}
# core-hours: each run's wall time on its threads; the study's own runs are paid for
core_h = runs_table.wall_time_s * p.threads_per_case / 3600.0
added = float(core_h[runs_table.realization >= p.study_realizations].sum())
settings = {**dict(p.settings), "design_margin": p.design_margin,
            "confidence": p.confidence}
cases, next_k, done, planned = plan_round(samples, realizations, added, float(core_h.mean()),
                                 settings)
best = optimum(ds, p.figure_of_merit, p.instant, p.confidence, p.margin,
               design_margin=p.design_margin, cost=dict(p.cost))
plan = {
    "round": int(sm.wildcards.n), "runs": len(runs_table),
    "spent_core_h": float(core_h.sum()), "added_core_h": added,
    "budget_core_h": float(p.settings["budget_core_h"]),
    "core_h_per_run": float(core_h.mean()), "planned_core_h": planned,
    "max_realizations": int(p.settings["max_realizations"]),
    "design_margin": p.design_margin, "confidence": p.confidence,
    "figure_of_merit": p.figure_of_merit,
    "cases": list(cases.values()),
    "recommended": best.get("recommended"), "statement": best["statement"],
    "next": {"realizations": {Case(*k).name: next_k.get(k, realizations[k])
                              for k in realizations},
             "grow": [Case(*k).name for k in next_k]},
    "done": done,
}
with open(sm.output[0], "w") as f:
    json.dump(plan, f, indent=2)
logging.info("round %s: %d runs, %s", plan["round"], plan["runs"],
             "done" if done else f"next grows {plan['next']['grow']}")
