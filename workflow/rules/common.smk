# Parsing the workflow imports only Snakemake, pandas and the standard library: the
# solver is installed into the jobs' environment, not needed here (a dry run, a lint or
# a cluster head node works without it).
import importlib
import importlib.metadata
import importlib.util
import json
import os
import re
import sys
import zlib
from pathlib import Path

import pandas as pd
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

validate(config, "../schemas/config.schema.yaml")


def check_times(cfg):
    """The config's times against each other (the schema checks each alone)."""
    t_end = cfg["t_end"]
    t0, t1 = cfg["analysis_window"]
    if not t0 < t1 <= t_end:
        raise WorkflowError(f"analysis_window: [{t0}, {t1}] must be increasing and end by "
                            f"t_end = {t_end} s")
    if cfg["output_interval"] > t_end:
        raise WorkflowError(f"output_interval: {cfg['output_interval']} s is longer than "
                            f"t_end = {t_end} s")
    for key in ("profile_time", "snapshot_times", "instants", "figure_of_merit_instant"):
        values = cfg[key] if isinstance(cfg[key], list) else [cfg[key]]
        late = [v for v in values if v is not None and v > t_end]
        if late:
            raise WorkflowError(f"{key}: {late} s lies after t_end = {t_end} s")


check_times(config)


def load_source_module(name):
    """dam_scour/<name>.py (case.py, the one definition of a study case; cost.py, a run's
    cost): from the workflow's own source tree (also when the workflow is a module from
    elsewhere), else from the installed package (a project folder holding a copy of the
    workflow only). They import only the standard library, so parsing needs no compiled
    solver."""
    relative = f"../../dam_scour/{name}.py"
    path = (Path(str(workflow.current_basedir)) / relative).resolve()
    if not path.is_file():  # a remote workflow: the source cache fetches it
        try:
            path = Path(workflow.source_path(relative))
        except (OSError, WorkflowError):
            path = None
    if path is None or not path.is_file():
        try:
            return importlib.import_module(f"dam_scour.{name}")
        except ImportError:
            raise WorkflowError(f"dam_scour/{name}.py is neither beside the workflow nor "
                                "installed: run the workflow from its repository, or "
                                "install dam-scour") from None
    spec = importlib.util.spec_from_file_location(f"dam_scour_{name}", path)
    loaded = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = loaded  # dataclasses look their module up by name
    spec.loader.exec_module(loaded)
    return loaded


CASE = load_source_module("case")
COST = load_source_module("cost")
# the rules' conda environment installs the solver from the source tree case.py came
# from (workflow/envs/sph.post-deploy.sh); the version is the fallback without one
_SOURCE = Path(CASE.__file__).resolve().parent.parent
if (_SOURCE / "pyproject.toml").is_file() and (_SOURCE / "workflow").is_dir():
    os.environ.setdefault("DAM_SCOUR_SOURCE", str(_SOURCE))
try:
    os.environ.setdefault("DAM_SCOUR_VERSION", importlib.metadata.version("dam-scour"))
except importlib.metadata.PackageNotFoundError:
    pass
# the validation records that docs/validation.md is rendered from (rule validation_page)
VALIDATION_RECORDS = [
    "ladder_levels.csv", "paper_run.csv", "knobs_cfl.csv", "knobs_coefh.csv", "flume_runs.csv",
    "flume_admission.csv"]
case_name = CASE.case_name
case_lengths_mm = CASE.case_lengths_mm


def read_grid(path):
    """The study grid: one row per case, integer millimetres; a bad row is named."""
    try:
        grid = pd.read_csv(path, sep="\t", dtype=str, encoding="utf-8")
    except (OSError, ValueError, pd.errors.ParserError) as exc:  # UnicodeDecodeError too
        reason = str(exc).splitlines()[0][:100] if str(exc) else exc.__class__.__name__
        raise WorkflowError(f"grid {path}: cannot be read as tab-separated text "
                            f"({reason})") from None
    want = ["apron_length_mm", "barrier_height_mm"]
    if list(grid.columns) != want:
        raise WorkflowError(f"grid {path}: the columns must be {want} (tab-separated), got "
                            f"{list(grid.columns)}")
    if grid.empty:
        raise WorkflowError(f"grid {path}: no cases")
    for k, row in grid.iterrows():
        for col in want:
            text = row[col]
            if not isinstance(text, str) or not text.strip().isdigit():
                raise WorkflowError(f"grid {path}, row {k + 2}: {col} = {text!r} is not a "
                                    "whole number of millimetres")
            if len(text.strip()) > MAX_GRID_DIGITS:
                raise WorkflowError(f"grid {path}, row {k + 2}: {col} = {text.strip()[:20]}"
                                    f"... is longer than {MAX_GRID_DIGITS} digits (a length "
                                    "in millimetres)")
    return grid.astype(int)


# a grid length has at most this many digits (999 999 mm, a kilometre): the schema then
# bounds it to what a tank can hold
MAX_GRID_DIGITS = 6


GRID = read_grid(config["grid"])
validate(GRID, "../schemas/grid.schema.yaml")
if GRID.duplicated().any():
    raise WorkflowError(f"grid {config['grid']}: duplicated cases")

CASES = {case_name(r.apron_length_mm, r.barrier_height_mm): r for r in GRID.itertuples()}
# every case runs as K realizations (seeded initial perturbations); the run list
REALIZATIONS = list(range(config["realizations"]))
RUNS = [(case, r) for case in CASES for r in REALIZATIONS]
if len(RUNS) > config["max_runs"] and not config["allow_large"]:
    raise WorkflowError(f"realizations: {len(CASES)} cases x {len(REALIZATIONS)} "
                        f"realizations are {len(RUNS)} runs, more than max_runs = "
                        f"{config['max_runs']}: pass --config allow_large=True to run them")
# the study's cost before it starts, on every invocation (a dry run included: the
# workflow cannot tell one while it parses), dam_scour/cost.py. Printed, not logged:
# Snakemake's logger, used while the workflow parses, would send its later error
# messages to stdout. The local cores (workflow.cores raises where none are given)
print(COST.study_cost_text(len(RUNS), config["dp"], config["t_end"], workflow._cores),
      file=sys.stderr)


def check_shell_safe(settings):
    """Values given on the command line (--config) reach a cluster job inside its job
    script, which the scheduler runs with a shell, quoted by Python's repr: a value with
    a single quote is put in double quotes, where $ and backticks run commands. Such
    values belong in a config file (--configfile), which travels as a file name."""
    for item in settings or ():
        if re.search(r"[`$'\\\n]", str(item)):
            key = str(item).split("=", 1)[0]
            raise WorkflowError(f"--config {key}: a value with a single quote, $, a "
                                "backtick or a backslash is refused on the command line; "
                                "put it in a file and pass --configfile FILE")


check_shell_safe(workflow.config_settings.config_args)




def scene_inputs():
    """The study's own scene and material files where it has them (params/ of the
    working directory, as the solver looks them up): editing either reruns the cases.
    The packaged defaults belong to the installed version, which the runs record."""
    scene = config["scene"]
    path = Path(scene) if scene.endswith((".yaml", ".yml")) else Path(
        "params", "scenes", f"{scene}.yaml")
    files = {"scene": str(path)} if path.is_file() else {}
    if Path("params/materials.yaml").is_file():
        files["materials"] = "params/materials.yaml"
    return files


SCENE_INPUTS = scene_inputs()

wildcard_constraints:
    case=r"L\d+(p\d+)?_H\d+(p\d+)?",
    realization=r"\d+",
    dp_um=r"\d+",
    cfl=r"\d+",
    cs=r"\d+",
    coefh=r"\d+",
    n=r"\d+",


def realization_seed(case, realization):
    """The seed of one realization of one case: distinct for every run of the study (so
    that realizations of different cases are independent samples), stable across
    sessions and machines."""
    return zlib.crc32(f"{case}/r{realization}".encode()) & 0x7FFFFFFF


def run_overrides(case, realization):
    """--set arguments of one run (lengths in metres, the realization's seed)."""
    return grid_sets(*case_lengths_mm(case)) + [
        f"realization.seed={realization_seed(case, realization)}"]


def case_overrides(wildcards):
    return run_overrides(wildcards.case, wildcards.realization)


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


def all_local_cores(wildcards):
    """Threads of a job that must run alone on this machine (check_runs: no run may start
    beside it, so that a refused case stops the study before any computation); one on a
    cluster, where it is a job of its own anyway."""
    if not workflow.local_exec:
        return 1
    try:
        return workflow.cores
    except WorkflowError:  # no --cores given (a dry run)
        return 1


def animation_file():
    """The animation of config `animation`: one realization of one case."""
    a = config["animation"]
    return f"results/animation/{case_name(*a['case'])}_r{a['realization']}.gif"


def run_files():
    return [f"results/runs/{case}/r{r}/run.nc" for case, r in RUNS]


def gathered_runs(runs=None):
    """What gather checks each run against: (realization, the run's --set arguments) of
    every run (default: the grid's), in run_files() order."""
    return [(r, run_overrides(case, r)) for case, r in runs or RUNS]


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
    return CASE.Case.from_mm(L_mm, H_mm).overrides() + [
        f"time.output_interval={config['output_interval']}"] + list(
            config.get("extra_set", []))


def ladder_runs():
    """(case, dp_um, realization) of the resolution ladder, K realizations per level; a
    level whose lattice cannot hold the barrier (under two particles, or off the lattice)
    is skipped: the solver refuses it rather than build another barrier."""
    conv = config["convergence"]
    out = []
    for L_mm, H_mm in conv["cases"]:
        for dp_um in conv["dp_um"]:
            barrier = CASE.Case.from_mm(0, H_mm)
            if barrier.fits_lattice(CASE.dp_of_um(dp_um)):
                out += [(case_name(L_mm, H_mm), dp_um, r)
                        for r in range(conv["realizations"])]
    return out


def knob_runs():
    """(case, dp_um, cfl x 100, coefsound, coefh x 100, realization) of the knob study:
    each knob's values with the other knobs at their base setting (the scene's), K
    realizations each. The smoothing-length knob is optional (base: coefh 1)."""
    k = config["convergence"]["knobs"]
    case = case_name(*k["case"])
    base = knob_base(k)
    cfl, cs, h = int(round(base["cfl"] * 100)), int(base["coefsound"]), int(round(base["coefh"] * 100))
    settings = [(int(round(c * 100)), cs, h) for c in k["cfl"]]
    settings += [(cfl, int(s), h) for s in k["coefsound"]]
    settings += [(cfl, cs, int(round(c * 100))) for c in k.get("coefh", [])]
    settings = list(dict.fromkeys(settings))  # the base setting once
    return [(case, k["dp_um"], c, s, hh, r) for c, s, hh in settings
            for r in range(config["convergence"]["realizations"])]


def knob_base(knobs):
    """The knob study's base setting, the smoothing length's included (coefh 1 unless set)."""
    return {"coefh": 1.0, **knobs["base"]}


def knob_sets(wildcards):
    """--set arguments of one knob run: its case, knobs and realization's seed."""
    name = (f"{wildcards.case}_dp{wildcards.dp_um}_cfl{wildcards.cfl}_cs{wildcards.cs}"
            f"_h{wildcards.coefh}")
    return case_sets(wildcards) + [
        f"physics.cfl={int(wildcards.cfl) / 100}", f"physics.coefsound={wildcards.cs}",
        f"physics.coefh={int(wildcards.coefh) / 100}",
        f"realization.seed={realization_seed(name, wildcards.realization)}"]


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


# -- the closure study (rules/closures.smk) --

def closure_names():
    """The closure variants to run: closures.selected (in its order), or every variant."""
    variants = config["closures"]["variants"]
    selected = config["closures"].get("selected") or list(variants)
    unknown = [n for n in selected if n not in variants]
    if unknown:
        raise WorkflowError(f"closures.selected: {unknown} are not closures.variants "
                            f"({list(variants)})")
    return selected


CLOSURES = closure_names()


def closure_dp():
    return config["closures"]["dp"] or config["dp"]


def closure_is_the_study(closure):
    return not closure_settings(closure) and closure_dp() == config["dp"]


def closure_run_files(wildcards):
    return [closure_run_file(wildcards.closure, case, r) for case, r in RUNS]


def one_at_a_time():
    """closures.one_at_a_time: constants moved alone for the ledger (closure_effects);
    their names may not repeat a closure's."""
    moved = config["closures"].get("one_at_a_time") or {}
    clash = sorted(set(moved) & set(config["closures"]["variants"]))
    if clash:
        raise WorkflowError(f"closures.one_at_a_time: {clash} are also closures.variants")
    return moved


ONE_AT_A_TIME = one_at_a_time()


def closure_settings(closure):
    """The --set list of a closure variant or of a one-at-a-time constant."""
    variants = config["closures"]["variants"]
    return list(variants[closure] if closure in variants else ONE_AT_A_TIME[closure])


def closure_run_sets(closure, case, realization):
    return run_overrides(case, realization) + closure_settings(closure)


def effect_cases():
    """The cases of closures.effect_cases, each a case of the grid."""
    cases = [case_name(L, H) for L, H in config["closures"].get(
        "effect_cases", [[500, 25], [500, 0]])]
    missing = [c for c in cases if c not in CASES]
    if missing:
        raise WorkflowError(f"closures.effect_cases: {missing} are not cases of the grid "
                            f"{config['grid']}")
    return cases


def effect_variants():
    """The reference closure, then closures.effect_variants (null: every closure variant
    and one-at-a-time constant)."""
    known = list(config["closures"]["variants"]) + list(ONE_AT_A_TIME)
    chosen = config["closures"].get("effect_variants") or known
    unknown = [v for v in chosen if v not in known]
    if unknown:
        raise WorkflowError(f"closures.effect_variants: {unknown} are neither "
                            "closures.variants nor closures.one_at_a_time")
    return list(dict.fromkeys([CLOSURES[0], *chosen]))


def effect_runs():
    """(closure, case, realization) of the effect cases' runs under every variant."""
    return [(v, case, r) for v in effect_variants() for case in effect_cases()
            for r in REALIZATIONS]


def closure_run_file(closure, case, r):
    if closure_is_the_study(closure):
        return f"results/runs/{case}/r{r}/run.nc"
    return f"results/closures/{closure}/runs/{case}/r{r}/run.nc"


def answer_closure_inputs():
    """The closure study's files the answer leads with, where answer_with_closures asks
    for them (the closure study then runs with the default target)."""
    if not config["answer_with_closures"]:
        return {}
    return {"robust": "results/robust_claims.csv",
            "closure_optimum": "results/closures/optimum.json"}


# -- realizations where they decide (rules/resolve.smk) --

def resolve_runs(n):
    """(case, realization) of round n: the study's runs, then each round's plan."""
    if n == 0:
        return RUNS
    with open(checkpoints.resolve_round.get(n=n - 1).output[0]) as f:
        plan = json.load(f)["next"]
    return [(case, r) for case, k in plan["realizations"].items() for r in range(k)]


def resolve_round_inputs(wildcards):
    n = int(wildcards.n)
    files = {"runs": [f"results/runs/{case}/r{r}/run.nc" for case, r in resolve_runs(n)]}
    if n > 0:
        files["previous"] = f"results/resolve/round{n - 1}.json"
    return files


def resolve_round_files(wildcards):
    """Every round's plan up to the one that ends the loop."""
    n = 0
    while True:
        with open(checkpoints.resolve_round.get(n=n).output[0]) as f:
            if json.load(f)["done"]:
                return [f"results/resolve/round{k}.json" for k in range(n + 1)]
        n += 1
