# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile workflow/profiles/slurm
# Each case is one job with the rule's threads, mem_mb and runtime (minutes).
executor: slurm
jobs: 50
latency-wait: 60
default-resources:
  slurm_partition: "compute"
  mem_mb: 2000
  runtime: 240
