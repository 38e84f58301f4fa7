# snakemake --cores 2 refine: cases placed by the response surface where they decide (or,
# mode midpoints, between the grid points around the best cases), run with the same K,
# gathered with the grid's into results/refine/study.nc (ordinary rows of the database),
# a new optimum and a refitted surface.


checkpoint refine_grid:
    """The added cases (dam_scour/analysis/refinement.py), from the base study's surface
    or its ensemble means."""
    input:
        study="results/study.nc",
    output:
        cases="results/refine/cases.tsv",
        placement="results/refine/placement.json",
    params:
        grid=[(r.apron_length_mm, r.barrier_height_mm) for r in CASES.values()],
        dp=config["dp"],
        refine=config["refine"],
        surface=config["surface"],
        realizations=config["realizations"],
        design_margin=config["design_margin"],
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
        optimum="results/refine/optimum.json",
        surface="results/refine/surface.nc",
    params:
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        margin=config["equivalence_margin"],
        design_margin=config["design_margin"],
        design_probability=config["design_probability"],
        cost=config["cost"],
        surface=config["surface"],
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
        "results/refine/surface.nc",
