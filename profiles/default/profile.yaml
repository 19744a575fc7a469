cores: 2
scheduler: greedy
printshellcmds: false
rerun-incomplete: true
# Snakemake's job-rate limiter (default 100/1s) wakes the scheduler once per timespan
# for every job that has finished so far: thousands of idle scheduling rounds in a
# 200-job run (measured: 3.3 s less Snakemake CPU over 73 jobs with 5 s). A longer
# timespan wakes it less, but Snakemake waits up to one timespan at exit: 2 s.
max-jobs-per-timespan: 1000/2s
