# A single-node Slurm for tests, sourced by tests/cli/*.sh after tests/support/cli.sh (it uses
# $tmp). slurm_start (not in a subshell: it exports SLURM_CONF) starts munged, slurmctld and
# slurmd as root with everything (config, key, state, pid files, logs, random ports) in
# $tmp/slurm-daemons, and returns 1 (printing why) if it cannot: not root, no packages, or the
# node not up within a minute. slurm_stop stops the three daemons by their pids.
slurm_dir=""
slurm_stop() {
  [ -n "$slurm_dir" ] || return 0
  local f pid
  for f in slurmd.pid slurmctld.pid munged.pid; do
    [ -s "$slurm_dir/$f" ] || continue
    pid=$(cat "$slurm_dir/$f")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
  slurm_dir=""
}

slurm_start() {
  if [ "$(id -u)" -ne 0 ]; then echo "slurm: not root"; return 1; fi
  local b
  for b in munged slurmctld slurmd sbatch squeue; do
    if ! PATH="$PATH:/usr/sbin" command -v "$b" >/dev/null; then
      echo "slurm: $b not installed (scripts/setup.sh installs slurm-wlm and munge)"; return 1
    fi
  done
  slurm_dir="$tmp/slurm-daemons"
  mkdir -p "$slurm_dir/state" "$slurm_dir/spool"
  chmod 700 "$slurm_dir"
  dd if=/dev/urandom of="$slurm_dir/munge.key" bs=1024 count=1 status=none
  chmod 600 "$slurm_dir/munge.key"
  /usr/sbin/munged --force --key-file="$slurm_dir/munge.key" --socket="$slurm_dir/munge.sock" \
    --pid-file="$slurm_dir/munged.pid" --log-file="$slurm_dir/munged.log" \
    --seed-file="$slurm_dir/munge.seed" 2>"$slurm_dir/munged.err" ||
    { echo "slurm: munged did not start: $(cat "$slurm_dir/munged.err")"; return 1; }
  local host port cpus
  host=$(hostname -s)
  port=$((20000 + RANDOM % 20000))
  cpus=$(nproc)
  cat >"$slurm_dir/slurm.conf" <<EOF
ClusterName=mocca-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$slurm_dir/munge.sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$slurm_dir/state
SlurmdSpoolDir=$slurm_dir/spool
SlurmctldPidFile=$slurm_dir/slurmctld.pid
SlurmdPidFile=$slurm_dir/slurmd.pid
SlurmctldLogFile=$slurm_dir/slurmctld.log
SlurmdLogFile=$slurm_dir/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$slurm_dir/slurm.conf"
  /usr/sbin/slurmctld -c -f "$SLURM_CONF" || { echo "slurm: slurmctld did not start"; return 1; }
  /usr/sbin/slurmd -f "$SLURM_CONF" || { echo "slurm: slurmd did not start"; return 1; }
  for _ in $(seq 60); do
    if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then return 0; fi
    sleep 1
  done
  echo "slurm: the node did not come up in 60 s: $(sinfo -h 2>&1 | head -3)"
  tail -5 "$slurm_dir/slurmctld.log" "$slurm_dir/slurmd.log" 2>/dev/null
  return 1
}
