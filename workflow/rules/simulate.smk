rule simulate:
    """One SPH run of the study scene for one (apron length, barrier height)."""
    input:
        **SCENE_INPUTS,
    output:
        run="results/runs/{case}/run.nc",
        resolved="results/runs/{case}/scene.resolved.yaml",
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
        "results/logs/simulate/{case}.log",
    benchmark:
        "results/benchmarks/simulate/{case}.tsv"
    script:
        "../scripts/simulate.py"
