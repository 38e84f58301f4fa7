rule simulate:
    """One SPH run of the study scene: one realization of one (apron length, barrier
    height)."""
    input:
        **SCENE_INPUTS,
    output:
        run="results/runs/{case}/r{realization}/run.nc",
        resolved="results/runs/{case}/r{realization}/scene.resolved.yaml",
    params:
        scene=config["scene"],
        dp=config["dp"],
        t_end=config["t_end"],
        overrides=case_overrides,
    threads: case_threads
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=config["resources"]["runtime_min_per_case"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/simulate/{case}_r{realization}.log",
    benchmark:
        "results/benchmarks/simulate/{case}_r{realization}.tsv"
    script:
        "../scripts/simulate.py"
