import os

import pandas as pd
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from solver.scene import MATERIALS_FILE, resolve_path

validate(config, "../schemas/config.schema.yaml")

GRID = pd.read_csv(config["grid"], sep="\t", dtype=int)
validate(GRID, "../schemas/grid.schema.yaml")
if GRID.duplicated().any():
    raise ValueError(f"{config['grid']}: duplicated cases")

# case names keep millimetres as integers: no float noise in file names
CASES = {f"L{r.apron_length_mm}_H{r.barrier_height_mm}": r for r in GRID.itertuples()}


# the files every run reads, as the solver finds them: editing either reruns the cases
SCENE_INPUTS = {"scene": os.path.relpath(resolve_path(config["scene"])),
                "materials": os.path.relpath(MATERIALS_FILE)}

wildcard_constraints:
    case=r"L\d+_H\d+",
    dp_um=r"\d+",
    cfl=r"\d+",
    cs=r"\d+",


def case_overrides(wildcards):
    """--set arguments of one case (lengths in metres)."""
    row = CASES[wildcards.case]
    return grid_sets(row.apron_length_mm, row.barrier_height_mm)


def case_threads(wildcards):
    """Threads of one case: threads_per_case, except in the last round of a local run
    that the cases do not fill (15 cases two at a time on 2 cores leave one case alone
    on one core, the other idle for a whole case): with fill_last_round, the last
    cases of the grid share all the cores. Snakemake starts a job only when its threads
    are free, so such a case runs alone (first or last), whatever the order it picks."""
    t = config["threads_per_case"]
    if not (config["fill_last_round"] and workflow.local_exec):
        return t
    try:
        cores = workflow.cores
    except WorkflowError:  # no --cores given (e.g. a dry run)
        return t
    slots = max(1, cores // t)
    left = len(CASES) % slots
    if left and list(CASES).index(wildcards.case) >= len(CASES) - left:
        return max(t, cores // left)
    return t


def run_files():
    return expand("results/runs/{case}/run.nc", case=CASES)


def figure_files():
    lengths = sorted({r.apron_length_mm for r in CASES.values()})
    return expand("results/figures/fig5_6_snapshots_L{L}.png", L=lengths) + [
        "results/figures/fig7_bed_profiles.png",
        "results/figures/fig8_scour_vs_barrier_height.png",
        "results/figures/fig9_scour_vs_apron_length.png",
    ]


def case_name(L_mm, H_mm):
    return f"L{L_mm}_H{H_mm}"


def grid_sets(L_mm, H_mm):
    return [f"apron.length={L_mm / 1000}", f"barrier.height={H_mm / 1000}",
            f"time.output_interval={config['output_interval']}"] + list(
                config.get("extra_set", []))


def ladder_runs():
    """(case, dp_um) of the resolution ladder; a level whose barrier would be under two
    particles is skipped (the solver rejects it)."""
    conv = config["convergence"]
    out = []
    for L_mm, H_mm in conv["cases"]:
        for dp_um in conv["dp_um"]:
            if H_mm == 0 or H_mm * 1000 >= 2 * dp_um:
                out.append((case_name(L_mm, H_mm), dp_um))
    return out


def knob_runs():
    k = config["convergence"]["knobs"]
    case = case_name(*k["case"])
    runs = [(case, k["dp_um"], int(round(c * 100)), 20) for c in k["cfl"]]
    runs += [(case, k["dp_um"], 20, int(s)) for s in k["coefsound"] if int(s) != 20]
    return runs


def case_sets(wildcards):
    """--set arguments of a case named L<mm>_H<mm> (ladder and knob runs)."""
    L_mm, H_mm = (int(v) for v in wildcards.case[1:].split("_H"))
    return grid_sets(L_mm, H_mm)
