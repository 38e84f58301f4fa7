rule validation_page:
    """docs/validation.md from the committed validation records (docs/validation/*.csv):
    the ladder, the paper resolution and the time-step knob, with their verdicts; the
    onset of motion against the packaged incipient-motion observations."""
    input:
        expand("docs/validation/{record}", record=VALIDATION_RECORDS),
        "dam_scour/data/incipient_motion_flume_compilation.csv",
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
    the committed record of the one-at-a-time effects (docs/validation/closure_effects.csv,
    a copy of closure_effects' results/closures/effects.csv)."""
    input:
        template="workflow/templates/closures.md",
        effects="docs/validation/closure_effects.csv",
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
