#!/usr/bin/env bash
# cluster.sh start|stop|status [DIR] -- a throw-away single-node Slurm cluster on loopback, for the
# integration test of `umbibatch slurm` (tests/ops/test_ops_real.cpp) and for trying job arrays by hand.
#
#   start   installs slurmctld, slurmd, slurm-client and munge from Debian if missing (root only), writes a
#           one-node config under DIR (default /tmp/umbi-slurm), starts munged, slurmctld and slurmd as
#           background daemons and waits until the node is idle. Prints `export SLURM_CONF=DIR/slurm.conf`.
#   stop    cancels remaining jobs, stops exactly the daemons whose PIDs start recorded, removes DIR.
#   status  sinfo + squeue.
# Exit codes: 0 ok, 1 failure (logs shown), 3 Slurm cannot be installed here (the test then skips).
# Nothing is written to /etc/slurm or /etc/munge; clients find the cluster through SLURM_CONF.
# Knobs: UMBI_SLURM_CTLD_PORT (6917), UMBI_SLURM_SLURMD_PORT (6918), UMBI_SLURM_TIMEOUT (40 s).
# After Debian's reference recipe /work/shared/tools/slurm-single-node.sh (same config, start-only/stop-only).
set -euo pipefail

CMD=${1:-}
WORK=${2:-/tmp/umbi-slurm}
CTLD_PORT=${UMBI_SLURM_CTLD_PORT:-6917}
SLURMD_PORT=${UMBI_SLURM_SLURMD_PORT:-6918}
TIMEOUT=${UMBI_SLURM_TIMEOUT:-40}
HOST=$(hostname -s)
MUNGE_DIR=$WORK/munge
MUNGE_SOCK=$MUNGE_DIR/run/munge.socket.2
export SLURM_CONF=$WORK/slurm.conf

log() { printf '[cluster.sh %s] %s\n' "$(date +%T)" "$*" >&2; }
wait_for() {
  local t=$1; shift
  local end=$(( $(date +%s) + t ))
  until "$@" >/dev/null 2>&1; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.2
  done
}
alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }
stop_pidfile() {
  local f=$1 pid i
  [ -f "$f" ] || return 0
  pid=$(cat "$f")
  if alive "$pid"; then
    kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 1 50); do alive "$pid" || break; sleep 0.1; done
    alive "$pid" && kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}
dump_logs() {
  local f
  for f in "$WORK"/log/*.log "$WORK"/log/*.stderr "$MUNGE_DIR"/log/munged.log; do
    [ -f "$f" ] && { echo "----- tail $f" >&2; tail -n 20 "$f" >&2; }
  done
  return 0
}

install_if_missing() {
  local missing=0 b
  for b in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd /usr/bin/sbatch; do [ -x "$b" ] || missing=1; done
  [ "$missing" = 0 ] && return 0
  [ "$(id -u)" -eq 0 ] || { log "Slurm is not installed and we are not root"; exit 3; }
  command -v apt-get >/dev/null || { log "Slurm is not installed and there is no apt-get"; exit 3; }
  log "installing slurmctld slurmd slurm-client munge (Debian packages)"
  local own_policy=0
  # Keep the packages' postinst from starting system-wide services: we start our own instances.
  if [ ! -e /usr/sbin/policy-rc.d ]; then printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d; chmod 755 /usr/sbin/policy-rc.d; own_policy=1; fi
  local rc=0
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=120 install -y -qq --no-install-recommends \
    slurmctld slurmd slurm-client munge >/tmp/umbi-slurm-apt.log 2>&1 || rc=$?
  if [ "$rc" != 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=120 update -qq >/dev/null 2>&1 || true
    rc=0
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=120 install -y -qq --no-install-recommends \
      slurmctld slurmd slurm-client munge >/tmp/umbi-slurm-apt.log 2>&1 || rc=$?
  fi
  [ "$own_policy" = 1 ] && rm -f /usr/sbin/policy-rc.d
  if [ "$rc" != 0 ]; then tail -n 5 /tmp/umbi-slurm-apt.log >&2; log "apt-get install failed"; exit 3; fi
  getent passwd munge >/dev/null || { log "user munge missing after install"; exit 3; }
}

start() {
  [ "$(id -u)" -eq 0 ] || { log "must run as root (slurmd and munged need it)"; exit 3; }
  install_if_missing
  [ -e "$WORK" ] && { log "$WORK exists (a cluster already running? run: $0 stop $WORK)"; exit 1; }
  for p in "$CTLD_PORT" "$SLURMD_PORT"; do
    if command -v ss >/dev/null && ss -Hltn "sport = :$p" | grep -q .; then log "TCP port $p in use"; exit 1; fi
  done
  mkdir -p "$WORK"/{state,spool,log,run}
  mkdir -p "$MUNGE_DIR"/{etc,lib,log,run}
  chmod 755 "$WORK" "$MUNGE_DIR" "$MUNGE_DIR/run"
  chmod 700 "$MUNGE_DIR/etc" "$MUNGE_DIR/lib" "$MUNGE_DIR/log"
  if command -v mungekey >/dev/null; then mungekey --create --keyfile="$MUNGE_DIR/etc/munge.key"
  else dd if=/dev/urandom of="$MUNGE_DIR/etc/munge.key" bs=1024 count=1 status=none; fi
  chmod 600 "$MUNGE_DIR/etc/munge.key"
  chown -R munge:munge "$MUNGE_DIR"
  local mem
  mem=$(awk '/^MemTotal:/{printf "%d", $2/1024*0.5}' /proc/meminfo)
  cat >"$SLURM_CONF" <<CONF
# single-node test cluster written by tools/slurm/cluster.sh
ClusterName=umbi
SlurmctldHost=${HOST}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${CTLD_PORT}
SlurmdPort=${SLURMD_PORT}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=${MUNGE_SOCK}
StateSaveLocation=${WORK}/state
SlurmdSpoolDir=${WORK}/spool
SlurmctldPidFile=${WORK}/run/slurmctld.pid
SlurmdPidFile=${WORK}/run/slurmd.pid
SlurmctldLogFile=${WORK}/log/slurmctld.log
SlurmdLogFile=${WORK}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=300
NodeName=${HOST} NodeAddr=127.0.0.1 NodeHostname=${HOST} CPUs=$(nproc) RealMemory=${mem} State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  trap 'rc=$?; if [ $rc -ne 0 ]; then dump_logs; stop_all; fi' EXIT
  setsid setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged -F --socket="$MUNGE_SOCK" \
    --key-file="$MUNGE_DIR/etc/munge.key" --pid-file="$MUNGE_DIR/run/munged.pid" --seed-file="$MUNGE_DIR/lib/munged.seed" \
    --log-file="$MUNGE_DIR/log/munged.log" </dev/null >"$WORK/log/munged.stderr" 2>&1 &
  echo $! >"$WORK/run/munged.daemon"
  wait_for 20 sh -c "munge -n -S '$MUNGE_SOCK' | unmunge -S '$MUNGE_SOCK'" || { log "munged did not come up"; exit 1; }
  setsid /usr/sbin/slurmctld -D -f "$SLURM_CONF" </dev/null >"$WORK/log/slurmctld.stderr" 2>&1 &
  echo $! >"$WORK/run/slurmctld.daemon"
  wait_for "$TIMEOUT" sh -c 'scontrol ping | grep -q UP' || { log "slurmctld did not come up"; exit 1; }
  setsid /usr/sbin/slurmd -D -f "$SLURM_CONF" -N "$HOST" </dev/null >"$WORK/log/slurmd.stderr" 2>&1 &
  echo $! >"$WORK/run/slurmd.daemon"
  wait_for "$TIMEOUT" sh -c "sinfo -h -n '$HOST' -o %t | grep -qx idle" || { sinfo -N -l >&2 || true; log "node not idle"; exit 1; }
  trap - EXIT
  log "cluster up in $WORK"
  echo "export SLURM_CONF=$SLURM_CONF"
}

stop_all() {
  set +e
  if [ -f "$WORK/run/slurmctld.daemon" ] && alive "$(cat "$WORK/run/slurmctld.daemon")"; then
    scancel --quiet --full --user="$(id -un)" 2>/dev/null
    wait_for 10 sh -c '[ -z "$(squeue -h -o %i 2>/dev/null)" ]'
  fi
  stop_pidfile "$WORK/run/slurmd.daemon"
  stop_pidfile "$WORK/run/slurmctld.daemon"
  stop_pidfile "$WORK/run/munged.daemon"
  # Remove only a folder this script made (never whatever DIR happens to name).
  if [ -f "$WORK/slurm.conf" ] && grep -q "written by tools/slurm/cluster.sh" "$WORK/slurm.conf"; then rm -rf "$WORK"; fi
}

case "$CMD" in
  start) start ;;
  stop) stop_all; log "stopped" ;;
  status) sinfo; squeue ;;
  *) echo "usage: $0 start|stop|status [DIR]" >&2; exit 2 ;;
esac
