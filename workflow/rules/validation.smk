rule validation_page:
    """docs/validation.md from the committed validation records (docs/validation/*.csv):
    the ladder, the paper resolution, the time-step knob and the flume runs, with their
    verdicts; the onset of motion against the packaged incipient-motion observations."""
    input:
        expand("docs/validation/{record}", record=VALIDATION_RECORDS),
        "dam_scour/data/incipient_motion_flume_compilation.csv",
        "dam_scour/data/meyer_peter_muller_1948_flume_runs.csv",
    output:
        "docs/validation.md",
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/validation_page.log",
    benchmark:
        "results/benchmarks/validation_page.tsv"
    script:
        "../scripts/validation_page.py"


rule params_readme:
    """params/README.md: every key of params/study.yaml with its meaning, unit and
    default, from the config schema's descriptions."""
    input:
        schema="workflow/schemas/config.schema.yaml",
        config="params/study.yaml",
    output:
        "params/README.md",
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/params_readme.log",
    benchmark:
        "results/benchmarks/params_readme.tsv"
    script:
        "../scripts/params_readme.py"


rule closures_page:
    """docs/closures.md, the closure ledger, from its template (workflow/templates/) and
    the committed records of the one-at-a-time effects (docs/validation/closure_effects.csv,
    a copy of closure_effects' results/closures/effects.csv) and of the admission rule
    applied (docs/validation/flume_admission.csv, of flume_admission)."""
    input:
        template="workflow/templates/closures.md",
        effects="docs/validation/closure_effects.csv",
        admission="docs/validation/flume_admission.csv",
    output:
        "docs/closures.md",
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/closures_page.log",
    benchmark:
        "results/benchmarks/closures_page.tsv"
    script:
        "../scripts/closures_page.py"


rule flume_run:
    """One measured flume run of Meyer-Peter & Mueller (1948) as the uniform_flume scene,
    run to steady flow (dam_scour/analysis/flume.py): its scores over the steady window
    and its series."""
    output:
        score="results/validation/flume/{run}.json",
        series="results/validation/flume/{run}_series.csv",
    wildcard_constraints:
        run=r"\d+",
    params:
        dp=config["flume"]["dp"],
        numba_cache=config["numba_cache_dir"],
    threads: 1
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/flume/{run}.log",
    benchmark:
        "results/benchmarks/flume/{run}.tsv"
    script:
        "../scripts/flume_run.py"


rule flume_check:
    """The flume check's table, one row a run, scored from the runs' series (copy it to
    docs/validation/flume_runs.csv to render it into docs/validation.md)."""
    input:
        scores=expand("results/validation/flume/{run}.json", run=config["flume"]["runs"]),
        series=expand("results/validation/flume/{run}_series.csv",
                      run=config["flume"]["runs"]),
    output:
        "results/validation/flume.csv",
    params:
        dp=config["flume"]["dp"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/flume_check.log",
    benchmark:
        "results/benchmarks/flume_check.tsv"
    script:
        "../scripts/flume_table.py"


rule flume_variant_run:
    """One flume run under one closure variant of the closure study (closures.variants)."""
    output:
        score="results/validation/flume_variants/{variant}/{run}.json",
        series="results/validation/flume_variants/{variant}/{run}_series.csv",
    wildcard_constraints:
        run=r"\d+",
        variant=r"[A-Za-z0-9_]+",
    params:
        dp=config["flume"]["dp"],
        overrides=lambda w: config["closures"]["variants"][w.variant],
        numba_cache=config["numba_cache_dir"],
    threads: 1
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/flume_variants/{variant}_{run}.log",
    benchmark:
        "results/benchmarks/flume_variants/{variant}_{run}.tsv"
    script:
        "../scripts/flume_run.py"


rule flume_admission:
    """The admission rule (docs/closures.md) applied: every closure variant's flume
    scores over flume.admission_runs, admitted or not (copy the table to
    docs/validation/flume_admission.csv, with the code column, to render it)."""
    input:
        expand("results/validation/flume_variants/{variant}/{run}.json",
               variant=list(config["closures"]["variants"]),
               run=config["flume"]["admission_runs"]),
    output:
        "results/validation/flume_admission.csv",
    params:
        variants=config["closures"]["variants"],
        runs=config["flume"]["admission_runs"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/flume_admission.log",
    benchmark:
        "results/benchmarks/flume_admission.tsv"
    script:
        "../scripts/flume_admission.py"
