#!/usr/bin/env bash
# Bring up a real single-node Slurm cluster on this machine (Debian 12: Slurm 22.05):
# munged, slurmctld and slurmd on localhost, run as root, one partition (default "debug")
# holding all CPUs and most of the memory. No accounting database (see slurm.conf.in).
#
# Idempotent: installs only the Debian packages that are missing, starts only the daemons
# that are not running, and restarts them only if the configuration changed.
# Undo with ci/slurm/down.sh. Environment knobs:
#   SLURM_CI_STATE      state, logs and pid files   (default /var/spool/damper-slurm)
#   SLURM_CI_PARTITION  partition name               (default debug)
#   SLURM_CI_MEM_MB     memory the node offers, MB   (default 90 % of what slurmd detects)
set -euo pipefail
[ "$(id -u)" -eq 0 ] || exec sudo -E bash "$0" "$@"
HERE=$(cd "$(dirname "$0")" && pwd)
STATE=${SLURM_CI_STATE:-/var/spool/damper-slurm}
PARTITION=${SLURM_CI_PARTITION:-debug}
CONF=/etc/slurm/slurm.conf
MARK="# Written by ci/slurm/up.sh"

say() { echo "slurm-up: $*"; }
die() { echo "slurm-up: ERROR: $*" >&2; exit 1; }
alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

# Wait up to $1 seconds for the command "${@:2}" to succeed.
wait_for() {
  local secs=$1; shift
  for _ in $(seq "$((secs * 4))"); do "$@" >/dev/null 2>&1 && return 0; sleep 0.25; done
  return 1
}

install_missing() {
  local need=()
  command -v munged >/dev/null || need+=(munge)
  command -v slurmctld >/dev/null || need+=(slurmctld)
  command -v slurmd >/dev/null || need+=(slurmd)
  command -v sbatch >/dev/null || need+=(slurm-client)
  [ ${#need[@]} -eq 0 ] && return 0
  say "installing Debian packages: ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # The package lists are refreshed only if the first attempt cannot find the packages.
  apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null \
    || { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null; }
}

# slurm.conf for this machine: its short hostname, all its CPUs, 90 % of its memory.
render_conf() {
  local host cpus real mem
  host=$(hostname -s)
  cpus=$(nproc)
  real=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  mem=${SLURM_CI_MEM_MB:-$((real * 9 / 10))}
  sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$cpus|g" -e "s|@MEM_MB@|$mem|g" \
      -e "s|@STATE@|$STATE|g" -e "s|@PARTITION@|$PARTITION|g" "$HERE/slurm.conf.in"
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then return 0; fi
  [ -s /etc/munge/munge.key ] || { mungekey --create --keyfile=/etc/munge/munge.key; chown munge:munge /etc/munge/munge.key; chmod 0400 /etc/munge/munge.key; }
  install -d -o munge -g munge -m 0755 /run/munge
  say "starting munged"
  runuser -u munge -- /usr/sbin/munged
  wait_for 10 sh -c 'munge -n | unmunge' || die "munged did not start (see /var/log/munge/munged.log)"
}

node_ready() { sinfo -h -N -o '%T' | grep -Eq '^(idle|mixed|allocated)'; }

install_missing
install -d -m 0755 "$STATE" "$STATE/ctld" "$STATE/d" /etc/slurm

new=$(render_conf)
if [ -f "$CONF" ] && ! grep -q "^$MARK" "$CONF"; then
  die "$CONF exists and was not written by this script; not touching a real cluster's config"
fi
if [ -f "$CONF" ] && [ "$new" != "$(cat "$CONF")" ]; then
  say "configuration changed: restarting the daemons"
  bash "$HERE/down.sh" --keep-config
fi
printf '%s\n' "$new" > "$CONF"

start_munge
if ! alive "$STATE/slurmctld.pid"; then
  say "starting slurmctld"
  slurmctld
fi
wait_for 30 scontrol ping || die "slurmctld not answering (see $STATE/slurmctld.log)"
if ! alive "$STATE/slurmd.pid"; then
  say "starting slurmd"
  slurmd
fi
# A node that was down when slurmctld last saw it stays down until told otherwise.
if ! wait_for 20 node_ready; then
  scontrol update nodename="$(hostname -s)" state=resume 2>/dev/null || true
  wait_for 20 node_ready || die "node not ready: $(sinfo -N -h -o '%T %E') (see $STATE/slurmd.log)"
fi
say "up: $(sinfo -h -o 'partition %P, %D node, %c CPUs, %m MB, %T')"
