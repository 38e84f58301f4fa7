import os
import zlib

import pandas as pd
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from solver.refinement import case_lengths_mm, case_name
from solver.scene import MATERIALS_FILE, resolve_path

validate(config, "../schemas/config.schema.yaml")

GRID = pd.read_csv(config["grid"], sep="\t", dtype=int)
validate(GRID, "../schemas/grid.schema.yaml")
if GRID.duplicated().any():
    raise ValueError(f"{config['grid']}: duplicated cases")

# case names keep millimetres as integers: no float noise in file names (refined cases
# between grid points may need a decimal: H37p5)
CASES = {case_name(r.apron_length_mm, r.barrier_height_mm): r for r in GRID.itertuples()}
# every case runs as K realizations (seeded initial perturbations); the run list
REALIZATIONS = list(range(config["realizations"]))
RUNS = [(case, r) for case in CASES for r in REALIZATIONS]


# the files every run reads, as the solver finds them: editing either reruns the cases
SCENE_INPUTS = {"scene": os.path.relpath(resolve_path(config["scene"])),
                "materials": os.path.relpath(MATERIALS_FILE)}

wildcard_constraints:
    case=r"L\d+(p\d+)?_H\d+(p\d+)?",
    realization=r"\d+",
    dp_um=r"\d+",
    cfl=r"\d+",
    cs=r"\d+",


def realization_seed(case, realization):
    """The seed of one realization of one case: distinct for every run of the study (so
    that realizations of different cases are independent samples), stable across
    sessions and machines."""
    return zlib.crc32(f"{case}/r{realization}".encode()) & 0x7FFFFFFF


def case_overrides(wildcards):
    """--set arguments of one run (lengths in metres, the realization's seed)."""
    return grid_sets(*case_lengths_mm(wildcards.case)) + [
        f"realization.seed={realization_seed(wildcards.case, wildcards.realization)}"]


def case_threads(wildcards):
    """Threads of one run: threads_per_case, except in the last round of a local run
    that the runs do not fill (15 cases x 3 realizations two at a time on 2 cores leave
    one run alone on one core, the other idle for a whole run): with fill_last_round,
    the last runs of the list share all the cores. Snakemake starts a job only when its
    threads are free, so such a run goes alone (first or last), whatever the order."""
    t = config["threads_per_case"]
    if not (config["fill_last_round"] and workflow.local_exec):
        return t
    try:
        cores = workflow.cores
    except WorkflowError:  # no --cores given (e.g. a dry run)
        return t
    slots = max(1, cores // t)
    left = len(RUNS) % slots
    run = (wildcards.case, int(wildcards.realization))
    if left and run in RUNS and RUNS.index(run) >= len(RUNS) - left:
        return max(t, cores // left)
    return t


def run_files():
    return [f"results/runs/{case}/r{r}/run.nc" for case, r in RUNS]


def gathered_runs(runs=None):
    """(apron length m, barrier height m, realization, seed) of every run (default: the
    grid's), in run_files() order."""
    out = []
    for case, r in runs or RUNS:
        L_mm, H_mm = case_lengths_mm(case)
        out.append((L_mm / 1000, H_mm / 1000, r, realization_seed(case, r)))
    return out


def apron_lengths_mm():
    return sorted({r.apron_length_mm for r in CASES.values()})


def figure_files():
    """The PNGs of the figures rule (each has a PDF beside it)."""
    return expand("results/figures/fig5_6_snapshots_L{L}.png", L=apron_lengths_mm()) + [
        "results/figures/fig7_bed_profiles.png",
        "results/figures/fig8_scour_vs_barrier_height.png",
        "results/figures/fig9_scour_vs_apron_length.png",
        "results/figures/fig10_scour_history.png",
        "results/figures/fig11_scour_map.png",
        "results/figures/fig12_scour_hole_closeup.png",
    ]


def grid_sets(L_mm, H_mm):
    return [f"apron.length={L_mm / 1000}", f"barrier.height={H_mm / 1000}",
            f"time.output_interval={config['output_interval']}"] + list(
                config.get("extra_set", []))


def ladder_runs():
    """(case, dp_um, realization) of the resolution ladder, K realizations per level; a
    level whose barrier would be under two particles is skipped (the solver rejects it)."""
    conv = config["convergence"]
    out = []
    for L_mm, H_mm in conv["cases"]:
        for dp_um in conv["dp_um"]:
            if H_mm == 0 or H_mm * 1000 >= 2 * dp_um:
                out += [(case_name(L_mm, H_mm), dp_um, r)
                        for r in range(conv["realizations"])]
    return out


def knob_runs():
    k = config["convergence"]["knobs"]
    case = case_name(*k["case"])
    runs = [(case, k["dp_um"], int(round(c * 100)), 20) for c in k["cfl"]]
    runs += [(case, k["dp_um"], 20, int(s)) for s in k["coefsound"] if int(s) != 20]
    return runs


def case_sets(wildcards):
    """--set arguments of a case named L<mm>_H<mm> (ladder and knob runs)."""
    return grid_sets(*case_lengths_mm(wildcards.case))


def ladder_sets(wildcards):
    """--set arguments of one ladder run: its case and its realization's seed."""
    seed = realization_seed(f"{wildcards.case}_dp{wildcards.dp_um}", wildcards.realization)
    return case_sets(wildcards) + [f"realization.seed={seed}"]


def refined_run_list(wildcards):
    """(case, realization) of the grid's runs and of the added cases'."""
    added = pd.read_csv(checkpoints.refine_grid.get().output[0], sep="\t")
    extra = [(case_name(r.apron_length_mm, r.barrier_height_mm), k)
             for r in added.itertuples() for k in REALIZATIONS]
    return RUNS + extra
