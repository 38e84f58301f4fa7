rule ladder_run:
    """One realization of one level of the resolution ladder."""
    input:
        **SCENE_INPUTS,
    output:
        run="results/convergence/ladder/{case}_dp{dp_um}/r{realization}/run.nc",
        resolved="results/convergence/ladder/{case}_dp{dp_um}/r{realization}/scene.resolved.yaml",
    params:
        scene=config["scene"],
        dp=lambda w: CASE.dp_of_um(w.dp_um),
        t_end=config["t_end"],
        overrides=ladder_sets,
        numba_cache=config["numba_cache_dir"],
    # one thread a run, two runs at a time on 2 cores: the paper profile's mode (its
    # 5 mm level is then the paper's per-case time)
    threads: 1
    resources:
        mem_mb=2000,
        runtime=300,
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/ladder/{case}_dp{dp_um}_r{realization}.log",
    benchmark:
        "results/benchmarks/ladder/{case}_dp{dp_um}_r{realization}.tsv"
    script:
        "../scripts/simulate.py"


rule knob_run:
    """One realization of one setting of the time-step safety factor (CFL x 100), the
    sound-speed factor and the smoothing-length factor (coefh x 100)."""
    input:
        **SCENE_INPUTS,
    output:
        "results/convergence/knobs/{case}_dp{dp_um}_cfl{cfl}_cs{cs}_h{coefh}/r{realization}/summary.json",
    params:
        scene=config["scene"],
        dp=lambda w: CASE.dp_of_um(w.dp_um),
        t_end=config["t_end"],
        overrides=knob_sets,
        numba_cache=config["numba_cache_dir"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/knobs/{case}_dp{dp_um}_cfl{cfl}_cs{cs}_h{coefh}_r{realization}.log",
    benchmark:
        "results/benchmarks/knobs/{case}_dp{dp_um}_cfl{cfl}_cs{cs}_h{coefh}_r{realization}.tsv"
    script:
        "../scripts/knob.py"


rule convergence_tables:
    """Ladder tables (per run and per level), observed order and GCI beside the ensemble
    spread, the (dp, K) budget table, cost-against-uncertainty figure."""
    input:
        ladder=[f"results/convergence/ladder/{c}_dp{d}/r{r}/run.nc"
                for c, d, r in ladder_runs()],
    output:
        netcdf="results/convergence.nc",
        ladder="results/convergence.csv",
        levels="results/convergence_levels.csv",
        gci="results/convergence_gci.csv",
        budget="results/convergence_budget.csv",
        effect="results/convergence_effect.csv",
        figure=report("results/figures/convergence_cost_vs_error.png",
                      caption="../report/convergence.rst", category="Speed and accuracy"),
    params:
        ladder=ladder_runs(),
        profile_time=config["convergence"]["profile_time"],
        formal_order=config["convergence"]["formal_order"],
        scour_reach=config["convergence"]["scour_reach"],
        confidence=config["confidence"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/convergence.log",
    benchmark:
        "results/benchmarks/convergence.tsv"
    script:
        "../scripts/convergence.py"


rule knob_tables:
    """The knob study's tables: one row per run, and per setting its ensemble against
    the knob's most conservative setting (the difference resolved or not) and its cost."""
    input:
        [f"results/convergence/knobs/{c}_dp{d}_cfl{f}_cs{s}_h{h}/r{r}/summary.json"
         for c, d, f, s, h, r in knob_runs()],
    output:
        runs="results/knobs.csv",
        summary="results/knobs_summary.csv",
    params:
        knobs=knob_runs(),
        base=knob_base(config["convergence"]["knobs"]),
        confidence=config["confidence"],
        margin=config["equivalence_margin"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/knob_tables.log",
    benchmark:
        "results/benchmarks/knob_tables.tsv"
    script:
        "../scripts/knob_tables.py"


rule knobs:
    """Target: snakemake --cores 2 knobs (the time-step, sound-speed and smoothing-length
    knobs only)"""
    input:
        rules.knob_tables.output,


rule figures_with_uncertainty:
    """Fig 8 / 9 with GCI error bars on the cases of the resolution ladder."""
    input:
        study="results/study.nc",
        optimum="results/optimum.json",
        gci="results/convergence_gci.csv",
    output:
        vs_height=report("results/figures/fig8_scour_vs_barrier_height_gci.png",
                         caption="../report/fig8.rst", category="Maximum scour"),
        vs_length=report("results/figures/fig9_scour_vs_apron_length_gci.png",
                         caption="../report/fig9.rst", category="Maximum scour"),
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/figures_with_uncertainty.log",
    benchmark:
        "results/benchmarks/figures_with_uncertainty.tsv"
    script:
        "../scripts/figures_with_uncertainty.py"


rule convergence:
    """Target: snakemake --cores 2 convergence"""
    input:
        rules.convergence_tables.output,
        rules.knob_tables.output,
        rules.figures_with_uncertainty.output,
