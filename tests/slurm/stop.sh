#!/usr/bin/env bash
# Stop the cluster that tests/slurm/start.sh brought up in DIR: cancel its jobs, stop exactly
# the daemons recorded in DIR/pids (newest first; a PID whose program is not the recorded one
# is left alone), then remove DIR. KEEP=1 keeps DIR (its logs) for a look.
#
#   tests/slurm/stop.sh DIR
set -uo pipefail

[ $# -eq 1 ] || { echo "usage: $0 DIR" >&2; exit 2; }
D=$1
[ -f "$D/.flexarm-slurm" ] || { echo "slurm stop: $D was not made by start.sh; left alone" >&2; exit 1; }
D=$(cd "$D" && pwd)

if [ -f "$D/etc/slurm.conf" ] && grep -q '^slurmctld ' "$D/pids" 2>/dev/null; then
  export SLURM_CONF=$D/etc/slurm.conf
  # Jobs still running would leave slurmstepd and their programs behind.
  timeout 10 scancel --full --user=root >/dev/null 2>&1 || true
  for _ in $(seq 40); do
    [ -z "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] && break
    sleep 0.25
  done
fi

alive() {  # alive PID NAME: the process runs the recorded program and has not exited
  # (the daemons are orphans: an exited one stays a zombie, with its name, until init reaps
  # it, which can take seconds; "Z" in /proc/PID/stat means it is gone)
  [ -r "/proc/$1/comm" ] && [ "$(cat "/proc/$1/comm" 2>/dev/null)" = "$2" ] || return 1
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  [ "${stat%% *}" != Z ]
}

tac "$D/pids" 2>/dev/null | while read -r name pid; do
  alive "$pid" "$name" || continue
  kill -TERM "$pid" 2>/dev/null || continue
  for _ in $(seq 80); do
    alive "$pid" "$name" || break
    sleep 0.25
  done
  if alive "$pid" "$name"; then
    echo "slurm stop: $name ($pid) ignored SIGTERM for 20 s; killing it" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
done

if [ "${KEEP:-0}" = 1 ]; then
  echo "slurm stop: daemons stopped; kept $D"
else
  rm -rf -- "$D"
  echo "slurm stop: daemons stopped; removed $D"
fi
