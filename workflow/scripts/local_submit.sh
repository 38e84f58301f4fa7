#!/usr/bin/env bash
# A "scheduler" that runs a Snakemake job script on this machine in the background and
# prints a job id, as qsub/sbatch would: lets the cluster-generic profile be tested here.
set -euo pipefail
jobscript="$1"
log="${jobscript}.out"
nohup bash "$jobscript" >"$log" 2>&1 &
echo "local-$!"
