#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying tools/slurm/ and for the CTest test labelled
# "slurm": munged, slurmctld and slurmd, on the loopback interface only, with a configuration, keys,
# spools, logs and sockets in one temporary folder. Nothing outside that folder is written, and
# `stop` ends the three daemons and removes the folder.
#
#   eval "$(tools/slurm/local-cluster.sh start)"   # prints `export SLURM_CONF=...`; sbatch etc. use it
#   tools/slurm/local-cluster.sh status
#   tools/slurm/local-cluster.sh stop
#
# The folder is $DECLUTTER_SLURM_DIR (default /tmp/declutter-slurm-$UID). The node has as many CPUs
# as this machine (nproc) and about 90% of its memory. Needs the Debian 12 packages slurm-wlm and
# munge (tools/setup.sh installs them). Exit codes: 0 ok; 1 a daemon did not come up (its log is
# printed); 6 Slurm or munge is not installed.
set -euo pipefail

DIR="${DECLUTTER_SLURM_DIR:-/tmp/declutter-slurm-$(id -u)}"
CONF="$DIR/slurm.conf"

need() {
  local missing=()
  for exe in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v "$exe" > /dev/null 2>&1 || [ -x "/usr/sbin/$exe" ] || missing+=("$exe")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    echo "local-cluster: not installed: ${missing[*]} (Debian packages slurm-wlm and munge; bash tools/setup.sh)" >&2
    exit 6
  fi
}

# A free TCP port on 127.0.0.1 (the kernel picks one; a tiny race before the daemon binds it).
free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }

stop_daemon() {  # pid file, name
  local pidfile="$1" name="$2"
  [ -f "$pidfile" ] || return 0
  local pid
  pid="$(cat "$pidfile")"
  if kill -0 "$pid" 2> /dev/null; then
    kill -TERM "$pid" 2> /dev/null || true
    for _ in $(seq 1 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2> /dev/null; then
      echo "local-cluster: $name (pid $pid) did not stop in 10 s; killing it" >&2
      kill -KILL "$pid" 2> /dev/null || true
    fi
  fi
  rm -f "$pidfile"
}

wait_for() {  # description, seconds, command...
  local what="$1" limit="$2"
  shift 2
  for _ in $(seq 1 $((limit * 5))); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  echo "local-cluster: $what did not come up within $limit s" >&2
  return 1
}

fail_start() {
  echo "local-cluster: start failed; logs in $DIR:" >&2
  for f in "$DIR"/log/*.log; do [ -f "$f" ] && { echo "== $f" >&2; tail -n 30 "$f" >&2; }; done
  do_stop > /dev/null 2>&1 || true
  exit 1
}

do_start() {
  need
  if pid_alive "$DIR/run/slurmctld.pid"; then
    echo "local-cluster: already running in $DIR" >&2
    echo "export SLURM_CONF=$CONF"
    return 0
  fi
  rm -rf "$DIR"
  mkdir -p "$DIR"/{munge,log,run,spool/ctld,spool/d}
  chmod 700 "$DIR" "$DIR/munge"
  # munge: a fresh key and a socket of our own (the system's /etc/munge and /run/munge stay untouched).
  head -c 1024 /dev/urandom > "$DIR/munge/munge.key"
  chmod 400 "$DIR/munge/munge.key"
  local sock="$DIR/munge/munge.socket"
  munged --force --key-file="$DIR/munge/munge.key" --socket="$sock" --pid-file="$DIR/run/munged.pid" \
    --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/munged.seed" || fail_start
  wait_for "munged" 10 test -S "$sock" || fail_start

  local cpus mem_mb ctld_port d_port user
  cpus="$(nproc)"
  mem_mb="$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.9}' /proc/meminfo)"
  ctld_port="$(free_port)"
  d_port="$(free_port)"
  while [ "$d_port" = "$ctld_port" ]; do d_port="$(free_port)"; done
  user="$(id -un)"
  # The daemons bind to the address this machine's name resolves to (NoInAddrAny, NoCtldInAddrAny):
  # loopback only where that is 127.x (Debian's /etc/hosts default).
  local self_addr
  self_addr="$(getent ahostsv4 "$(hostname)" | awk 'NR == 1 {print $1}')"
  case "$self_addr" in
    127.*) ;;
    *) echo "local-cluster: warning: $(hostname) resolves to ${self_addr:-nothing}, not to a loopback address;" \
         "the daemons will listen there (only munge-authenticated requests with this cluster's own key are served)" >&2 ;;
  esac
  cat > "$CONF" << CONF
# Written by tools/slurm/local-cluster.sh: a one-node cluster on 127.0.0.1 (removed on stop).
ClusterName=declutter-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$DIR/spool/ctld
SlurmdSpoolDir=$DIR/spool/d
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# Pending batch jobs start on the scheduler's next pass (about 1 s), not up to 3 s later (the default).
SchedulerParameters=batch_sched_delay=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
SlurmdParameters=config_overrides
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=600
MaxArraySize=100001
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$CONF"
  slurmctld -f "$CONF" -i || fail_start
  wait_for "slurmctld" 20 scontrol ping || fail_start
  slurmd -f "$CONF" -N localhost || fail_start
  wait_for "slurmd (node localhost idle)" 30 bash -c "sinfo -h -N -o '%T' | grep -q idle" || fail_start
  echo "local-cluster: running in $DIR ($cpus CPUs, $mem_mb MB; ports $ctld_port, $d_port on 127.0.0.1)" >&2
  echo "export SLURM_CONF=$CONF"
}

do_stop() {
  if [ ! -d "$DIR" ]; then
    echo "local-cluster: nothing running ($DIR does not exist)" >&2
    return 0
  fi
  if [ -f "$CONF" ] && pid_alive "$DIR/run/slurmctld.pid"; then
    SLURM_CONF="$CONF" scancel --full --user="$(id -un)" 2> /dev/null || true
  fi
  stop_daemon "$DIR/run/slurmd.pid" slurmd
  stop_daemon "$DIR/run/slurmctld.pid" slurmctld
  stop_daemon "$DIR/run/munged.pid" munged
  rm -rf "$DIR"
  echo "local-cluster: stopped; $DIR removed" >&2
}

do_status() {
  if [ -f "$CONF" ] && pid_alive "$DIR/run/slurmctld.pid"; then
    SLURM_CONF="$CONF" sinfo
    SLURM_CONF="$CONF" squeue
  else
    echo "local-cluster: not running ($DIR)"
    return 1
  fi
}

case "${1:-}" in
  start) do_start ;;
  stop) do_stop ;;
  status) do_status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
