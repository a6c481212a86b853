#!/usr/bin/env bash
# Install what is missing, then run the whole test suite (real LIGGGHTS and YADE runs included).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
exec .venv/bin/python -m pytest -ra "$@"
