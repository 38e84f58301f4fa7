# The paper's resolution (params/study_paper.yaml, dp = 0.005):
#   snakemake --workflow-profile workflow/profiles/paper
cores: 2
configfiles: [params/study.yaml, params/study_paper.yaml]
# After a kill -9 or a power loss the same command carries on: the runs it left
# incomplete are run again, and no stale lock needs --unlock (the price: nothing stops
# two Snakemake processes in one folder; every file is still written atomically).
rerun-incomplete: true
nolock: true
