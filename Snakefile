# Dam-break scour study: params/ -> 15 SPH runs -> results/study.nc, figures, optimum.
# snakemake --cores 2   (profiles: workflow/profiles/{default,paper,test,slurm,cluster-generic})

from snakemake.utils import min_version

min_version("8.10")


configfile: "params/study.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/gather.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/convergence.smk"
include: "workflow/rules/refine.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/animation.smk"
include: "workflow/rules/closures.smk"
include: "workflow/rules/resolve.smk"


rule all:
    input:
        # the runs themselves: Snakemake regenerates a deleted file only where a target
        # needs it, and a study.nc newer than its runs would not
        run_files(),
        "results/study.nc",
        "results/catalogue.csv",
        "results/optimum.json",
        "results/claims.csv",
        "results/answer.md",
        figure_files(),
    default_target: True
