rule check_runs:
    """Every run of the study validated without computing it (scene, geometry, memory):
    a bad grid row or extra_set fails here in seconds, naming the case. It runs first
    (priority) and alone (all local cores), so a refused case stops the study before any
    run starts; the runs do not take its output as input (a changed grid would rerun them
    all), and each run still refuses bad input itself before computing."""
    input:
        **SCENE_INPUTS,
    output:
        "results/runs/manifest.tsv",
    params:
        scene=config["scene"],
        dp=config["dp"],
        t_end=config["t_end"],
        runs=[(case, r, run_overrides(case, r)) for case, r in RUNS],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/check_runs.log",
    benchmark:
        "results/benchmarks/check_runs.tsv"
    priority: 100
    threads: all_local_cores
    script:
        "../scripts/check_runs.py"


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
        numba_cache=config["numba_cache_dir"],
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
