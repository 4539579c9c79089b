#!/usr/bin/env bash
# Proves the Slurm path of a sharded benchmark on this one machine.
#   scripts/slurm-selftest.sh [--stereovo PATH] [--shards N] [--keep]
#     --stereovo PATH  the stereovo binary (default $STEREOVO, else build/bin/stereovo); it must
#                      have `benchmark --shard`
#     --shards N       array tasks, 1 to 16 (default 2)
#     --keep           keep the temporary folder (configuration, logs, data, outputs)
# Installs slurm-wlm and munge when missing, writes a munge key and a one-node slurm.conf into a
# temporary folder, starts munged, slurmctld and slurmd there (no systemd, no cgroups), renders
# a small dataset with `stereovo synth`, submits `stereovo benchmark --shard K/N` as an array job
# and `stereovo benchmark --merge` as a job depending on it (afterok), then runs the same
# benchmark unsharded and checks that the submission files, benchmark.json (after dropping
# timing keys, if it has any) and the printed table are identical. The daemons it started are
# always stopped. Exit status: 0 identical, 1 a job failed or the outputs differ, 2 bad usage
# or a binary without --shard, 77 Slurm cannot run on this machine (the reason is printed).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

readonly exit_cannot_run=77
stereovo=${STEREOVO:-$root/build/bin/stereovo}
shards=2
keep=0
mode=ba
lengths=5,10     # metres: the synthetic drives are 15-35 m long, too short for KITTI's 100-800
job_timeout_s=900

usage_error() { echo "slurm-selftest: $*" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --stereovo)
      [[ $# -ge 2 ]] || usage_error "--stereovo needs a path"
      stereovo=$2; shift 2 ;;
    --shards)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ && "$2" -le 16 ]] ||
        usage_error "--shards needs an integer in 1..16"
      shards=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) usage_error "unknown option '$1' (see --help)" ;;
  esac
done

say() { echo "slurm-selftest: $*" >&2; }
fail() {
  say "FAILED: $*"
  [[ $keep -eq 1 ]] || say "(run with --keep to keep the logs and outputs)"
  exit 1
}
# Prints the last lines of a log file, then fails with the message.
fail_with_log() {
  local log=$1
  shift
  if [[ -s "$log" ]]; then say "--- last lines of $log"; tail -n 15 "$log" >&2; fi
  fail "$@"
}

[[ -x "$stereovo" ]] || usage_error "no stereovo binary at '$stereovo' (build it or pass --stereovo)"
stereovo=$(cd "$(dirname "$stereovo")" && pwd)/$(basename "$stereovo")
if ! "$stereovo" benchmark --help 2>&1 | grep -q -- '--shard'; then
  usage_error "$stereovo has no 'benchmark --shard' (build a tree that has it)"
fi

# Packages, as scripts/setup.sh does: only the missing ones, with sudo when not root.
packages=(slurm-wlm munge jq)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -gt 0 ]]; then
  say "installing ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || usage_error "need root or sudo to install: ${missing[*]}"
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The daemons run as the invoking user; Slurm needs root to start jobs as that user otherwise.
[[ $(id -u) -eq 0 ]] || { say "cannot run here: slurmd must run as root"; exit $exit_cannot_run; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/slurm-selftest.XXXXXX")
chmod 0700 "$tmp"
mkdir -p "$tmp"/{munge,state,spool,log,data,out}
# Every step runs this copy, so a rebuild of the tree while the test runs cannot mix two builds.
cp "$stereovo" "$tmp/stereovo"
say "testing $stereovo (copied to $tmp/stereovo)"
stereovo=$tmp/stereovo
conf=$tmp/slurm.conf
export SLURM_CONF=$conf
daemon_pids=()   # munged, slurmctld, slurmd, in start order

cleanup() {
  local status=$?
  trap - EXIT INT TERM
  if [[ ${#daemon_pids[@]} -ge 2 ]]; then
    scancel --quiet --full "--user=$(id -un)" 2>/dev/null || true
  fi
  # Job steps are detached from slurmd: end those of this cluster (found by their SLURM_CONF).
  local pid
  for pid in $(pgrep -x slurmstepd 2>/dev/null || true); do
    if { tr '\0' '\n' <"/proc/$pid/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$conf"; then
      kill "$pid" 2>/dev/null || true
    fi
  done
  local i
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do   # slurmd, slurmctld, munged
    pid=${daemon_pids[i]}
    kill "$pid" 2>/dev/null || continue
    local waited=0
    while kill -0 "$pid" 2>/dev/null && [[ $waited -lt 50 ]]; do sleep 0.1; waited=$((waited + 1)); done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  if [[ $keep -eq 1 ]]; then
    say "kept $tmp"
  else
    rm -rf "$tmp"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Last lines of a daemon's logs, for a failure message.
show_logs() {
  local name=$1 f
  for f in "$tmp/log/$name.log" "$tmp/log/$name.stdout"; do
    [[ -s "$f" ]] || continue
    say "--- last lines of $f"
    tail -n 15 "$f" >&2
  done
}
# A daemon that died or never became ready: Slurm cannot run here, and the log says why.
cannot_run() {
  local name=$1 why=$2
  say "cannot run here: $name $why"
  show_logs "$name"
  local reason
  # The last error line, less the ones every start here logs (PMIx absent, no saved state yet).
  reason=$(grep -hiE 'error|fatal' "$tmp/log/$name.log" "$tmp/log/$name.stdout" 2>/dev/null |
           grep -viE 'pmix|MPI: Cannot create context|state file|NOTE: Trying backup' |
           tail -n 1 || true)
  [[ -z "$reason" ]] || say "reason: $reason"
  exit $exit_cannot_run
}
# Waits up to $2 seconds for the command "${@:3}" to succeed while daemon $1 stays alive.
wait_for() {
  local name=$1 seconds=$2 pid=${daemon_pids[${#daemon_pids[@]} - 1]}
  shift 2
  local tries=$((seconds * 5))
  while ! "$@" >/dev/null 2>&1; do
    kill -0 "$pid" 2>/dev/null || cannot_run "$name" "exited at start-up"
    tries=$((tries - 1))
    [[ $tries -gt 0 ]] || cannot_run "$name" "did not become ready in ${seconds}s"
    sleep 0.2
  done
}
# A TCP port on 127.0.0.1 that nothing listens on, from $1 upwards.
free_port() {
  local port=$1
  while ss -Htln "sport = :$port" 2>/dev/null | grep -q .; do port=$((port + 1)); done
  echo "$port"
}

# munged with its own key and socket.
mungekey --create --keyfile="$tmp/munge/munge.key" 2>/dev/null ||
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged -F --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >"$tmp/log/munged.stdout" 2>&1 &
daemon_pids+=($!)
munge_roundtrip() { munge -n -S "$socket" | unmunge -S "$socket"; }
wait_for munged 20 munge_roundtrip

# One node, this machine, as `slurmd -C` sees it (so its CPUs and memory match the config).
node=$(hostname -s)
node_hw=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
ctld_port=$(free_port 26817)
slurmd_port=$(free_port $((ctld_port + 1)))
cat >"$conf" <<EOF
ClusterName=selftest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/state/slurmctld.pid
SlurmdPidFile=$tmp/spool/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
DependencyParameters=kill_invalid_depend
MinJobAge=3600
MailProg=/bin/true
NodeName=$node NodeAddr=127.0.0.1 $node_hw State=UNKNOWN
PartitionName=selftest Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$conf" >"$tmp/log/slurmctld.stdout" 2>&1 &
daemon_pids+=($!)
wait_for slurmctld 30 scontrol ping
slurmd -D -f "$conf" -N "$node" >"$tmp/log/slurmd.stdout" 2>&1 &
daemon_pids+=($!)
node_idle() { [[ $(sinfo -h -n "$node" -o '%t') == idle ]]; }
wait_for slurmd 60 node_idle
say "Slurm $(sinfo -V | cut -d' ' -f2) up: node $node ($node_hw), ports $ctld_port/$slurmd_port"

# A small dataset root: frame counts differ so the partition has something to balance.
seq_count=$((shards > 3 ? shards : 3))
names=()
for ((i = 0; i < seq_count; i++)); do
  name=$(printf '%02d' "$i")
  names+=("$name")
  "$stereovo" synth --output "$tmp/data" --frames $((20 + 8 * (i % 3))) --seed $((i + 1)) \
    --name "$name" >"$tmp/log/synth-$name.txt" 2>&1 ||
    fail_with_log "$tmp/log/synth-$name.txt" "stereovo synth failed"
done
sequences=$(IFS=,; echo "${names[*]}")
say "rendered sequences $sequences into $tmp/data"

# The array job and the merge job, as docs/cluster.md shows them.
q() { printf '%q' "$1"; }
cat >"$tmp/shard.sbatch" <<EOF
#!/bin/bash
#SBATCH --job-name=stereovo-shard
#SBATCH --array=0-$((shards - 1))
#SBATCH --cpus-per-task=1
#SBATCH --output=$(q "$tmp/log")/shard-%a.out
#SBATCH --error=$(q "$tmp/log")/shard-%a.err
set -euo pipefail
exec $(q "$stereovo") benchmark --dataset $(q "$tmp/data") --sequences $sequences --mode $mode \\
  --lengths $lengths --shard \$((SLURM_ARRAY_TASK_ID + 1))/$shards --out $(q "$tmp/out")/shard-\$SLURM_ARRAY_TASK_ID
EOF
shard_dirs=()
for ((i = 0; i < shards; i++)); do shard_dirs+=("$tmp/out/shard-$i"); done
merge_list=$(IFS=,; echo "${shard_dirs[*]}")
cat >"$tmp/merge.sbatch" <<EOF
#!/bin/bash
#SBATCH --job-name=stereovo-merge
#SBATCH --output=$(q "$tmp/log")/merge.out
#SBATCH --error=$(q "$tmp/log")/merge.err
set -euo pipefail
exec $(q "$stereovo") benchmark --merge $(q "$merge_list") --out $(q "$tmp/out")/merged
EOF

array_job=$(sbatch --parsable "$tmp/shard.sbatch")
merge_job=$(sbatch --parsable "--dependency=afterok:$array_job" "$tmp/merge.sbatch")
say "submitted array job $array_job (tasks 0-$((shards - 1))) and merge job $merge_job (afterok)"

# Wait until neither job is queued or running, then read their final states.
deadline=$((SECONDS + job_timeout_s))
while [[ -n "$(squeue -h -j "$array_job,$merge_job" -o %i 2>/dev/null)" ]]; do
  kill -0 "${daemon_pids[1]}" 2>/dev/null || cannot_run slurmctld "exited while jobs ran"
  kill -0 "${daemon_pids[2]}" 2>/dev/null || cannot_run slurmd "exited while jobs ran"
  [[ $SECONDS -lt $deadline ]] || fail "jobs still queued after ${job_timeout_s}s: $(squeue -h)"
  sleep 1
done
job_states() {   # "JOB STATE EXITCODE" per job, JOB as 12_0 for an array task
  local line id state code
  while IFS= read -r line; do
    id=unknown
    if [[ $line =~ ^JobId=([0-9]+) ]]; then id=${BASH_REMATCH[1]}; fi
    if [[ $line =~ ArrayJobId=([0-9]+)\ ArrayTaskId=([0-9]+) ]]; then
      id=${BASH_REMATCH[1]}_${BASH_REMATCH[2]}
    fi
    state=unknown; code=unknown
    if [[ $line =~ \ JobState=([A-Z_]+) ]]; then state=${BASH_REMATCH[1]}; fi
    if [[ $line =~ \ ExitCode=([0-9]+:[0-9]+) ]]; then code=${BASH_REMATCH[1]}; fi
    echo "$id $state $code"
  done < <(scontrol show job -o "$1")
}
states=$(job_states "$array_job"; job_states "$merge_job")
bad_jobs=()
while read -r id state code; do
  say "job $id $state exit $code"
  [[ "$state" == COMPLETED && "$code" == 0:0 ]] || bad_jobs+=("$id $state (exit $code)")
done <<<"$states"
if [[ ${#bad_jobs[@]} -gt 0 ]]; then
  for f in "$tmp"/log/shard-*.err "$tmp/log/merge.err"; do
    if [[ -s "$f" ]]; then say "--- $f"; tail -n 10 "$f" >&2; fi
  done
  fail "jobs did not complete: ${bad_jobs[*]}"
fi

# The same benchmark, unsharded, here.
"$stereovo" benchmark --dataset "$tmp/data" --sequences "$sequences" --mode "$mode" \
  --lengths "$lengths" --out "$tmp/out/local" >"$tmp/log/local.out" 2>"$tmp/log/local.err" ||
  fail_with_log "$tmp/log/local.err" "the unsharded benchmark failed"

# Each submission file: written by exactly one shard, byte-identical to the unsharded one.
for name in "${names[@]}"; do
  found=()
  for d in "${shard_dirs[@]}"; do [[ -f "$d/$name.txt" ]] && found+=("$d/$name.txt"); done
  [[ ${#found[@]} -eq 1 ]] || fail "sequence $name written by ${#found[@]} shards, not 1"
  cmp "${found[0]}" "$tmp/out/local/$name.txt" ||
    fail "$name.txt of the shard differs from the unsharded run"
  if [[ -f "$tmp/out/merged/$name.txt" ]]; then
    cmp "$tmp/out/merged/$name.txt" "$tmp/out/local/$name.txt" ||
      fail "$name.txt of the merge differs from the unsharded run"
  fi
  say "$name.txt identical (shard $(basename "$(dirname "${found[0]}")"))"
done

# benchmark.json: byte-identical, or identical once timing keys are dropped.
merged_json=$tmp/out/merged/benchmark.json
local_json=$tmp/out/local/benchmark.json
[[ -f "$merged_json" ]] || fail "the merge wrote no benchmark.json"
if cmp -s "$merged_json" "$local_json"; then
  say "benchmark.json byte-identical"
else
  drop_timing='walk(if type == "object" then with_entries(select(.key | test("time|second|fps|wall|elapsed|duration"; "i") | not)) else . end)'
  if cmp -s <(jq -S "$drop_timing" "$merged_json") <(jq -S "$drop_timing" "$local_json"); then
    say "benchmark.json identical after dropping timing keys"
  else
    diff <(jq -S "$drop_timing" "$merged_json") <(jq -S "$drop_timing" "$local_json") >&2 || true
    fail "benchmark.json of the merge differs from the unsharded run"
  fi
fi
# The printed table: the merge job's stdout against the unsharded run's.
cmp -s "$tmp/log/merge.out" "$tmp/log/local.out" ||
  { diff "$tmp/log/merge.out" "$tmp/log/local.out" >&2 || true; fail "the merge's table differs"; }
say "table identical:"
cat "$tmp/log/merge.out" >&2
say "PASSED: $shards shards on Slurm equal the unsharded run ($SECONDS s)"
