#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine (Debian's slurm-wlm and munge: munged,
# slurmctld and slurmd on localhost, with a generated key and slurm.conf in a temporary
# directory) renders a frame in 4 parts through tools/slurm/submit_render.sh. One task
# fails on its first run; the merge then waits on a failed array, and running the script
# again resubmits that task alone and a new merge. The merged frame must equal a
# single-machine render bit for bit (idiff). The daemons are shut down on every exit.
#
# Exit 77 (ctest's SKIP_RETURN_CODE) with a message when the packages are missing and
# cannot be installed (installing needs root and apt), or the daemons do not start.
# Usage: slurm_cluster_test.sh TRIPLA SOURCE_DIR
set -u
tripla=$1
source_dir=$2
skip_code=77
skip() { echo "SKIP: $*"; exit $skip_code; }
failures=0
checks=0
check() {  # check <description> <command...>
    checks=$((checks + 1))
    if ! "${@:2}"; then echo "FAIL: $1"; failures=$((failures + 1)); fi
}

# Bounded waits: a scheduling pass every few seconds and renders of well under a second,
# so a minute is ample; 300 s leaves room for a loaded CI machine.
wait_s=300

# --- Packages -----------------------------------------------------------------------------
tools=(munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo idiff python3)
have_tools() { for t in "${tools[@]}"; do command -v "$t" >/dev/null || return 1; done; }
if ! have_tools; then
    [ "$(id -u)" -eq 0 ] || skip "slurm-wlm or munge is not installed and installing it needs root"
    command -v apt-get >/dev/null || skip "slurm-wlm or munge is not installed and there is no apt-get"
    echo "installing slurm-wlm and munge (Debian packages)"
    # Keep the packages from starting their system services: this test runs its own daemons.
    policy=/usr/sbin/policy-rc.d
    made_policy=0
    if [ ! -e "$policy" ]; then printf '#!/bin/sh\nexit 101\n' >"$policy" && chmod +x "$policy" && made_policy=1; fi
    install() { DEBIAN_FRONTEND=noninteractive timeout 900 apt-get install -y -q --no-install-recommends \
        slurm-wlm munge openimageio-tools python3 >"${TMPDIR:-/tmp}/tripla-slurm-apt.log" 2>&1; }
    install || { timeout 600 apt-get update -q >/dev/null 2>&1; install; } || true
    [ "$made_policy" -eq 1 ] && rm -f "$policy"
    have_tools || skip "could not install slurm-wlm and munge: $(tail -n 3 "${TMPDIR:-/tmp}/tripla-slurm-apt.log" 2>/dev/null)"
fi
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs"

# --- A cluster in a temporary directory ---------------------------------------------------
work=$(mktemp -d /tmp/tripla-slurm.XXXXXX)
chmod 755 "$work"
export SLURM_CONF=$work/slurm.conf
cleanup() {
    # Jobs first, then the daemons, each by the pid it wrote; then anything still up.
    [ -e "$work/slurmctld.pid" ] && scancel --quiet --user=root >/dev/null 2>&1
    [ -e "$work/slurmctld.pid" ] && timeout 20 scontrol shutdown >/dev/null 2>&1
    # `scontrol shutdown` stops the two Slurm daemons; munged has no such command, so it gets
    # SIGTERM at once instead of after a 10 s wait.
    for pidfile in slurmd.pid slurmctld.pid munge/munged.pid; do
        [ -s "$work/$pidfile" ] || continue
        pid=$(cat "$work/$pidfile")
        [ "$pidfile" = munge/munged.pid ] && kill "$pid" 2>/dev/null
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        kill -0 "$pid" 2>/dev/null && kill "$pid" 2>/dev/null
    done
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$work/munge" "$work/state" "$work/spool"
chmod 700 "$work/munge"
if ! mungekey -c -k "$work/munge/munge.key" >/dev/null 2>&1; then
    head -c 1024 /dev/urandom >"$work/munge/munge.key"
fi
chmod 600 "$work/munge/munge.key"
socket=$work/munge/munge.sock
munged -f --socket="$socket" --key-file="$work/munge/munge.key" --log-file="$work/munge/munged.log" \
    --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" ||
    skip "munged did not start: $(tail -n 3 "$work/munge/munged.log" 2>/dev/null)"

# Two free ports on localhost (the kernel picks them), so the test never meets a running Slurm.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(uname -n)
node=${node%%.*}  # slurmd's own name for the node: the short host name
cpus=$(nproc)
cat >"$SLURM_CONF" <<EOF
ClusterName=tripla-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
# No cgroups, accounting or MPI: a container has none of them set up.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
# A scheduling pass every second (the default is 60 s), so that a dependency that can never
# be satisfied and a finished array are seen at once.
SchedulerParameters=sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
InactiveLimit=0
MinJobAge=600
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -i || skip "slurmctld did not start: $(tail -n 3 "$work/slurmctld.log" 2>/dev/null)"
slurmd || skip "slurmd did not start: $(tail -n 3 "$work/slurmd.log" 2>/dev/null)"
up=0
for _ in $(seq 60); do
    state=$(sinfo -h -n "$node" -o %T 2>/dev/null)
    [ "$state" = idle ] && { up=1; break; }
    sleep 0.5
done
[ "$up" -eq 1 ] || skip "the node did not come up (state '${state:-none}'): $(tail -n 3 "$work/slurmd.log" 2>/dev/null)"
echo "cluster up: $node, $cpus CPUs, slurmctld on port $ctld_port"

# --- The render ---------------------------------------------------------------------------
scene=$source_dir/scenes/cornell-box.gltf
opts=(--width 96 --height 72 --spp 16 --seed 5)
shared=$work/shared
start=$(date +%s)
"$tripla" "$scene" -o "$work/single.exr" "${opts[@]}" 2>"$work/single.log" || { cat "$work/single.log"; exit 1; }

# A tripla that fails the third band (rows 36-54) on its first run, as a node might.
cat >"$work/flaky_tripla.sh" <<EOF
#!/usr/bin/env bash
for a in "\$@"; do
    if [ "\$a" = 0,36,96,54 ] && [ ! -e "$work/failed-once" ]; then
        touch "$work/failed-once"
        echo "flaky_tripla: failing this part once" >&2
        exit 1
    fi
done
exec "$tripla" "\$@"
EOF
chmod +x "$work/flaky_tripla.sh"
submit=("$source_dir/tools/slurm/submit_render.sh" --dir "$shared" --parts 4 --cpus 1 --tripla "$work/flaky_tripla.sh"
        "$scene" -- "${opts[@]}")

"${submit[@]}" >"$work/submit1.log" 2>&1 || { cat "$work/submit1.log"; exit 1; }
cat "$work/submit1.log"
render_job=$(sed -n 's/^render job \([0-9]*\).*/\1/p' "$work/submit1.log")
merge_job=$(sed -n 's/^merge job \([0-9]*\).*/\1/p' "$work/submit1.log")
check "the first submission started 4 parts" grep -q "4 of 4 parts" "$work/submit1.log"

# The array finishes with one failed task; the merge then never becomes runnable.
waited=0
while [ -n "$(squeue -h -j "$render_job" 2>/dev/null)" ] ||
      ! squeue -h -j "$merge_job" -o %r 2>/dev/null | grep -q DependencyNeverSatisfied; do
    [ "$waited" -lt "$wait_s" ] || break
    sleep 1
    waited=$((waited + 1))
done
check "the merge waits on the failed array" sh -c "squeue -h -j $merge_job -o %r | grep -q DependencyNeverSatisfied"
check "three parts were rendered" test "$(ls "$shared"/parts/cornell-box/*.exr 2>/dev/null | wc -l)" -eq 3
check "the failed part is missing" test ! -e "$shared/parts/cornell-box/rows-36-54.exr"
check "no frame was merged" test ! -e "$shared/frames/cornell-box.exr"
before=$(stat -c %Y "$shared"/parts/cornell-box/rows-0-18.exr 2>/dev/null)

# Running the script again resubmits the failed task alone and a new merge.
"${submit[@]}" >"$work/submit2.log" 2>&1 || { cat "$work/submit2.log"; exit 1; }
cat "$work/submit2.log"
check "the second submission started the one missing part" grep -q "render job [0-9]*: 1 of 4 parts" "$work/submit2.log"
check "the stale merge was cancelled" grep -q "cancelled the earlier merge job $merge_job" "$work/submit2.log"
waited=0
while [ ! -e "$shared/frames/cornell-box.exr" ] && [ "$waited" -lt "$wait_s" ]; do
    sleep 1
    waited=$((waited + 1))
done
check "the merged frame was written within $wait_s s" test -e "$shared/frames/cornell-box.exr"
if [ -e "$shared/frames/cornell-box.exr" ]; then
    checks=$((checks + 1))
    if ! idiff -fail 0 -warn 0 "$work/single.exr" "$shared/frames/cornell-box.exr" >"$work/idiff.log" 2>&1; then
        echo "FAIL: the merged frame differs from the single-machine render:"
        cat "$work/idiff.log"
        failures=$((failures + 1))
    fi
    check "the merged report lists 4 parts" python3 -c "
import json, sys
r = json.load(open('$shared/frames/cornell-box.json'))
sys.exit(0 if len(r['parts']) == 4 and r['wall_ms_slowest_part'] <= r['work_ms']['total'] else 1)"
fi
check "the rendered parts were not rendered again" test "$(stat -c %Y "$shared"/parts/cornell-box/rows-0-18.exr)" = "$before"

# A task whose part exists skips (re-running a finished task is safe).
timeout 120 sbatch --wait --array=0 --output="$work/rerun-%a.out" "$source_dir/tools/slurm/render_task.sh" "$shared" \
    >/dev/null 2>&1
check "a re-run task whose part exists skips" grep -q "exists, skipping" "$work/rerun-0.out"

if [ "$failures" -ne 0 ]; then
    for log in "$shared"/logs/*.out "$work/slurmctld.log"; do echo "--- $log"; tail -n 20 "$log"; done
fi
echo "slurm test took $(($(date +%s) - start)) s"
echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
