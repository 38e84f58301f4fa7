# Overlay of params/study.yaml for the paper profile: the paper's dp = 0.005.
dp: 0.005
# two single-thread cases at a time beat one two-thread case on 2 cores: at dp = 0.005
# (L = 0.5 m, rigid unyielded bed) a case takes 1310 s on 2 threads alone, and two cases
# side by side on one thread each take 1811-1828 s (closing note of issue 5)
threads_per_case: 1
resources: {mem_mb: 2000, runtime_min_per_case: 300}
