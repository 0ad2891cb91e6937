#!/bin/bash
# `labmm campaign submit` on a real Slurm: a private single-node cluster (munged, slurmctld,
# slurmd from Debian's slurm-wlm and munge, started here in the foreground as this user, in a
# temporary directory with its own state, spool, logs, pid files and free ports), then
#  1. a campaign of 9 short trials (the stand-in child) as a 3-task array plus the dependent
#     merge: the merged summary.json equals a local run of the same seed and trial count, field
#     for field (wall times and peak memory aside), and every trial's peak memory is recorded;
#  2. a second campaign whose task 1 is cancelled while it runs: the merge stays unrun (pending
#     on a dependency never satisfied), and a second submit sends only shard 1 and a new merge,
#     which completes and equals the local run;
#  3. with MaxArraySize lowered to 2 (scontrol reconfigure), the 3 shards go as two array jobs
#     (the second with index offset 2) and the merge equals the local run;
#  4. a chunk that sbatch refuses (an unknown partition) fails the submit with exit 1, naming
#     the chunk and quoting sbatch.
# Slurm that does not come up is a failure with the daemons' logs, never a skip. The daemons
# are ended by their PIDs on every exit (trap).
#
# usage: slurm_campaign_test.sh LABMM FAKE_CHILD JSON_TOOL
set -euo pipefail

LABMM=$1
FAKE=$2
JT=$3
START=$SECONDS
T=$(mktemp -d /tmp/labmm_slurm_test_XXXXXX)
chmod 755 "$T"  # munged wants its socket's directory reachable
PIDS=()
declare -A NAME_OF  # pid -> daemon, for the messages

say() { printf '[slurm test %3ds] %s\n' $((SECONDS - START)) "$*"; }

dump_logs() {
  local f
  for f in "$T"/log/* "$T"/munge/munged.log "$T"/camp*/slurm/logs/*; do
    [ -f "$f" ] || continue
    printf '\n===== %s (last 60 lines) =====\n' "$f"
    tail -n 60 "$f"
  done
}

fail() {
  say "FAIL: $*"
  exit 1
}

stop_pid() {  # SIGTERM, up to 10 s, then SIGKILL; only our own daemons, by PID
  local pid=$1 i
  kill -0 "$pid" 2>/dev/null || return 0
  kill "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; ++i)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

cleanup() {
  local rc=$?
  [ $rc -ne 0 ] && dump_logs >&2
  if [ -n "${SLURM_CONF:-}" ] && [ ${#PIDS[@]} -gt 1 ]; then
    # The jobs first (their slurmstepd processes are not the daemons' children).
    scancel --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 50; ++i)); do
      [ -z "$(squeue --noheader 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  local k
  for ((k = ${#PIDS[@]} - 1; k >= 0; --k)); do stop_pid "${PIDS[k]}"; done
  [ $rc -eq 0 ] && rm -rf "$T"
  [ $rc -ne 0 ] && echo "slurm test: left $T for inspection" >&2
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

for tool in munged slurmctld slurmd sbatch scontrol squeue scancel sinfo; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (toolchain/packages/test.txt: slurm-wlm, munge)"
done

# Two free TCP ports on loopback (nothing answers a connect).
free_port() {
  local p
  for ((p = $1; p < $1 + 200; ++p)); do
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      echo "$p"
      return 0
    fi
  done
  return 1
}
base=$((20000 + RANDOM % 20000))
CTLD_PORT=$(free_port "$base") || fail "no free port"
SLURMD_PORT=$(free_port $((CTLD_PORT + 1))) || fail "no free port"

mkdir -p "$T"/{state,spool,log,munge}
chmod 700 "$T/munge"

# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
chmod 755 "$T/munge"
MUNGE_SOCK=$T/munge/munge.sock
munged --foreground --force --socket="$MUNGE_SOCK" --key-file="$T/munge/munge.key" \
  --log-file="$T/munge/munged.log" --pid-file="$T/munge/munged.pid" \
  --seed-file="$T/munge/munged.seed" >"$T/log/munged.out" 2>&1 &
PIDS+=($!)
NAME_OF[$!]=munged
for ((i = 0; i < 50; ++i)); do [ -S "$MUNGE_SOCK" ] && break; sleep 0.1; done
[ -S "$MUNGE_SOCK" ] || fail "munged did not create its socket"

# slurm.conf for this machine as slurmd sees it (CPUs, sockets, cores, memory), no cgroups
# (proctrack/linuxproc, task/none: no systemd or cgroup delegation needed), no accounting.
HOST=$(hostname -s)
NODE_LINE=$(slurmd -C | head -n 1)
case "$NODE_LINE" in NodeName=*) ;; *) fail "slurmd -C printed '$NODE_LINE'" ;; esac
ME=$(id -un)
cat >"$T/slurm.conf" <<EOF
ClusterName=labmmtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=$ME
SlurmdUser=$ME
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCK
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
MinJobAge=600
KillWait=2
InactiveLimit=0
$NODE_LINE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf

slurmctld -D -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
PIDS+=($!)
NAME_OF[$!]=slurmctld
slurmd -D -f "$SLURM_CONF" >"$T/log/slurmd.out" 2>&1 &
PIDS+=($!)
NAME_OF[$!]=slurmd
state=""
for ((i = 0; i < 150; ++i)); do
  state=$(sinfo --noheader --format=%T 2>/dev/null || true)
  [ "$state" = idle ] && break
  for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null || fail "${NAME_OF[$pid]} (pid $pid) died"; done
  sleep 0.2
done
[ "$state" = idle ] || fail "the node is not idle after 30 s (sinfo: '$state')"
say "Slurm up: node $HOST, ports $CTLD_PORT/$SLURMD_PORT, MaxArraySize $(scontrol show config | awk '/^MaxArraySize/ {print $3}')"

# Waits (bounded) until job $1 is in state $2; fails on a final state other than it.
wait_state() {
  local job=$1 want=$2 limit=$3 s=""
  for ((i = 0; i < limit * 5; ++i)); do
    s=$(scontrol show job "$job" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
    [ "$s" = "$want" ] && return 0
    case "$s" in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY)
      fail "job $job ended $s, expected $want" ;;
    esac
    sleep 0.2
  done
  fail "job $job is '$s' after ${limit} s, expected $want"
}

submit() {  # submit OUTDIR SEED SLEEP_MS
  "$LABMM" campaign submit --trials 9 --seed "$2" --shards 3 --out "$1" --cpus-per-task 1 \
    --mem 300M --time 5 --max-running 3 --child-command "$FAKE" \
    --child-arg=--sleep-ms --child-arg="$3" --json
}

local_run() {  # local_run OUTDIR SEED
  "$LABMM" campaign --trials 9 --seed "$2" --jobs 2 --out "$1" --child-command "$FAKE" \
    --json >"$1.json" 2>"$1.err" || fail "the local campaign failed: $(cat "$1.err")"
}

# 1. Three tasks and the merge.
C1=$T/camp1
out=$(submit "$C1" 11 100) || fail "submit failed: $out"
[ "$("$JT" get "$C1/slurm/jobs.json" /array_jobs/0)" != "" ] || fail "no array job in $out"
MERGE1=$("$JT" get "$C1/slurm/jobs.json" /merge_job)
say "campaign 1 submitted: $out"
wait_state "$MERGE1" COMPLETED 120
local_run "$T/local11" 11
"$JT" same-summary "$C1/summary.json" "$T/local11/summary.json" ||
  fail "the merged summary differs from the local run's"
[ "$("$JT" get "$C1/summary.json" /trials)" = 9 ] || fail "the merged summary has not 9 trials"
rss=$("$JT" get "$C1/summary.json" /trial_peak_rss_mb_max)
awk -v r="$rss" 'BEGIN { exit !(r > 0) }' || fail "no peak memory recorded (trial_peak_rss_mb_max $rss)"
n_rss=$(grep -c '"peak_rss_mb":' "$C1/trials.jsonl" || true)
[ "$n_rss" = 9 ] || fail "peak_rss_mb in $n_rss of 9 merged records"
say "campaign 1: merged summary equals the local run's; trial peak RSS max $rss MiB"

# 2. Cancel task 1 while it runs: the merge must stay unrun; a second submit fixes it.
C2=$T/camp2
out=$(submit "$C2" 12 2000) || fail "submit failed: $out"
ARRAY2=$("$JT" get "$C2/slurm/jobs.json" /array_jobs/0)
MERGE2=$("$JT" get "$C2/slurm/jobs.json" /merge_job)
say "campaign 2 submitted: $out"
wait_state "${ARRAY2}_1" RUNNING 60
sleep 1
scancel "${ARRAY2}_1"
wait_state "${ARRAY2}_0" COMPLETED 90
wait_state "${ARRAY2}_2" COMPLETED 90
reason=""
for ((i = 0; i < 100; ++i)); do
  reason=$(scontrol show job "$MERGE2" | sed -n 's/.*Reason=\([A-Za-z_]*\).*/\1/p' | head -n 1)
  [ "$reason" = DependencyNeverSatisfied ] && break
  sleep 0.2
done
[ "$reason" = DependencyNeverSatisfied ] || fail "merge job $MERGE2: reason '$reason'"
wait_state "$MERGE2" PENDING 1
[ ! -e "$C2/summary.json" ] || fail "the merge ran although task 1 was cancelled"
say "campaign 2: task 1 cancelled, merge $MERGE2 pending ($reason), no summary"

out=$(submit "$C2" 12 100) || fail "resubmit failed: $out"
[ "$("$JT" get <(echo "$out") /submitted_shards)" = "[1]" ] || fail "resubmitted $out, want shard 1 only"
MERGE3=$("$JT" get "$C2/slurm/jobs.json" /merge_job)
say "campaign 2 resubmitted: $out"
wait_state "$MERGE3" COMPLETED 120
scontrol show job "$MERGE2" 2>/dev/null | grep -q 'JobState=CANCELLED' ||
  fail "the stale merge job $MERGE2 was not cancelled"
local_run "$T/local12" 12
"$JT" same-summary "$C2/summary.json" "$T/local12/summary.json" ||
  fail "the merged summary after the resubmission differs from the local run's"
out=$(submit "$C2" 12 100) || fail "third submit failed: $out"
[ "$("$JT" get <(echo "$out") /complete)" = true ] || fail "a complete campaign resubmitted: $out"
# 3. The array cap is on the index: with MaxArraySize 2 the 3 shards are two array jobs (indices
#    0-1, and 0 with offset 2), and the merge still equals the local run.
echo "MaxArraySize=2" >>"$SLURM_CONF"
scontrol reconfigure || fail "scontrol reconfigure failed"
for ((i = 0; i < 50; ++i)); do
  [ "$(scontrol show config | awk '/^MaxArraySize/ {print $3}')" = 2 ] && break
  sleep 0.2
done
[ "$(scontrol show config | awk '/^MaxArraySize/ {print $3}')" = 2 ] || fail "MaxArraySize is not 2"
C3=$T/camp3
out=$(submit "$C3" 11 100) || fail "submit failed: $out"
[ "$("$JT" get <(echo "$out") /array_jobs/1/offset)" = 2 ] || fail "no second chunk at offset 2: $out"
[ "$("$JT" get <(echo "$out") /array_jobs/1/array)" = "0%3" ] || fail "second chunk: $out"
MERGE4=$("$JT" get "$C3/slurm/jobs.json" /merge_job)
say "campaign 3 (MaxArraySize 2) submitted: $out"
wait_state "$MERGE4" COMPLETED 120
"$JT" same-summary "$C3/summary.json" "$T/local11/summary.json" ||
  fail "the merged summary of the chunked campaign differs from the local run's"

# 4. A chunk sbatch refuses (no such partition): exit 1 naming the chunk, with sbatch's words.
rc=0
"$LABMM" campaign submit --trials 9 --seed 13 --shards 3 --out "$T/camp4" --partition nosuch \
  --child-command "$FAKE" >"$T/camp4.out" 2>"$T/camp4.err" || rc=$?
[ $rc = 1 ] || fail "a refused chunk exited $rc: $(cat "$T/camp4.err")"
grep -q "chunk 0 .*refused by sbatch: .*nvalid partition" "$T/camp4.err" ||
  fail "the refusal does not name the chunk and sbatch's message: $(cat "$T/camp4.err")"
say "refused chunk: $(cat "$T/camp4.err")"
say "PASS in $((SECONDS - START)) s"
