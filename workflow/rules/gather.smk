rule gather:
    """All runs -> the study database and the run catalogue."""
    input:
        runs=run_files(),
        checked="results/runs/manifest.tsv",
    output:
        study="results/study.nc",
        catalogue="results/catalogue.csv",
    params:
        runs=gathered_runs(),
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
        "results/logs/gather.log",
    benchmark:
        "results/benchmarks/gather.tsv"
    script:
        "../scripts/gather.py"


rule optimum:
    """The least-scour case by the ensemble mean, its apron-length-to-barrier-height
    ratio, the probability that each case is the least and the cases not
    distinguishable from it."""
    input:
        study="results/study.nc",
    output:
        optimum="results/optimum.json",
        surface="results/surface.nc",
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
        "results/logs/optimum.log",
    benchmark:
        "results/benchmarks/optimum.tsv"
    script:
        "../scripts/optimum.py"


rule claims:
    """The paper's claims (docs/study.md) tested on the study database: measured effect,
    confidence interval and verdict."""
    input:
        study="results/study.nc",
    output:
        report("results/claims.csv", caption="../report/claims.rst", category="Claims"),
    params:
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        peak_time=config["claims"]["peak_time"],
        time_band=config["claims"]["time_band"],
        margin=config["equivalence_margin"],
        design_margin=config["design_margin"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/claims.log",
    benchmark:
        "results/benchmarks/claims.tsv"
    script:
        "../scripts/claims.py"


rule answer:
    """The study's answer as a page (results/answer.md): optimum, case table, claims,
    code version, machine and cost, all read from the pipeline's own files."""
    input:
        study="results/study.nc",
        optimum="results/optimum.json",
        claims="results/claims.csv",
        catalogue="results/catalogue.csv",
        runs=run_files(),
        **answer_closure_inputs(),
    output:
        report("results/answer.md", caption="../report/answer.rst", category="Answer"),
    params:
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/answer.log",
    benchmark:
        "results/benchmarks/answer.tsv"
    script:
        "../scripts/answer.py"
