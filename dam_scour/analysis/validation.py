"""docs/validation.md: the validation records of runs too long for the test suite (the
resolution ladder, the paper resolution, the time-step and smoothing-length knobs, the
flume runs), rendered
from the CSV files of docs/validation/ with the verdicts this package computes from
them, and the onset of motion against the packaged incipient-motion observations
(analysis/onset.py). The page is
never edited by hand: `snakemake --cores 2 docs/validation.md` writes it, and a test
checks that it matches its records.
"""

import math
from pathlib import Path

import pandas as pd

from dam_scour.analysis.flume import admission_lines, flume_section
from dam_scour.analysis.onset import materials_of_scenes, onset_section
from dam_scour.analysis.verdicts import ladder_steps
from dam_scour.case import Case, case_label

MM = 1000.0
RECORDS = ("ladder_levels.csv", "paper_run.csv", "knobs_cfl.csv", "knobs_coefh.csv",
           "flume_runs.csv", "flume_admission.csv")


def _mm(v, digits=1):
    return "-" if pd.isna(v) else f"{v * MM:.{digits}f}"


def _codes(frame):
    return ", ".join(f"`{c}`" for c in dict.fromkeys(frame.code))


def ladder_section(levels, formal_order=2.0, confidence=0.95):
    lines = ["## The resolution ladder", "",
             "Maximum scour depth S of one case at each particle spacing: ensemble mean +- "
             "half its 95 % t-interval (the realizations' standard deviation), the eroded "
             "area at 1.8 s and the median wall time of one run (one thread). The verdict "
             "tests every step between levels against its spread (`uncertainty.md`). "
             f"Code {_codes(levels)}.", ""]
    for case, group in levels.groupby("case", sort=False):
        group = group.sort_values("dp", ascending=False)
        c = Case.from_name(case)
        lines += [f"**{case_label(c.apron_length, c.barrier_height)}**", "",
                  "| dp (mm) | K | S (mm) | eroded area (cm2) | run (s) |",
                  "|---|---|---|---|---|"]
        for r in group.itertuples():
            lines.append(f"| {r.dp * MM:.3g} | {r.realizations} | {_mm(r.max_scour_depth)} "
                         f"+- {_mm(r.sampling_uncertainty)} ({_mm(r.max_scour_depth_std)}) "
                         f"| {r.eroded_area * 1e4:.0f} | {r.wall_time_s_median:.0f} |")
        if len(group) >= 3:
            v = ladder_steps(group.dp.values, group.max_scour_depth.values,
                             group.max_scour_depth_std.values, group.realizations.values,
                             formal_order, confidence)
            verdict = v["verdict"]
            if verdict == "converged within spread":
                verdict += (f" from dp = {v['converged_from_dp'] * MM:.3g} mm, error at the "
                            f"finest level at most {_mm(v['uncertainty_bound'])} mm")
            lines += ["", f"Finest step {_mm(v['finest_step'])} mm "
                          f"({_mm(v['finest_step_low'])} to {_mm(v['finest_step_high'])}); "
                          f"verdict: **{verdict}**."]
        lines.append("")
    return lines


def paper_section(paper):
    best = paper.loc[paper.max_scour_depth.idxmin()]
    Hs = sorted(paper.barrier_height.unique())
    lines = ["## The paper resolution", "",
             f"`max_scour_depth` in mm at dp = {paper.dp.iloc[0] * MM:g} mm, "
             f"{int(paper.realizations.iloc[0])} realization a case, so no spread is "
             f"measured and no ranking is resolved; code {_codes(paper)}. Least: "
             f"{case_label(best.apron_length, best.barrier_height)}.", "",
             "| L (m) \\ H (mm) | " + " | ".join(f"{h * MM:g}" for h in Hs) + " |",
             "|---|" + "---|" * len(Hs)]
    for L, group in paper.groupby("apron_length"):
        by_h = dict(zip(group.barrier_height, group.max_scour_depth, strict=True))
        lines.append(f"| {L:g} | " + " | ".join(_mm(by_h.get(h, math.nan)) for h in Hs)
                     + " |")
    return lines + [""]


KNOB_TITLES = {"cfl": ("The time-step knob", "CFL"),
               "coefh": ("The smoothing-length knob", "coefh")}


def knob_section(knobs):
    """One knob's record (knobs_<knob>.csv) as a section of the page."""
    title, label = KNOB_TITLES[knobs.knob.iloc[0]]
    lines = [f"## {title}", "",
             f"Case {knobs.case.iloc[0]} at dp = {knobs.dp.iloc[0] * MM:g} mm, K = "
             f"{int(knobs.realizations.iloc[0])} a setting, model "
             f"`{knobs.model.iloc[0]}`, code {_codes(knobs)}: mean S, its difference from "
             "the most conservative setting with the Welch 95 % interval, and the speed "
             "against it.", "",
             f"| {label} | S (mm) | difference (mm) | speed |", "|---|---|---|---|"]
    for r in knobs.itertuples():
        diff = ("reference" if pd.isna(r.ci_low) else
                f"{_mm(r.difference)} ({_mm(r.ci_low)} to {_mm(r.ci_high)})")
        lines.append(f"| {r.value:g} | {_mm(r.max_scour_depth)} | {diff} "
                     f"| {r.speed_ratio:g} x |")
    return lines + [""]


def knob_record(summary, knob, case, dp, realizations, code, model) -> pd.DataFrame:
    """The validation record of one knob (docs/validation/knobs_<knob>.csv) from the
    knob study's results/knobs_summary.csv: each value's mean S, its difference from
    the reference with the interval, and its speed against it (three digits)."""
    rows = summary[summary.knob == knob].sort_values("value")
    return pd.DataFrame({
        "knob": knob, "value": rows.value, "case": case, "dp": dp,
        "realizations": realizations, "max_scour_depth": rows.max_scour_depth_mean.round(4),
        "difference": rows.difference_from_reference.round(4),
        "ci_low": rows.difference_ci_low.where(rows.verdict != "reference").round(4),
        "ci_high": rows.difference_ci_high.where(rows.verdict != "reference").round(4),
        "speed_ratio": rows.speedup_over_reference.map(lambda v: float(f"{v:.3g}")),
        "code": code, "model": model})


def validation_page(folder) -> str:
    folder = Path(folder)
    lines = ["# Validation records", "",
             "Generated from `docs/validation/*.csv` by `snakemake --cores 2 "
             "docs/validation.md`; do not edit. The records and how each was made: "
             "`docs/validation/README.md`. The tests' own validation (water, the "
             "rheology, the sediment) runs with `pytest`.", ""]
    lines += ladder_section(pd.read_csv(folder / "ladder_levels.csv"))
    lines += paper_section(pd.read_csv(folder / "paper_run.csv"))
    lines += knob_section(pd.read_csv(folder / "knobs_cfl.csv"))
    lines += knob_section(pd.read_csv(folder / "knobs_coefh.csv"))
    lines += onset_section(materials_of_scenes())
    lines += flume_section(pd.read_csv(folder / "flume_runs.csv"))
    lines += admission_lines(pd.read_csv(folder / "flume_admission.csv"))
    return "\n".join(lines).rstrip() + "\n"
