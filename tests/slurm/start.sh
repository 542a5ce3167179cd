#!/usr/bin/env bash
# Bring up a throw-away single-node SLURM cluster on this machine, with accounting (so that
# `sacct` lists the jobs): munged, MariaDB, slurmdbd, slurmctld and slurmd, every file of
# theirs (config, keys, sockets, state, logs, PIDs, database) under one directory.
#
#   tests/slurm/start.sh DIR      # DIR must not exist or be empty; it is created
#   . DIR/env.sh                  # SLURM_CONF for sbatch/squeue/sacct/sinfo
#   tests/slurm/stop.sh DIR       # stops exactly the daemons started here, removes DIR
#
# Needs root and Debian's packages: apt-get install slurm-wlm munge slurmdbd mariadb-server.
# Writes nothing outside DIR (the daemons run with explicit paths for every file; MariaDB
# listens on a socket in DIR only, no TCP). Exit 3 when a program is missing (the caller may
# skip), 1 when something failed to come up (its log is printed). No standard input needed.
set -euo pipefail

die() { echo "slurm start: $*" >&2; exit 1; }
[ $# -eq 1 ] || { echo "usage: $0 DIR" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || die "must run as root (the daemons are started as root)"

missing=()
for prog in munged mungekey mariadb-install-db mariadbd slurmdbd slurmctld slurmd sbatch srun sacct \
            sacctmgr sinfo squeue scontrol python3; do
  command -v "$prog" >/dev/null 2>&1 || missing+=("$prog")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "slurm start: missing programs: ${missing[*]}" \
       "(apt-get install slurm-wlm munge slurmdbd mariadb-server)" >&2
  exit 3
fi

mkdir -p "$1"
D=$(cd "$1" && pwd)
[ -z "$(ls -A "$D")" ] || die "$D is not empty"
# Unix socket paths are limited to 107 bytes.
[ ${#D} -lt 60 ] || die "$D is too long a path for the sockets (keep it under 60 characters)"
chmod 700 "$D"
touch "$D/.flexarm-slurm"  # marker: stop.sh removes only a directory made here
mkdir -p "$D"/{etc,munge,db,run,log,state,spool}
: > "$D/pids"

# Free TCP ports for slurmctld, slurmd and slurmdbd (a second cluster or a leftover one
# on the default ports 6817-6819 must not collide with this one).
read -r CTLD_PORT SLURMD_PORT DBD_PORT < <(python3 - <<'EOF'
import socket
socks = [socket.socket() for _ in range(3)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))
EOF
)

record() { echo "$1 $2" >> "$D/pids"; }

wait_for() {  # wait_for SECONDS LOGFILE DESCRIPTION COMMAND...
  local deadline=$(( $(date +%s) + $1 )) log=$2 what=$3
  shift 3
  until timeout 5 "$@" >/dev/null 2>&1; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      echo "slurm start: $what did not come up in time; $log:" >&2
      tail -n 40 "$log" >&2 || true
      exit 1
    fi
    sleep 0.25
  done
}

# --- munge ---------------------------------------------------------------------------
MUNGE_SOCKET=$D/munge/munge.socket
mungekey --create --keyfile="$D/munge/munge.key" >/dev/null
chmod 600 "$D/munge/munge.key"
munged --force --key-file="$D/munge/munge.key" --socket="$MUNGE_SOCKET" \
  --pid-file="$D/run/munged.pid" --log-file="$D/log/munged.log" \
  --seed-file="$D/munge/munged.seed" </dev/null >"$D/log/munged.out" 2>&1 \
  || { cat "$D/log/munged.out" >&2; die "munged failed"; }
wait_for 10 "$D/log/munged.log" munged test -s "$D/run/munged.pid"
record munged "$(cat "$D/run/munged.pid")"

# --- MariaDB (the accounting database of slurmdbd), on a socket in $D only -------------
DB_SOCKET=$D/run/mysqld.sock
mariadb-install-db --no-defaults --datadir="$D/db" --user=root \
  --auth-root-authentication-method=socket --skip-test-db >"$D/log/mariadb-install.log" 2>&1 \
  || { tail -n 40 "$D/log/mariadb-install.log" >&2; die "mariadb-install-db failed"; }
mariadbd --no-defaults --datadir="$D/db" --socket="$DB_SOCKET" --skip-networking \
  --pid-file="$D/run/mariadbd.pid" --log-error="$D/log/mariadbd.log" --user=root \
  --innodb-buffer-pool-size=64M --tmpdir="$D/run" </dev/null >/dev/null 2>&1 &
record mariadbd $!
wait_for 60 "$D/log/mariadbd.log" MariaDB test -S "$DB_SOCKET"

# --- configuration -------------------------------------------------------------------
# The node offers SLURM 6 CPUs, whatever the machine has: each group job of the test asks for
# 2 (profiles/slurm, cores: 2) but runs its job steps one after another, mostly waiting for
# Snakemake to start in each step, so the three independent groups (solve, figures, sweep)
# run side by side instead of queueing for the CPUs one group at a time.
CPUS=6
MEM_MB=$(free -m | awk '/^Mem:/ {print $2}')
CLUSTER=flexarm-ci

cat > "$D/etc/slurmdbd.conf" <<EOF
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
DbdHost=localhost
DbdPort=$DBD_PORT
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=root
StorageLoc=slurm_acct_db
PidFile=$D/run/slurmdbd.pid
LogFile=$D/log/slurmdbd.log
EOF
chmod 600 "$D/etc/slurmdbd.conf"

cat > "$D/etc/slurm.conf" <<EOF
ClusterName=$CLUSTER
SlurmctldHost=localhost
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=1
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=$DBD_PORT
AccountingStoragePass=$MUNGE_SOCKET
AccountingStoreFlags=job_comment
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
SlurmdParameters=config_overrides
ReturnToService=2
MailProg=/bin/true
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
PartitionName=extra Nodes=localhost Default=NO MaxTime=INFINITE State=UP
EOF

# A cluster keeps slurm.conf where its commands find it without help (/etc/slurm, or
# configless via slurmd); this one keeps it in $D and names it in SLURM_CONF. The SLURM
# executor plugin's job step removes every SLURM_* variable before it calls srun inside a
# job, so the srun of the jobs would find no configuration: env.sh puts a shim first on
# PATH that names it again.
mkdir -p "$D/bin"
cat > "$D/bin/srun" <<EOF
#!/bin/sh
SLURM_CONF=$D/etc/slurm.conf exec $(command -v srun) "\$@"
EOF
chmod +x "$D/bin/srun"
cat > "$D/env.sh" <<EOF
export SLURM_CONF=$D/etc/slurm.conf
export PATH=$D/bin:\$PATH
EOF
export SLURM_CONF=$D/etc/slurm.conf
# slurmdbd reaches MariaDB through the socket named here (libmariadb reads it).
export MYSQL_UNIX_PORT=$DB_SOCKET

# --- daemons -------------------------------------------------------------------------
slurmdbd -D </dev/null >"$D/log/slurmdbd.out" 2>&1 &
record slurmdbd $!
wait_for 60 "$D/log/slurmdbd.log" slurmdbd sacctmgr -n list cluster

sacctmgr -i add cluster "$CLUSTER" >/dev/null
sacctmgr -i add account flexarm-ci Cluster="$CLUSTER" Description="flexarm CI" \
  Organization=flexarm >/dev/null
sacctmgr -i add user root Account=flexarm-ci Cluster="$CLUSTER" >/dev/null

slurmctld -D </dev/null >"$D/log/slurmctld.out" 2>&1 &
record slurmctld $!
wait_for 30 "$D/log/slurmctld.log" slurmctld sinfo -h

slurmd -D -N localhost </dev/null >"$D/log/slurmd.out" 2>&1 &
record slurmd $!
wait_for 60 "$D/log/slurmd.log" "the node (state idle)" \
  sh -c 'sinfo -h -n localhost -o %T | grep -qx idle'

echo "slurm up: $(sinfo --version), cluster $CLUSTER, partitions ci (default) and extra, account flexarm-ci," \
     "$CPUS CPUs, ${MEM_MB} MB; SLURM_CONF=$SLURM_CONF"
