# A tiny study for the tests (.test/config/config.yaml): 2 x 2 cases, dp = 0.025, 0.3 s.
cores: 2
configfiles: [params/study.yaml, .test/config/config.yaml]
# After a kill -9 or a power loss the same command carries on: the runs it left
# incomplete are run again, and no stale lock needs --unlock (the price: nothing stops
# two Snakemake processes in one folder; every file is still written atomically).
rerun-incomplete: true
nolock: true
