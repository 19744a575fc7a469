# Snakemake on a Slurm cluster (snakemake-executor-plugin-slurm, `pip install -e ".[slurm]"`):
#     snakemake --profile profiles/slurm
# Edit for your cluster: slurm_partition (and slurm_account, removing slurm-no-account),
# and the resources if your maps are larger than the study's 500 x 500.
executor: slurm
scheduler: greedy
jobs: 50                       # Slurm jobs in the queue at once
rerun-incomplete: true
latency-wait: 30               # shared file systems show new files late
slurm-status-command: squeue   # without accounting (slurmdbd); use sacct where it exists
slurm-no-account: true         # replace by `slurm-account: <account>` if your site needs one
slurm-keep-successful-logs: true
slurm-init-seconds-before-status-checks: 5

# Sized from the benchmark files of a full default run (results/benchmarks/*/*.tsv):
# a batch job (ten realisations) peaks at ~0.4 GB and ~8 s; above 1,000 realisations a
# batch is a hundred (~70 s, four to an allocation: within the 10 minutes); the
# reduction reads every per-map table.
default-resources:
  slurm_partition: main        # placeholder: your partition
  runtime: 10                  # minutes
  mem_mb: 1000
  cpus_per_task: 1
set-resources:
  cmb_spectrum:
    mem_mb: 1500
    runtime: 15
  string_normalisation:
    mem_mb: 1500
  kurtosis_table:
    mem_mb: 4000
    runtime: 30
  paper_tables:
    mem_mb: 2000
  summary:
    mem_mb: 2000
  band_figures:
    mem_mb: 2000
  fig2_spectra:
    mem_mb: 2000

# Batch jobs run in groups, four to an allocation (each takes ten realisations, ~8 s):
# a 100-realisation study is about twenty submissions.
groups:
  sky: maps
  sky_last: maps
  strings: maps
  strings_last: maps
  analyse_d1: mixtures
  analyse_d1_last: mixtures
  analyse_mixtures: mixtures
  analyse_mixtures_last: mixtures
group-components:
  maps: 4
  mixtures: 4
