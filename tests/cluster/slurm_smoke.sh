#!/usr/bin/env bash
# The cluster path, tested (issue #21): the smoke DAG through profiles/slurm on a throwaway single-node SLURM
# on this machine, its outputs byte-identical to the committed fingerprint where `replication doctor` expects
# this machine to give it, and to a local smoke run beside it elsewhere.
#
#   tests/cluster/slurm_smoke.sh                      passes, or names the files that differ and fails
#   tests/cluster/slurm_smoke.sh --partition nosuch   a deliberate failure: the jobs cannot be submitted
#   tests/cluster/slurm_smoke.sh --keep               keep the temp folder (copies, logs) after a pass too
#   tests/cluster/slurm_smoke.sh --skip-unavailable   (.ci/run) exit 0, printing the reason, where this machine
#                                                     cannot host the cluster (exit 77 otherwise)
#
# What it does: installs slurm-wlm and munge with apt-get where they are missing (root, Debian); writes a
# single-node slurm.conf from `slurmd -C` (one partition, select/cons_tres, proctrack/linuxproc, task/none,
# no accounting) with every state, spool, log, pid and socket file in one temp folder (only a symlink to the
# conf goes to /etc/slurm/slurm.conf for the run: a job's nested srun reads that path); starts a private
# munged (own key and socket), slurmctld and slurmd in the foreground as background jobs, so it knows their
# pids; waits for the node to be idle; copies the repository (git ls-files --cached --others
# --exclude-standard) twice; runs the smoke DAG through the SLURM profile in one copy and locally in the
# other, side by side, each with PYTHONPATH set to its copy; compares every deterministic file under
# results/smoke/ byte for byte. On exit, whatever the outcome,
# it removes the symlink, cancels the cluster's jobs and stops exactly the processes it started, by pid.
#
# Exit status: 0 pass; 1 a failure (named on stderr); 77 this machine cannot host the cluster (not root, no
# apt-get for the missing packages, a slurm.conf of its own, or a daemon that does not start).
set -euo pipefail

PARTITION_CREATED=smoke
PARTITION=$PARTITION_CREATED
KEEP=0
SKIP_UNAVAILABLE=0
RUN_TIMEOUT=1500  # seconds per DAG run; the smoke DAG takes about a minute locally with -j2
usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
    case "$1" in
        --partition) PARTITION=${2:?--partition needs a name}; shift 2 ;;
        --partition=*) PARTITION=${1#*=}; shift ;;
        --keep) KEEP=1; shift ;;
        --skip-unavailable) SKIP_UNAVAILABLE=1; shift ;;
        --timeout) RUN_TIMEOUT=${2:?--timeout needs seconds}; shift 2 ;;
        -h|--help) usage; exit 0 ;;
        *) echo "slurm_smoke: unknown argument $1" >&2; usage >&2; exit 2 ;;
    esac
done

REPO=$(cd "$(dirname "$0")/../.." && pwd)
STARTED=$SECONDS
say() { printf '[slurm_smoke %4ds] %s\n' $((SECONDS - STARTED)) "$*"; }
fail() { printf 'slurm_smoke: FAILED: %s\n' "$*" >&2; exit 1; }
skip() {  # this machine cannot host the cluster: 77, or with --skip-unavailable a skip (0) that says why
    if [ "$SKIP_UNAVAILABLE" -eq 1 ]; then
        printf 'slurm_smoke: SKIPPED (this machine cannot host the cluster): %s\n' "$*" >&2
        [ -n "${T:-}" ] && KEEP=1  # keep the daemons' logs
        exit 0
    fi
    printf 'slurm_smoke: CANNOT RUN HERE: %s\n' "$*" >&2
    exit 77
}

# ----------------------------------------------------------------------------- packages
[ "$(id -u)" -eq 0 ] || skip "needs root (apt-get, and slurmd runs jobs as root here); run it as root or on CI"
missing=()
command -v munged >/dev/null && command -v munge >/dev/null || missing+=(munge)
for tool in slurmctld slurmd sbatch squeue sinfo scontrol scancel srun; do
    command -v "$tool" >/dev/null || { missing+=(slurm-wlm); break; }
done
if [ ${#missing[@]} -gt 0 ]; then
    command -v apt-get >/dev/null || skip "missing ${missing[*]} and no apt-get to install them"
    say "installing ${missing[*]} with apt-get"
    # Packages must not start their services: this script starts exactly the daemons it uses.
    policy_created=0
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d && chmod +x /usr/sbin/policy-rc.d && policy_created=1
    fi
    apt_ok=1
    { DEBIAN_FRONTEND=noninteractive timeout 300 apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive timeout 300 apt-get install -y -qq --no-install-recommends "${missing[@]}"; } \
        >/tmp/slurm_smoke_apt.log 2>&1 || apt_ok=0
    [ "$policy_created" -eq 1 ] && rm -f /usr/sbin/policy-rc.d
    if [ "$apt_ok" -eq 0 ]; then
        tail -n 20 /tmp/slurm_smoke_apt.log >&2
        skip "apt-get could not install ${missing[*]} (log: /tmp/slurm_smoke_apt.log)"
    fi
fi
for tool in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
    command -v "$tool" >/dev/null || skip "$tool is not on PATH after installing slurm-wlm and munge"
done
[ -e "$REPO/.git" ] && { command -v git >/dev/null || fail "git is needed to list the repository's files"; }
PLUGIN_VERSION=$(python -c 'import importlib.metadata as m; print(m.version("snakemake-executor-plugin-slurm"))' 2>/dev/null) ||
    fail "snakemake-executor-plugin-slurm is not installed (python -m pip install snakemake-executor-plugin-slurm)"
SNAKEMAKE_VERSION=$(snakemake --version)

# A job's nested srun reads /etc/slurm/slurm.conf (see slurm.conf below): a machine with one of its own is
# left alone. A dangling link of a killed earlier run of this script is replaced; a live one means another
# run is going on.
SYSTEM_CONF=/etc/slurm/slurm.conf
if [ -e "$SYSTEM_CONF" ] || [ -L "$SYSTEM_CONF" ]; then
    case "$(readlink "$SYSTEM_CONF" || true)" in
        "${TMPDIR:-/tmp}"/slurm-smoke.*/slurm/slurm.conf)
            [ ! -e "$SYSTEM_CONF" ] || fail "another run of this script is going on ($SYSTEM_CONF -> $(readlink "$SYSTEM_CONF"))" ;;
        *) skip "$SYSTEM_CONF exists: this machine has a SLURM of its own, which this script does not replace" ;;
    esac
fi

# ----------------------------------------------------------------------------- temp folder and cleanup
T=$(mktemp -d "${TMPDIR:-/tmp}/slurm-smoke.XXXXXX")
chmod 700 "$T"
# Every process this script starts gets this variable (the daemons, the two snakemake runs, hence the
# jobs and slurmstepd): the last sweep of the cleanup finds stragglers by it, never by a process name.
TAG="SLURM_SMOKE_TAG=$T"
MUNGED_PID='' SLURMCTLD_PID='' SLURMD_PID='' CLUSTER_RUN_PID='' LOCAL_RUN_PID='' LINKED_CONF=''

alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }

stop_pid() {  # stop_pid NAME PID: TERM, up to 15 s, then KILL
    local name=$1 pid=$2 i
    alive "$pid" || return 0
    kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 1 30); do alive "$pid" || return 0; sleep 0.5; done
    echo "slurm_smoke: $name (pid $pid) ignored SIGTERM; sending SIGKILL" >&2
    kill -KILL "$pid" 2>/dev/null || true
    sleep 0.5
}

stop_group() {  # stop_group PGID: a snakemake run started with setsid, with every job it spawned
    local pgid=$1 i
    [ -n "$pgid" ] || return 0
    kill -0 -- "-$pgid" 2>/dev/null || return 0
    kill -TERM -- "-$pgid" 2>/dev/null || true
    for i in $(seq 1 20); do kill -0 -- "-$pgid" 2>/dev/null || return 0; sleep 0.5; done
    kill -KILL -- "-$pgid" 2>/dev/null || true
}

tagged_pids() {  # processes whose environment holds $TAG (bash builtins only: no helper process carries it)
    local environ pid entry
    for environ in /proc/[0-9]*/environ; do
        pid=${environ#/proc/}; pid=${pid%/environ}
        [ "$pid" = "$$" ] && continue
        while IFS= read -r -d '' entry; do
            if [ "$entry" = "$TAG" ]; then echo "$pid"; break; fi
        done 2>/dev/null <"$environ" || true
    done
}

cleanup() {
    local rc=$? pid left ids i
    trap - EXIT INT TERM
    set +e
    stop_group "$CLUSTER_RUN_PID"
    stop_group "$LOCAL_RUN_PID"
    if alive "$SLURMCTLD_PID"; then  # no job may outlive the cluster: cancel them and let slurmd reap them
        ids=$(squeue -h -o %A 2>/dev/null)
        if [ -n "$ids" ]; then
            # shellcheck disable=SC2086
            scancel $ids 2>/dev/null
            for i in $(seq 1 40); do
                [ -z "$(squeue -h -t RUNNING,COMPLETING,PENDING -o %A 2>/dev/null)" ] && break
                sleep 0.5
            done
        fi
    fi
    stop_pid slurmd "$SLURMD_PID"
    stop_pid slurmctld "$SLURMCTLD_PID"
    stop_pid munged "$MUNGED_PID"
    if [ -n "$LINKED_CONF" ] && [ "$(readlink "$LINKED_CONF")" = "$SLURM_CONF" ]; then rm -f "$LINKED_CONF"; fi
    for pid in $(tagged_pids); do stop_pid "straggler $(tr '\0' ' ' </proc/"$pid"/cmdline 2>/dev/null)" "$pid"; done
    left=""
    for pid in $MUNGED_PID $SLURMCTLD_PID $SLURMD_PID $(tagged_pids); do alive "$pid" && left="$left $pid"; done
    if [ -n "$left" ]; then
        echo "slurm_smoke: FAILED: processes it started are still running:$left" >&2
        rc=1
    elif [ -n "$MUNGED_PID$SLURMCTLD_PID$SLURMD_PID" ]; then
        say "stopped${MUNGED_PID:+ munged (pid $MUNGED_PID)}${SLURMCTLD_PID:+ slurmctld (pid $SLURMCTLD_PID)}${SLURMD_PID:+ slurmd (pid $SLURMD_PID)}; none left running"
    fi
    if [ "$rc" -eq 0 ] && [ "$KEEP" -eq 0 ]; then
        rm -rf "$T"
    else
        echo "slurm_smoke: kept $T (slurm.conf, daemon logs in $T/slurm/log, the runs' logs and copies)" >&2
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'echo "slurm_smoke: FAILED: interrupted (SIGINT)" >&2; exit 130' INT
trap 'echo "slurm_smoke: FAILED: interrupted (SIGTERM)" >&2; exit 143' TERM

# ----------------------------------------------------------------------------- munge
mkdir -p "$T/munge" "$T/slurm/state" "$T/slurm/spool" "$T/slurm/log"
chmod 700 "$T/munge"
SOCKET=$T/munge/munge.socket.2
# A private munged: its own key (created here, so there is always one) and its own socket; the system's
# /etc/munge and any munged already running are left alone.
if command -v mungekey >/dev/null; then
    mungekey --create --keyfile="$T/munge/munge.key" 2>/dev/null
else
    dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 600 "$T/munge/munge.key"
env "$TAG" munged --foreground --force --socket="$SOCKET" --key-file="$T/munge/munge.key" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed" \
    >"$T/munge/munged.out" 2>&1 &
MUNGED_PID=$!
for i in $(seq 1 40); do
    munge -n -S "$SOCKET" 2>/dev/null | unmunge -S "$SOCKET" >/dev/null 2>&1 && break
    alive "$MUNGED_PID" || { cat "$T/munge/munged.out" "$T/munge/munged.log" >&2 2>/dev/null; skip "munged exited at start"; }
    [ "$i" -eq 40 ] && { cat "$T/munge/munged.log" >&2 2>/dev/null; skip "munged did not answer on $SOCKET within 20 s"; }
    sleep 0.5
done
say "munged up (pid $MUNGED_PID, socket $SOCKET)"

# ----------------------------------------------------------------------------- slurm.conf
NODE_LINE=$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=') || skip "slurmd -C printed no NodeName line"
NODE=${NODE_LINE%% *}
NODE=${NODE#NodeName=}
read -r CTLD_PORT SLURMD_PORT < <(python - <<'EOF'
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in socks))
EOF
)
export SLURM_CONF=$T/slurm/slurm.conf
cat >"$SLURM_CONF" <<EOF
# Written by tests/cluster/slurm_smoke.sh: a throwaway single-node cluster, everything under $T.
ClusterName=smoke
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$T/slurm/state
SlurmdSpoolDir=$T/slurm/spool
SlurmctldPidFile=$T/slurm/slurmctld.pid
SlurmdPidFile=$T/slurm/slurmd.pid
SlurmctldLogFile=$T/slurm/log/slurmctld.log
SlurmdLogFile=$T/slurm/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
MpiDefault=none
SwitchType=switch/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
# Accounting off: no slurmdbd, so sacct has nothing to say; snakemake asks squeue, which lists finished jobs
# for MinJobAge seconds (the plugin uses squeue only where MinJobAge >= 3x its first status-check delay).
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=600
$NODE_LINE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=$PARTITION_CREATED Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
# The one file outside the temp folder: a job's nested `srun` (snakemake-executor-plugin-slurm-jobstep)
# drops SLURM_* from its environment, SLURM_CONF included, so it reads the compiled-in default path. A
# symlink to this conf goes there for the run (removed on exit; checked at the start: none, or a dangling one
# of an earlier run).
if [ -L "$SYSTEM_CONF" ]; then rm -f "$SYSTEM_CONF"; fi
mkdir -p "$(dirname "$SYSTEM_CONF")"
ln -s "$SLURM_CONF" "$SYSTEM_CONF"
LINKED_CONF=$SYSTEM_CONF
SLURM_VERSION=$(sinfo --version)  # the client tools need a slurm.conf even for --version
say "$SLURM_VERSION, snakemake $SNAKEMAKE_VERSION, snakemake-executor-plugin-slurm $PLUGIN_VERSION"
say "slurm.conf: $NODE_LINE, partition $PARTITION_CREATED, ports $CTLD_PORT/$SLURMD_PORT"

# ----------------------------------------------------------------------------- slurmctld, slurmd
env "$TAG" slurmctld -D -i >"$T/slurm/log/slurmctld.out" 2>&1 &
SLURMCTLD_PID=$!
for i in $(seq 1 60); do
    scontrol ping 2>/dev/null | grep -q 'is UP' && break
    alive "$SLURMCTLD_PID" || { tail -n 20 "$T/slurm/log/slurmctld.log" "$T/slurm/log/slurmctld.out" >&2; skip "slurmctld exited at start"; }
    [ "$i" -eq 60 ] && { tail -n 20 "$T/slurm/log/slurmctld.log" >&2; skip "slurmctld did not answer scontrol ping within 30 s"; }
    sleep 0.5
done
env "$TAG" slurmd -D -N "$NODE" >"$T/slurm/log/slurmd.out" 2>&1 &
SLURMD_PID=$!
state=
for i in $(seq 1 120); do
    state=$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null | head -n1)
    [ "$state" = idle ] && break
    alive "$SLURMD_PID" || { tail -n 20 "$T/slurm/log/slurmd.log" "$T/slurm/log/slurmd.out" >&2; skip "slurmd exited at start"; }
    [ "$i" -eq 120 ] && { tail -n 20 "$T/slurm/log/slurmd.log" "$T/slurm/log/slurmctld.log" >&2; skip "node $NODE is '$state', not idle, 60 s after slurmd started"; }
    sleep 0.5
done
say "slurmctld (pid $SLURMCTLD_PID) and slurmd (pid $SLURMD_PID) up; sinfo: $(sinfo -h -o '%P %a %D %T %c CPUs %m MB' | tr '\n' ' ')"

# ----------------------------------------------------------------------------- two copies of the repository
if [ -e "$REPO/.git" ]; then
    git -C "$REPO" ls-files -z --cached --others --exclude-standard >"$T/files.all"
else  # a release archive: every file outside .gitignore's folders
    (cd "$REPO" && find . -type f -not -path '*/__pycache__/*' -not -path './.pytest_cache/*' -not -path './.ruff_cache/*' \
        -not -path './.snakemake/*' -not -path './results/*' -not -path './build/*' -not -path '*.egg-info/*' -print0 |
        sed -z 's#^\./##') >"$T/files.all"
fi
# --cached also lists tracked files deleted in the working tree: copy what is there.
while IFS= read -r -d '' f; do
    if [ -e "$REPO/$f" ] || [ -L "$REPO/$f" ]; then printf '%s\0' "$f"; fi
done <"$T/files.all" >"$T/files"
for copy in cluster local; do
    mkdir -p "$T/$copy"
    tar -C "$REPO" --null -T "$T/files" -cf - | tar -C "$T/$copy" -xf -
    got=$(cd "$T/$copy" && PYTHONPATH="$T/$copy" python -c 'import replication; print(replication.__file__)')
    case "$got" in "$T/$copy/"*) ;; *) fail "with PYTHONPATH=$T/$copy, python imports replication from $got";; esac
done
say "copied $(tr -cd '\0' <"$T/files" | wc -c) files into $T/cluster and $T/local"

# ----------------------------------------------------------------------------- the two runs, side by side
# profiles/slurm's default-resources with the partition added: --default-resources on the command line
# replaces the profile's list, so it is rebuilt from the profile (a slurm_partition or slurm_account the
# profile sets is replaced, or dropped: this cluster has one partition and no accounts).
python - "$T/cluster/profiles/slurm/config.yaml" >"$T/defaults" <<'EOF' ||
import sys
import yaml

profile = yaml.safe_load(open(sys.argv[1])) or {}
defaults = profile.get("default-resources") or {}
items = [f"{k}={v}" for k, v in defaults.items()] if isinstance(defaults, dict) else [str(i) for i in defaults]
for rule, res in (profile.get("set-resources") or {}).items():
    for key in set(res) & {"slurm_partition", "slurm_account"}:
        sys.exit(f"profiles/slurm sets {key} for rule {rule}: the smoke cluster cannot honour it")
print("\n".join(i for i in items if i.split("=")[0] not in ("slurm_partition", "slurm_account")))
EOF
    fail "could not read default-resources from profiles/slurm/config.yaml"
mapfile -t DEFAULTS <"$T/defaults"
CLUSTER_CMD=(snakemake --workflow-profile profiles/slurm --profile profiles/slurm-noacct
    --configfile tests/smoke.yaml --default-resources "${DEFAULTS[@]}" "slurm_partition=$PARTITION"
    --slurm-init-seconds-before-status-checks 5)
LOCAL_CMD=(snakemake -j2 --configfile tests/smoke.yaml)
# What the SLURM run's bytes are compared with: where `replication doctor` expects this machine to give the
# committed fingerprint (tests/fingerprint/), that fingerprint; elsewhere a local smoke run beside it.
if (cd "$T/cluster" && python -c 'import sys; from replication.checks import doctor; sys.exit(not doctor.report(".")[1])'); then
    REFERENCE=fingerprint
else
    REFERENCE=local
fi
say "cluster run in $T/cluster: ${CLUSTER_CMD[*]}"
(cd "$T/cluster" && exec env "$TAG" PYTHONPATH="$T/cluster" setsid timeout "$RUN_TIMEOUT" "${CLUSTER_CMD[@]}") \
    >"$T/cluster.log" 2>&1 &
CLUSTER_RUN_PID=$!
if [ "$REFERENCE" = local ]; then
    say "local run in $T/local:   ${LOCAL_CMD[*]}"
    (cd "$T/local" && exec env "$TAG" PYTHONPATH="$T/local" setsid timeout "$RUN_TIMEOUT" "${LOCAL_CMD[@]}") \
        >"$T/local.log" 2>&1 &
    LOCAL_RUN_PID=$!
else
    say "no local run: this machine is expected to give the committed fingerprint, the SLURM run is checked against it"
fi

cluster_rc=0
wait "$CLUSTER_RUN_PID" || cluster_rc=$?
CLUSTER_RUN_PID=
say "cluster run finished (exit $cluster_rc)"
if [ "$cluster_rc" -ne 0 ]; then
    echo "---- last lines of the cluster run ($T/cluster.log) ----" >&2
    grep -v '^\s*$' "$T/cluster.log" | tail -n 25 >&2
    echo "----" >&2
    reason=$(grep -m1 -oE "sbatch: error: [^']*" "$T/cluster.log" || true)
    [ "$cluster_rc" -eq 124 ] && fail "the SLURM run did not finish within ${RUN_TIMEOUT}s"
    if ! sinfo -h -o %P | tr -d '*' | grep -qx -- "$PARTITION"; then
        fail "the SLURM run failed: partition '$PARTITION' does not exist on this cluster (sinfo lists: $(sinfo -h -o %P | tr '\n' ' '))${reason:+; $reason}"
    fi
    fail "the SLURM run failed (exit $cluster_rc)${reason:+: $reason}; see $T/cluster.log and the job logs in $T/cluster/.snakemake/slurm_logs"
fi
if [ "$REFERENCE" = local ]; then
    local_rc=0
    wait "$LOCAL_RUN_PID" || local_rc=$?
    LOCAL_RUN_PID=
    say "local run finished (exit $local_rc)"
    if [ "$local_rc" -ne 0 ]; then
        grep -v '^\s*$' "$T/local.log" | tail -n 25 >&2
        fail "the local smoke run failed (exit $local_rc); see $T/local.log"
    fi
fi

# The jobs really went through SLURM: squeue keeps finished jobs for MinJobAge.
squeue -h -t all -o '%i %j %T' >"$T/jobs.txt"
completed=$(grep -c ' COMPLETED$' "$T/jobs.txt" || true)
others=$(grep -vc ' COMPLETED$' "$T/jobs.txt" || true)
[ "$completed" -gt 0 ] || fail "the SLURM run passed but squeue lists no completed job: did anything run on the cluster?"
[ "$others" -eq 0 ] || fail "SLURM jobs that did not complete: $(grep -v ' COMPLETED$' "$T/jobs.txt" | tr '\n' ';')"
say "SLURM ran $completed jobs, all COMPLETED"

# ----------------------------------------------------------------------------- byte-for-byte comparison
# Not compared: recordings (.rrd bytes differ between identical runs), logs (the config-slice logs among
# them), benchmarks, provenance.json (wall times, hosts, paths) and snakemake's own .snakemake/.
deterministic() {
    (cd "$1/results/smoke" && find . -type f ! -name '*.rrd' ! -name provenance.json \
        ! -path '*/logs/*' ! -path '*/benchmarks/*' ! -path '*/.snakemake/*' | sed 's|^\./||' | LC_ALL=C sort)
}
[ -d "$T/cluster/results/smoke" ] || fail "the SLURM run wrote no results/smoke/"
if [ "$REFERENCE" = fingerprint ]; then
    checked=$(cd "$T/cluster" && python -m replication fingerprint --check results/smoke) ||
        { echo "$checked" >&2; fail "the SLURM run's outputs differ from the committed fingerprint (listed above)"; }
    say "PASS: $checked; $SLURM_VERSION, snakemake-executor-plugin-slurm $PLUGIN_VERSION"
    exit 0
fi
[ -d "$T/local/results/smoke" ] || fail "the local run wrote no results/smoke/"
deterministic "$T/cluster" >"$T/cluster.files"
deterministic "$T/local" >"$T/local.files"
only_cluster=$(LC_ALL=C comm -23 "$T/cluster.files" "$T/local.files")
only_local=$(LC_ALL=C comm -13 "$T/cluster.files" "$T/local.files")
differ=()
same=0
while IFS= read -r f; do
    a=$T/cluster/results/smoke/$f b=$T/local/results/smoke/$f
    if cmp -s "$a" "$b"; then
        same=$((same + 1))
    else
        differ+=("$f")
    fi
done < <(LC_ALL=C comm -12 "$T/cluster.files" "$T/local.files")
bad=0
if [ -n "$only_cluster" ]; then echo "only in the SLURM run:"; sed 's/^/  /' <<<"$only_cluster"; bad=1; fi
if [ -n "$only_local" ]; then echo "only in the local run:"; sed 's/^/  /' <<<"$only_local"; bad=1; fi
if [ ${#differ[@]} -gt 0 ]; then
    echo "differ between the SLURM and the local run:"
    for f in "${differ[@]}"; do
        printf '  %s  (SLURM %s bytes sha256 %.12s, local %s bytes sha256 %.12s)\n' "$f" \
            "$(stat -c %s "$T/cluster/results/smoke/$f")" "$(sha256sum <"$T/cluster/results/smoke/$f")" \
            "$(stat -c %s "$T/local/results/smoke/$f")" "$(sha256sum <"$T/local/results/smoke/$f")"
    done
    bad=1
fi
[ "$same" -gt 0 ] || fail "no deterministic file to compare under results/smoke/"
kinds=$(sed -n 's/.*\.\([A-Za-z0-9]*\)$/\1/p' "$T/local.files" | sort | uniq -c | awk '{printf "%s %s, ", $1, $2}')
if [ "$bad" -ne 0 ]; then
    n_only=$(printf '%s\n%s\n' "$only_cluster" "$only_local" | grep -c . || true)
    fail "$((${#differ[@]} + n_only)) file(s) under results/smoke/ differ between the SLURM and the local run ($same identical)"
fi
say "PASS: all $same deterministic files under results/smoke/ byte-identical (${kinds%, }); $SLURM_VERSION, snakemake-executor-plugin-slurm $PLUGIN_VERSION"
