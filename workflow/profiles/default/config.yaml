# Used automatically by `snakemake --cores 2`: params/study.yaml as it is (dp = 0.0125),
# two single-threaded cases at a time on a 2-core machine.
cores: 2
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
