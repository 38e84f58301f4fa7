# Any batch system with a submit command: pip install snakemake-executor-plugin-cluster-generic
#   snakemake --workflow-profile workflow/profiles/cluster-generic
# Replace the submit command with your scheduler's (qsub, bsub, sbatch ...); the default
# here, workflow/scripts/local_submit.sh, runs each job on this machine in the background
# and is what the test suite uses to prove the profile works.
executor: cluster-generic
cluster-generic-submit-cmd: "bash workflow/scripts/local_submit.sh"
jobs: 2
latency-wait: 30
