# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile workflow/profiles/slurm
# Each run is one job with its rule's threads, mem_mb and runtime (minutes). Replace the
# two placeholders with your site's: `sacctmgr show assoc user=$USER format=account` lists
# your accounts, `sinfo -s` the partitions. With --sdm conda each job installs the solver
# by version (workflow/envs/sph.yaml); otherwise the environment Snakemake runs in must
# have it. The jobs' compiled kernels go to numba_cache_dir (params/study.yaml), which
# must be on a file system the nodes share and can write.
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true
default-resources:
  slurm_account: "YOUR_ACCOUNT"
  slurm_partition: "YOUR_PARTITION"
  mem_mb: 2000
  runtime: 240
