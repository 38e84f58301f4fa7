# Used automatically by `snakemake --cores 2`: params/study.yaml as it is (dp = 25 mm / 3),
# two single-threaded cases at a time on a 2-core machine.
cores: 2
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
# After a kill -9 or a power loss the same command carries on: the runs it left
# incomplete are run again, and no stale lock needs --unlock (the price: nothing stops
# two Snakemake processes in one folder; every file is still written atomically).
rerun-incomplete: true
nolock: true
