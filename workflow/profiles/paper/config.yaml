# The paper's resolution (params/study_paper.yaml, dp = 0.005):
#   snakemake --workflow-profile workflow/profiles/paper
cores: 2
configfiles: [params/study.yaml, params/study_paper.yaml]
