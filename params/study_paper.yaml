# Overlay of params/study.yaml for the paper profile: the paper's dp = 0.005.
dp: 0.005
# two single-thread cases at a time use 2 cores better than one two-thread case (the
# measurements are in docs/performance.md); the last case runs alone on both cores
threads_per_case: 1
resources: {mem_mb: 2000, runtime_min_per_case: 300}
# one realization per case by default (K = 3 triples the cost): every figure says so,
# and the optimum is "not resolved" without a spread; --config realizations=3 for more
realizations: 1
