# snakemake --cores 2 resolve: realizations where they decide (docs/uncertainty.md). A
# checkpoint loop: round 0 gathers the study's own runs; each round's plan names the
# cases that get more realizations (same seeds: results/runs/ is shared with the study),
# and the loop ends when every case is different from or equivalent to the least, at
# max_realizations, or when the core-hour budget of the added runs is spent.


checkpoint resolve_round:
    """One round: the runs it names gathered, every case against the least-mean case,
    and the next round's realizations per case (none: the loop ends)."""
    input:
        unpack(resolve_round_inputs),
    output:
        "results/resolve/round{n}.json",
    params:
        runs=lambda w: [(r, run_overrides(case, r)) for case, r in resolve_runs(int(w.n))],
        scene=config["scene"],
        dp=config["dp"],
        t_end=config["t_end"],
        window=config["analysis_window"],
        instants=config["instants"],
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
        confidence=config["confidence"],
        design_margin=config["design_margin"],
        margin=config["equivalence_margin"],
        cost=config["cost"],
        threads_per_case=config["threads_per_case"],
        settings=config["resolve"],
        study_realizations=config["realizations"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/resolve/round{n}.log",
    benchmark:
        "results/benchmarks/resolve/round{n}.tsv"
    script:
        "../scripts/resolve_round.py"


rule resolve_summary:
    """The rounds in one table and the final standing of every case."""
    input:
        resolve_round_files,
    output:
        decision="results/resolve/decision.json",
        rounds="results/resolve/rounds.csv",
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/resolve/summary.log",
    benchmark:
        "results/benchmarks/resolve/summary.tsv"
    script:
        "../scripts/resolve_summary.py"


rule resolve:
    """Target: snakemake --cores 2 resolve"""
    input:
        "results/resolve/decision.json",
        "results/resolve/rounds.csv",
