# Overlay of params/study.yaml for the paper profile: the paper's dp = 0.005.
dp: 0.005
# two single-thread cases at a time beat one two-thread case on 2 cores (a step of
# study_case at dp = 0.005: 13.3 ms on one thread, 8.0 ms on two); two cases side by side
# on one thread each took 739-1145 s with the kept neighbour list, the whole profile
# 1 h 52 min (closing notes of issue 5); the 15th case runs alone on both cores
# (fill_last_round: 375 s)
threads_per_case: 1
resources: {mem_mb: 2000, runtime_min_per_case: 300}
# one realization per case by default (K = 3 triples the cost): every figure says so,
# and the optimum is "not resolved" without a spread; --config realizations=3 for more
realizations: 1
