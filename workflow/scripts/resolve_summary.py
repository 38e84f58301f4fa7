"""Snakemake script: the rounds of the resolve loop -> results/resolve/decision.json and
rounds.csv."""

import json
import logging

import pandas as pd

from dam_scour.run import configure_job

sm = snakemake  # noqa: F821
configure_job(sm.log[0])
rounds = []
for path in sm.input:
    with open(path) as f:
        rounds.append(json.load(f))
table = pd.DataFrame([{"round": r["round"], **{k: v for k, v in c.items()
                                               if k not in ("ci", "equivalence_ci")},
                       "ci_low": c["ci"][0], "ci_high": c["ci"][1],
                       "equivalence_ci_low": c["equivalence_ci"][0],
                       "equivalence_ci_high": c["equivalence_ci"][1]}
                      for r in rounds for c in r["cases"]])
table.to_csv(sm.output.rounds, index=False, float_format="%.4g")
last = rounds[-1]
decision = {key: last[key] for key in ("spent_core_h", "added_core_h", "budget_core_h",
                                        "max_realizations", "design_margin", "confidence",
                                        "figure_of_merit", "cases", "recommended",
                                        "statement")}
decision["rounds"] = len(rounds)
decision["runs_per_round"] = [r["runs"] for r in rounds]
decision["verdicts"] = pd.Series([c["verdict"] for c in last["cases"]]).value_counts(
    ).to_dict()
with open(sm.output.decision, "w") as f:
    json.dump(decision, f, indent=2)
logging.info("%d rounds, %.3g core-h added: %s", len(rounds), last["added_core_h"],
             decision["verdicts"])
