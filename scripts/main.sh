#!/usr/bin/env bash
# Install what is missing, then run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
if [ -f Snakefile ]; then
  exec .venv/bin/snakemake --profile profiles/default "$@"
else
  exec .venv/bin/damper run config/scenes/baseline.yaml --engine reference -o results/baseline "$@"
fi
