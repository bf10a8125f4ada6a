#!/usr/bin/env bash
# scripts/slurm-local.sh start|stop|status: a one-machine Slurm cluster, for trying
# `lookdev farm` and for its test (app/tests/farm.rs).
#
#   start    munged, slurmctld and slurmd on this machine, with a config, a munge key,
#            state, spool and logs of their own under $LOOKDEV_SLURM_DIR (default
#            ${TMPDIR:-/tmp}/lookdev-slurm): nothing of /etc/slurm or /etc/munge is used or
#            changed. It waits until the node is idle (well under a minute) and prints the
#            one line the Slurm commands need: export SLURM_CONF=DIR/slurm.conf
#   stop     cancels the cluster's jobs, then stops the three daemons by the PIDs it
#            started them with (DIR/pids/*.pid, each checked to still be that daemon);
#            never by name. Its folder stays (the logs, the state: job ids go on counting).
#   status   which of the three daemons run, and sinfo's line for the node.
#
# Needs root (SlurmUser=root, munged is started as the munge user) and Debian's packages
# slurmctld slurmd slurm-client munge (scripts/setup-machine.sh's `setup_machine test`
# installs them). Settings: proctrack/linuxproc, task/none, no accounting, one partition
# `local` with the node's CPUs and memory as `slurmd -C` reports them. Ports: slurmctld
# on $LOOKDEV_SLURM_PORT (default 16817), slurmd on $LOOKDEV_SLURMD_PORT (default the next),
# so that it does not meet a real Slurm on the same machine.

set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin" # the daemons live there, outside some users' PATH

DIR="${LOOKDEV_SLURM_DIR:-${TMPDIR:-/tmp}/lookdev-slurm}"
CTLD_PORT="${LOOKDEV_SLURM_PORT:-16817}"
SLURMD_PORT="${LOOKDEV_SLURMD_PORT:-$((CTLD_PORT + 1))}"
CONF="$DIR/slurm.conf"
DAEMONS=(slurmd slurmctld munged)

say() { echo "slurm-local: $*" >&2; }

# The PID of a daemon this script started, when that process still runs as that daemon.
running_pid() {
  local file="$DIR/pids/$1.pid" pid
  [ -f "$file" ] || return 1
  pid="$(cat "$file")"
  [ -n "$pid" ] && [ -d "/proc/$pid" ] || return 1
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$1" ] || return 1
  echo "$pid"
}

check_machine() {
  if [ "$(id -u)" != 0 ]; then
    say "run it as root: the cluster's SlurmUser is root and munged starts as the munge user"
    exit 1
  fi
  local missing=()
  command -v munged >/dev/null 2>&1 || missing+=(munge)
  command -v slurmctld >/dev/null 2>&1 || missing+=(slurmctld)
  command -v slurmd >/dev/null 2>&1 || missing+=(slurmd)
  command -v sbatch >/dev/null 2>&1 || missing+=(slurm-client)
  if [ ${#missing[@]} -gt 0 ]; then
    say "missing ${missing[*]}; install them with: apt-get install -y slurmctld slurmd slurm-client munge"
    exit 1
  fi
  id munge >/dev/null 2>&1 || { say "there is no munge user: reinstall the munge package"; exit 1; }
}

# munged as the munge user, with its own key, socket, seed, log and PID.
start_munge() {
  local m="$DIR/munge"
  mkdir -p "$m"
  chown munge:munge "$m"
  chmod 0755 "$m"
  if [ ! -s "$m/munge.key" ]; then
    dd if=/dev/urandom of="$m/munge.key" bs=1024 count=1 status=none
  fi
  chown munge:munge "$m/munge.key"
  chmod 0400 "$m/munge.key"
  # setsid, setpriv and munged each exec the next: $! is munged's own PID.
  setsid setpriv --reuid=munge --regid=munge --init-groups \
    munged --foreground --socket="$m/munge.socket.2" --key-file="$m/munge.key" \
    --pid-file="$m/munged.pid" --log-file="$m/munged.log" --seed-file="$m/munged.seed" \
    </dev/null >>"$DIR/log/munged.out" 2>&1 &
  local pid=$! i
  echo "$pid" >"$DIR/pids/munged.pid"
  for i in $(seq 50); do
    [ -S "$m/munge.socket.2" ] && return 0
    [ -d "/proc/$pid" ] || break # (its name is setsid's or setpriv's until they exec)
    sleep 0.1
  done
  say "munged did not start; its log: $(tail -n 3 "$DIR/log/munged.out" "$m/munged.log" 2>/dev/null | tr '\n' ' ')"
  exit 1
}

write_config() {
  local host node
  host="$(hostname -s)"
  # "NodeName=vm CPUs=2 Boards=1 ... RealMemory=24102" (and UpTime on its own line).
  node="$(slurmd -C 2>/dev/null | head -n 1 | sed -e 's/^NodeName=[^ ]* *//')"
  if ! grep -q 'CPUs=' <<<"$node"; then
    node="CPUs=$(nproc) RealMemory=$(free -m | awk '/^Mem:/ {print $2}')"
  fi
  cat >"$CONF" <<EOF
# Written by scripts/slurm-local.sh: a one-machine cluster for lookdev farm.
ClusterName=lookdev-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket.2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 $node State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

start_daemon() {
  local name="$1"
  shift
  setsid "$name" -D -f "$CONF" "$@" </dev/null >>"$DIR/log/$name.out" 2>&1 &
  echo $! >"$DIR/pids/$name.pid"
}

wait_idle() {
  local i state
  for i in $(seq 120); do
    state="$(SLURM_CONF="$CONF" sinfo --noheader --format=%T 2>/dev/null | head -n 1 || true)"
    case "$state" in
      idle* | mixed* | allocated*) return 0 ;;
    esac
    for name in slurmctld slurmd; do
      if [ ! -d "/proc/$(cat "$DIR/pids/$name.pid")" ]; then
        say "$name stopped at start; its log: $(tail -n 5 "$DIR/log/$name.out" "$DIR/log/$name.log" 2>/dev/null | tr '\n' ' ')"
        stop
        exit 1
      fi
    done
    sleep 0.5
  done
  say "the node did not come up within 60 s (sinfo: ${state:-nothing}); logs in $DIR/log"
  stop
  exit 1
}

start() {
  check_machine
  if running_pid slurmctld >/dev/null; then
    say "already running (config $CONF)"
    echo "export SLURM_CONF=$CONF"
    return 0
  fi
  mkdir -p "$DIR"/{state,spool,log,run,pids}
  chmod 0755 "$DIR"
  running_pid munged >/dev/null || start_munge
  write_config
  start_daemon slurmctld
  start_daemon slurmd
  wait_idle
  say "a one-machine cluster runs (partition local, node $(hostname -s)); config $CONF"
  echo "export SLURM_CONF=$CONF"
}

stop() {
  # The cluster's own jobs first, so that no job step outlives its slurmd.
  if running_pid slurmctld >/dev/null; then
    local jobs
    jobs="$(SLURM_CONF="$CONF" squeue --noheader --format=%F 2>/dev/null | sort -u | tr '\n' ' ' || true)"
    if [ -n "${jobs// /}" ]; then
      # shellcheck disable=SC2086
      SLURM_CONF="$CONF" scancel $jobs 2>/dev/null || true
      local i
      for i in $(seq 20); do
        [ -z "$(SLURM_CONF="$CONF" squeue --noheader --format=%F 2>/dev/null || true)" ] && break
        sleep 0.5
      done
    fi
  fi
  # Then the daemons, all at once (each takes a second or two to exit).
  local name pid i pids=()
  for name in "${DAEMONS[@]}"; do
    if pid="$(running_pid "$name")"; then
      kill -TERM "$pid" 2>/dev/null || true
      pids+=("$name:$pid")
    fi
    rm -f "$DIR/pids/$name.pid"
  done
  for i in $(seq 100); do
    local left=0 entry
    for entry in "${pids[@]}"; do
      [ -d "/proc/${entry#*:}" ] && left=1
    done
    [ "$left" = 0 ] && break
    sleep 0.1
  done
  for entry in "${pids[@]}"; do
    if [ -d "/proc/${entry#*:}" ]; then
      say "${entry%%:*} (PID ${entry#*:}) did not stop in 10 s: killing it"
      kill -KILL "${entry#*:}" 2>/dev/null || true
    fi
  done
  say "stopped (logs and state stay in $DIR)"
}

status() {
  local name pid up=0
  for name in munged slurmctld slurmd; do
    if pid="$(running_pid "$name")"; then
      echo "$name: running (PID $pid)"
      up=$((up + 1))
    else
      echo "$name: not running"
    fi
  done
  if [ "$up" -gt 0 ] && [ -f "$CONF" ]; then
    SLURM_CONF="$CONF" sinfo --noheader --Node --format="node %N: %T, %c CPUs, %m MB" 2>&1 || true
    echo "export SLURM_CONF=$CONF"
  fi
  [ "$up" = 3 ]
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *)
    echo "usage: $0 start|stop|status  (a one-machine Slurm cluster under \$LOOKDEV_SLURM_DIR)" >&2
    exit 2
    ;;
esac
