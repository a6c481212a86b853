#!/usr/bin/env bash
# Install what is missing, then run the checks (lint, format, types) and the whole test suite
# (real LIGGGHTS and YADE runs included). What each check covers is set in pyproject.toml
# ([tool.ruff], [tool.snakefmt], [tool.mypy]); .pre-commit-config.yaml runs the same ones.
# Extra arguments go to pytest, e.g. `bash scripts/test.sh tests/test_scene.py -k timestep`.
# pytest runs on every core (pytest-xdist, `-n auto`; `-n 0` after the script runs serially);
# `--dist loadgroup` keeps the tests that share a fixture on one worker (tests/conftest.py).
# The 25 slowest tests are listed at the end (--durations), by wall time and by CPU (the
# CPU each test and the children it waited for burnt, and each worker's total: tests/conftest.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
.venv/bin/ruff check .
.venv/bin/ruff format --check .
.venv/bin/snakefmt --check Snakefile workflow/rules
.venv/bin/mypy src
exec .venv/bin/python -m pytest -ra -n auto --dist loadgroup --durations=25 "$@"
