# snakemake --cores 2 refine: cases between the grid points around the best cases, run
# with the same K, gathered with the grid's into results/refine/study.nc (ordinary rows
# of the database) and a new optimum.


checkpoint refine_grid:
    """The added cases (dam_scour/analysis/refinement.py), from the base study's ensemble means."""
    input:
        study="results/study.nc",
    output:
        "results/refine/cases.tsv",
    params:
        grid=[(r.apron_length_mm, r.barrier_height_mm) for r in CASES.values()],
        dp=config["dp"],
        max_height_mm=config["refine"]["max_height_mm"],
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/refine_grid.log",
    benchmark:
        "results/benchmarks/refine_grid.tsv"
    script:
        "../scripts/refine_grid.py"


rule refine_gather:
    """The grid's runs and the added cases' -> results/refine/study.nc."""
    input:
        runs=lambda w: [f"results/runs/{c}/r{r}/run.nc" for c, r in refined_run_list(w)],
    output:
        study="results/refine/study.nc",
        catalogue="results/refine/catalogue.csv",
    params:
        runs=lambda w: gathered_runs(refined_run_list(w)),
        scene=config["scene"],
        dp=config["dp"],
        t_end=config["t_end"],
        window=config["analysis_window"],
        instants=config["instants"],
        confidence=config["confidence"],
        config=config,
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/refine_gather.log",
    benchmark:
        "results/benchmarks/refine_gather.tsv"
    script:
        "../scripts/gather.py"


rule refine_optimum:
    """The optimum over the grid and the added cases."""
    input:
        study="results/refine/study.nc",
    output:
        "results/refine/optimum.json",
    params:
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        margin=config["equivalence_margin"],
        design_margin=config["design_margin"],
        cost=config["cost"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/refine_optimum.log",
    benchmark:
        "results/benchmarks/refine_optimum.tsv"
    script:
        "../scripts/optimum.py"


rule refine:
    """Target: snakemake --cores 2 refine"""
    input:
        "results/refine/study.nc",
        "results/refine/optimum.json",
