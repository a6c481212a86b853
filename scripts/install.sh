#!/usr/bin/env bash
# Install what is missing, and nothing else: Debian packages (LIGGGHTS, YADE, MPI, venv)
# and a .venv at the repo root with the package and its test extras. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v liggghts >/dev/null 2>&1 || need+=(liggghts)
command -v yade >/dev/null 2>&1 || need+=(yade)
command -v mpirun >/dev/null 2>&1 || need+=(openmpi-bin)
/usr/bin/python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || need+=(python3-venv)
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "installing Debian packages: ${need[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}"
fi

# The venv uses Debian's python3, the same interpreter YADE runs on.
if [ ! -x .venv/bin/python ]; then
  /usr/bin/python3 -m venv .venv
fi
stamp=.venv/.installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e '.[test]'
  touch "$stamp"
fi
