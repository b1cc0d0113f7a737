#!/usr/bin/env bash
# hedcut plan's job array on a real Slurm: a single-node cluster (Debian's slurm-wlm and
# munge) started here, as root, with its configuration, state, logs and munge key in a
# temporary folder, and stopped at the end. A task made to fail is named by join, and
# the command --resume prints reruns just it; the joined clip has every frame once with
# the input's timestamps and audio, and seams near the segments' own error. SKIP (exit
# 77), saying why, without a GPU, without Slurm or munge, when not root, or when the
# cluster does not come up.
set -u
HEDCUT=$1 MAKECLIP=$2 PROBE=$3 CLIPS=$4 OUT=$5
# shellcheck source=../video/common.sh
source "$(dirname "$0")/../video/common.sh"
skip() { echo "SKIP: $1"; exit 77; }
for p in slurmctld slurmd sbatch sinfo munged; do
  command -v "$p" >/dev/null || skip "$p not found (Debian's slurm-wlm and munge packages)"
done
[ "$(id -u)" = 0 ] || skip "starting a Slurm cluster needs root (slurmd runs each job as its user)"

# A short path: munge's socket name must fit a Unix socket's 108 bytes.
T=$(mktemp -d /tmp/hedcut-slurm.XXXXXX)
chmod 755 "$T"  # munged wants its socket's folder open to every user
stop_cluster() {
  for d in slurmd slurmctld munged; do
    [ -f "$T/$d.pid" ] && kill "$(cat "$T/$d.pid")" 2>/dev/null
  done
  sleep 1
  rm -rf "$T"
}
trap stop_cluster EXIT
mkdir -p "$T/state" "$T/spool" "$T/log"
head -c 1024 /dev/urandom >"$T/munge.key" && chmod 400 "$T/munge.key"
munged --key-file="$T/munge.key" --socket="$T/munge.socket" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munge.seed" || skip "munged does not start (see above)"
# The node by its own name, reached at the loopback address (a fresh machine's name may
# not resolve).
NODE=$(hostname -s)
cat >"$T/slurm.conf" <<CONF
ClusterName=hedcuttest
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=26817
SlurmdPort=26818
AuthType=auth/munge
AuthInfo=socket=$T/munge.socket
CredType=cred/munge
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
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=hedcut Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start: $(tail -2 "$T/log/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" -N "$NODE" || skip "slurmd does not start: $(tail -2 "$T/log/slurmd.log" 2>/dev/null)"
up=0
for _ in $(seq 1 60); do
  sinfo -h -o %t 2>/dev/null | grep -qx idle && { up=1; break; }
  sleep 0.5
done
[ $up = 1 ] || skip "the node did not come up: $(tail -2 "$T/log/slurmd.log" 2>/dev/null)"
echo "note: a single-node Slurm cluster is up ($(sinfo -h -o '%P %t %N'))"

"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/in.mp4" --width 192 --height 128 --frames 48 --dx 0.7 --dy 0.3 --audio >/dev/null
# The program the array runs: hedcut, except that task 1 fails the first time.
cat >"$OUT/flaky.sh" <<WRAP
#!/bin/sh
if [ "\$SLURM_ARRAY_TASK_ID" = 1 ] && [ ! -e "$OUT/failed-once" ]; then
  touch "$OUT/failed-once"; echo "task 1 made to fail" >&2; exit 1
fi
exec "$HEDCUT" "\$@"
WRAP
chmod +x "$OUT/flaky.sh"
"$HEDCUT" plan "$OUT/in.mp4" --segments 3 -o "$OUT/plan" --hedcut "$OUT/flaky.sh" -- --seed 3 --quiet >/dev/null 2>&1
M=$OUT/plan/manifest.json
timeout 600 sbatch --wait "$OUT/plan/hedcut.sbatch" >"$OUT/sbatch1.out" 2>&1; rc=$?
check "the job array runs; its failed task makes sbatch --wait fail (rc $rc)" bash -c "[ $rc != 0 ] && [ -e '$OUT/failed-once' ]"
check "each task logs beside the parts" bash -c "[ \$(ls '$OUT'/plan/parts/slurm-*.log | wc -l) = 3 ]"
"$HEDCUT" join "$M" -o "$OUT/joined.mp4" --resume >"$OUT/resume.out" 2>"$OUT/join1.err"; rc=$?
check "join names the failed task's part and writes nothing (rc $rc)" bash -c "[ $rc = 1 ] && grep -q 'part-00001.mp4: segment 1: missing' '$OUT/join1.err' && [ ! -e '$OUT/joined.mp4' ]"
check "join --resume prints the rerun of task 1 alone" grep -qx "sbatch --array=1 $OUT/plan/hedcut.sbatch" "$OUT/resume.out"
# That command, waited for.
read -r -a rerun <"$OUT/resume.out"
timeout 600 "${rerun[0]}" --wait "${rerun[@]:1}" >"$OUT/sbatch2.out" 2>&1; rc=$?
check "the rerun succeeds (rc $rc)" test $rc = 0
"$HEDCUT" join "$M" -o "$OUT/joined.mp4" 2>"$OUT/join2.err"; rc=$?
check "join: exit 0 (rc $rc)" test $rc = 0
jp=$(fact "$OUT/joined.mp4" pts) ip=$(fact "$OUT/in.mp4" pts)
check "joined: every frame once, the input's timestamps" bash -c "[ '$jp' = '$ip' ] && [ '$(fact "$OUT/joined.mp4" video_frames)' = 48 ]"
check "joined: the input's audio" bash -c "[ '$(fact "$OUT/joined.mp4" audio_codec)' = aac ] && [ '$(fact "$OUT/joined.mp4" audio_packets)' = '$(fact "$OUT/in.mp4" audio_packets)' ]"
"$HEDCUT" metrics "$OUT/in.mp4" "$OUT/joined.mp4" >"$OUT/metrics.json" 2>/dev/null
check "joined: the seams' warping error within 1.2 x the segments' median" \
  python3 "$(dirname "$0")/seams.py" "$M" "$OUT/metrics.json" 1.2
summary
