rule figures:
    """The Fig 5/6, 7, 8 and 9 styles of STUDY.md from the study database."""
    input:
        study="results/study.nc",
        optimum="results/optimum.json",
    output:
        snapshots=report(
            expand("results/figures/fig5_6_snapshots_L{L}.png",
                   L=sorted({r.apron_length_mm for r in CASES.values()})),
            caption="../report/fig5_6.rst",
            category="Snapshots",
        ),
        profiles=report("results/figures/fig7_bed_profiles.png",
                        caption="../report/fig7.rst", category="Bed profiles"),
        vs_height=report("results/figures/fig8_scour_vs_barrier_height.png",
                         caption="../report/fig8.rst", category="Maximum scour"),
        vs_length=report("results/figures/fig9_scour_vs_apron_length.png",
                         caption="../report/fig9.rst", category="Maximum scour"),
    params:
        snapshot_times=config["snapshot_times"],
        profile_time=config["profile_time"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/figures.log",
    benchmark:
        "results/benchmarks/figures.tsv"
    script:
        "../scripts/figures.py"
