# Runtime settings of a local run: snakemake --profile profiles/default
# (the pipeline's config is config/config.yaml; this file is only how to run it).
cores: all
# Finish every other case when one fails; the run still ends in error, naming the log.
keep-going: true
# Print the log of a failed job to the terminal.
show-failed-logs: true
# A job killed half-way (laptop closed) is rerun, not trusted.
rerun-incomplete: true
# Rerun a case when its input files, params (its overrides) or the rule's script change.
# `software-env` is left out: the venv is not a conda env Snakemake could track.
rerun-triggers: [mtime, params, input, code]
printshellcmds: true
latency-wait: 5
