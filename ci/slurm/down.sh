#!/usr/bin/env bash
# Tear down the single-node cluster of ci/slurm/up.sh: cancel its jobs, stop slurmd,
# slurmctld and munged (only the processes whose pid files up.sh's daemons wrote), and
# remove the config and state. Idempotent. --keep-config keeps /etc/slurm/slurm.conf and
# the state and the queued jobs (used by up.sh to restart after a config change). Packages stay installed.
set -euo pipefail
[ "$(id -u)" -eq 0 ] || exec sudo -E bash "$0" "$@"
STATE=${SLURM_CI_STATE:-/var/spool/damper-slurm}
CONF=/etc/slurm/slurm.conf
MARK="# Written by ci/slurm/up.sh"

say() { echo "slurm-down: $*"; }

# Stop the process named in pid file $1 (TERM, then KILL after 10 s).
stop() {
  local pidfile=$1 pid
  [ -s "$pidfile" ] || return 0
  pid=$(cat "$pidfile")
  if kill -0 "$pid" 2>/dev/null; then
    say "stopping $(cat /proc/"$pid"/comm 2>/dev/null || echo "pid $pid")"
    kill "$pid"
    for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
  fi
  rm -f "$pidfile"
}

if [ -f "$CONF" ] && ! grep -q "^$MARK" "$CONF"; then
  say "$CONF was not written by ci/slurm/up.sh; leaving this machine's Slurm alone"
  exit 0
fi
# A restart for a new config keeps the queue (slurmctld saves it in $STATE/ctld).
if [ "${1:-}" != "--keep-config" ] && [ -s "$STATE/slurmctld.pid" ] && command -v scancel >/dev/null; then
  scancel --full --quiet --user=root 2>/dev/null || true
fi
stop "$STATE/slurmd.pid"
stop "$STATE/slurmctld.pid"
if [ "${1:-}" != "--keep-config" ]; then
  stop /run/munge/munged.pid
  rm -rf "$STATE"
  [ -f "$CONF" ] && rm -f "$CONF"
  say "down"
fi
