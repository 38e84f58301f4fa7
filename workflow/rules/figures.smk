rule figures:
    """The study figures from the study database, each as PNG (in the report) and PDF."""
    input:
        study="results/study.nc",
        optimum="results/optimum.json",
        surface="results/surface.nc",
    output:
        snapshots=report(
            expand("results/figures/fig5_6_snapshots_L{L}.png", L=apron_lengths_mm()),
            caption="../report/fig5_6.rst",
            category="Snapshots",
        ),
        profiles=report("results/figures/fig7_bed_profiles.png",
                        caption="../report/fig7.rst", category="Bed profiles"),
        closeup=report("results/figures/fig12_scour_hole_closeup.png",
                       caption="../report/fig12.rst", category="Bed profiles"),
        vs_height=report("results/figures/fig8_scour_vs_barrier_height.png",
                         caption="../report/fig8.rst", category="Maximum scour"),
        vs_length=report("results/figures/fig9_scour_vs_apron_length.png",
                         caption="../report/fig9.rst", category="Maximum scour"),
        history=report("results/figures/fig10_scour_history.png",
                       caption="../report/fig10.rst", category="Maximum scour"),
        map=report("results/figures/fig11_scour_map.png",
                   caption="../report/fig11.rst", category="Maximum scour"),
        pdf=[f.replace(".png", ".pdf") for f in figure_files()],
    params:
        snapshot_times=config["snapshot_times"],
        profile_time=config["profile_time"],
        figure_of_merit=config["figure_of_merit"],
        instant=config["figure_of_merit_instant"],
    conda:
        "../envs/sph.yaml"
    log:
        "results/logs/figures.log",
    benchmark:
        "results/benchmarks/figures.tsv"
    script:
        "../scripts/figures.py"
