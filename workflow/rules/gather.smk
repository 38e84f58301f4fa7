rule gather:
    """All runs -> the study database and the run catalogue."""
    input:
        runs=run_files(),
    output:
        study="results/study.nc",
        catalogue="results/catalogue.csv",
    params:
        cases=[(r.apron_length_mm / 1000, r.barrier_height_mm / 1000) for r in CASES.values()],
        window=config["analysis_window"],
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
    """The least-scour case and its apron-length-to-barrier-height ratio."""
    input:
        study="results/study.nc",
    output:
        "results/optimum.json",
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/optimum.log",
    benchmark:
        "results/benchmarks/optimum.tsv"
    script:
        "../scripts/optimum.py"
