# snakemake --cores 2 closures: the study grid under each closure variant of the sediment
# model (params/study.yaml closures.variants, docs/closures.md), K realizations each with
# the study's seeds; a variant with no settings at the study's dp is the study itself.

rule closure_run:
    """One run of the study grid under one closure variant."""
    input:
        **SCENE_INPUTS,
    output:
        run="results/closures/{closure}/runs/{case}/r{realization}/run.nc",
        resolved="results/closures/{closure}/runs/{case}/r{realization}/scene.resolved.yaml",
    params:
        scene=config["scene"],
        dp=closure_dp(),
        t_end=config["t_end"],
        overrides=lambda w: closure_run_sets(w.closure, w.case, w.realization),
        numba_cache=config["numba_cache_dir"],
    threads: case_threads
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=config["resources"]["runtime_min_per_case"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/closures/{closure}/{case}_r{realization}.log",
    benchmark:
        "results/benchmarks/closures/{closure}/{case}_r{realization}.tsv"
    script:
        "../scripts/simulate.py"


rule closure_gather:
    """The runs of one closure variant -> its study database."""
    input:
        runs=closure_run_files,
    output:
        study="results/closures/{closure}/study.nc",
        catalogue="results/closures/{closure}/catalogue.csv",
    params:
        runs=lambda w: [(r, closure_run_sets(w.closure, case, r)) for case, r in RUNS],
        scene=config["scene"],
        dp=closure_dp(),
        t_end=config["t_end"],
        window=config["analysis_window"],
        instants=config["instants"],
        confidence=config["confidence"],
        config=config,
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/closures/{closure}/gather.log",
    benchmark:
        "results/benchmarks/closures/{closure}/gather.tsv"
    script:
        "../scripts/gather.py"


rule closure_summary:
    """The variants' databases along a closure dimension, the claims under each closure,
    which claims are robust to the closure, and the optimum under all of them."""
    input:
        studies=expand("results/closures/{closure}/study.nc", closure=CLOSURES),
    output:
        study="results/closures/study.nc",
        claims="results/closures/claims.csv",
        robust=report("results/robust_claims.csv", caption="../report/robust_claims.rst",
                      category="Claims"),
        optimum="results/closures/optimum.json",
        vs_height=report("results/closures/fig8_scour_vs_barrier_height.png",
                         caption="../report/closures_fig.rst", category="Closures"),
        vs_length=report("results/closures/fig9_scour_vs_apron_length.png",
                         caption="../report/closures_fig.rst", category="Closures"),
    params:
        closures=CLOSURES,
        variants=config["closures"]["variants"],
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        peak_time=config["claims"]["peak_time"],
        time_band=config["claims"]["time_band"],
        margin=config["equivalence_margin"],
        design_margin=config["design_margin"],
        design_probability=config["design_probability"],
        cost=config["cost"],
        surface=config["surface"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/closures/summary.log",
    benchmark:
        "results/benchmarks/closures/summary.tsv"
    script:
        "../scripts/closures.py"


rule closures:
    """Target: snakemake --cores 2 closures"""
    input:
        "results/closures/study.nc",
        "results/closures/claims.csv",
        "results/robust_claims.csv",
        "results/closures/optimum.json",
        "results/closures/fig8_scour_vs_barrier_height.png",
        "results/closures/fig9_scour_vs_apron_length.png",


rule closure_effects:
    """The ledger's measured column (docs/closures.md): the one-at-a-time effect of every
    closure variant and moved constant on the figure of merit of closures.effect_cases,
    against the reference, with its interval and verdict."""
    input:
        # functions: the effect cases are checked against the grid only when asked for
        runs=lambda w: [closure_run_file(v, case, r) for v, case, r in effect_runs()],
    output:
        effects="results/closures/effects.csv",
    params:
        runs=lambda w: [(v, r, closure_run_sets(v, case, r)) for v, case, r in effect_runs()],
        settings=lambda w: {v: closure_settings(v) for v in effect_variants()},
        scene=config["scene"],
        dp=closure_dp(),
        t_end=config["t_end"],
        window=config["analysis_window"],
        instants=config["instants"],
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        design_margin=config["design_margin"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/closures/effects.log",
    benchmark:
        "results/benchmarks/closures/effects.tsv"
    script:
        "../scripts/closure_effects.py"
