# Overlay of params/study.yaml for the paper profile: the paper's dp = 0.005.
dp: 0.005
threads_per_case: 2
resources: {mem_mb: 2000, runtime_min_per_case: 300}
