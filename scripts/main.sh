#!/usr/bin/env bash
# Install what is missing, then run the main pipeline (config/config.yaml) and write its
# HTML report (report.html) and plain summary (results/summary.csv).
# Extra arguments go to snakemake, e.g. `bash scripts/main.sh --configfile .test/config/config.yaml`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
.venv/bin/snakemake --profile profiles/default "$@"
.venv/bin/snakemake --profile profiles/default --report report.html "$@"
echo "report: $(pwd)/report.html   summary: $(pwd)/results/summary.csv"
