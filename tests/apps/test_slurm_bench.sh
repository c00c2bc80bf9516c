#!/usr/bin/env bash
# scripts/slurm_bench.sh on a real, single-node Slurm started here: munged, slurmctld and slurmd
# with their keys, sockets, state, spool and logs in a temporary folder and ports of their own;
# a 2-shard bench submitted through the script, its merge job awaited (at most 10 minutes), and
# the merged results compared with an unsharded run's, byte for byte without the wall times.
# Everything is torn down at the end, on failure too. Where the daemons cannot start (not root,
# no Slurm or MUNGE, a daemon that fails) it prints `SKIPPED: <reason>` and exits 77 (ctest's
# SKIP_RETURN_CODE). Registered in tests/CMakeLists.txt (label slurm).
#
# usage: tests/apps/test_slurm_bench.sh TABLECLEAR_BINARY [SOURCE_DIR]
set -uo pipefail

SKIP=77
tmp=""
skip() {
  echo "SKIPPED: $1"
  exit "$SKIP"
}
fail() {
  echo "FAILED: $1"
  show_logs
  exit 1
}

binary=${1:?usage: $0 TABLECLEAR_BINARY [SOURCE_DIR]}
source_dir=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
binary=$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")
[ -x "$binary" ] || fail "no tableclear binary at $binary"

# The script's own usage checks need no Slurm.
script="$source_dir/scripts/slurm_bench.sh"
bash "$script" --help | grep -q -- '--dependency=afterok' || fail "slurm_bench.sh --help"
for bad in "-n 0 -o x -- --random 1" "-n 2 -- --random 1" "-n 2 -o x" "-n 2 -o x -- --random 1 --out y" \
  "-n 2 -o x -- --random 1 --shard 1/2" "-n 2 -o x --bogus -- --random 1"; do
  # shellcheck disable=SC2086  # word splitting wanted
  bash "$script" $bad >/dev/null 2>&1  # refused before anything is written
  code=$?
  [ "$code" = 2 ] || fail "slurm_bench.sh $bad exited $code, not 2"
done

[ "$(id -u)" = 0 ] || skip "not root (slurmd must run as root to launch jobs)"
for tool in munged mungekey slurmctld slurmd sbatch scontrol squeue scancel ss python3; do
  command -v "$tool" >/dev/null 2>&1 || skip "no $tool on PATH"
done

tmp=$(mktemp -d /tmp/tableclear_slurm.XXXXXX)
chmod 0755 "$tmp"  # munged refuses group/world-writable folders above its socket
pids=()
jobs_submitted=()
teardown() {
  local code=$?
  if [ ${#jobs_submitted[@]} -gt 0 ]; then scancel "${jobs_submitted[@]}" >/dev/null 2>&1; fi
  local pid
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
  exit "$code"
}
trap teardown EXIT
trap 'exit 1' INT TERM

show_logs() {
  local f
  [ -n "$tmp" ] || return 0
  for f in "$tmp"/log/*.log "$tmp"/cluster/slurm/*.log; do
    [ -f "$f" ] || continue
    echo "--- $f (last 30 lines)"
    tail -n 30 "$f"
  done
}

# Ports nobody listens on, from a range of unusual ones.
listening=$(ss -Htan | awk '{print $4}' | sed 's/.*://' | sort -u)
free_port() {
  local p
  for _ in $(seq 1 200); do
    p=$((20000 + RANDOM % 20000))
    if ! grep -qx "$p" <<<"$listening" && ! grep -qx "$p" <<<"${taken:-}"; then
      taken="${taken:-}"$'\n'"$p"
      echo "$p"
      return 0
    fi
  done
  return 1
}
ctld_port=$(free_port) || skip "no free port for slurmctld"
slurmd_port=$(free_port) || skip "no free port for slurmd"

# --- MUNGE, with its own key, socket, pid, seed and log.
mkdir -p "$tmp/munge" "$tmp/log" "$tmp/state" "$tmp/spool" "$tmp/cluster"
chmod 0755 "$tmp/munge"  # the socket must be reachable by all; the key stays 0600
mungekey --create --keyfile="$tmp/munge/munge.key" >/dev/null 2>&1 ||
  skip "mungekey could not create a key"
socket="$tmp/munge/munge.socket"
munged --socket="$socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --seed-file="$tmp/munge/munged.seed" --log-file="$tmp/log/munged.log" --foreground \
  >>"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { show_logs; cat "$tmp/log/munged.out"; skip "munged did not start"; }

# --- slurm.conf: this host, its real CPUs and memory (slurmd -C), no cgroups, no accounting.
host=$(hostname -s)
node_line=$(slurmd -C 2>/dev/null | head -n 1)
[[ "$node_line" == NodeName=* ]] || skip "slurmd -C did not describe this node"
node_line=${node_line/NodeName=* CPUs=/NodeName=$host CPUs=}
cat >"$tmp/slurm.conf" <<EOF
ClusterName=tableclear-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
$node_line State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"

slurmctld -D -c -f "$SLURM_CONF" >>"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >>"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
ready=0
for _ in $(seq 1 60); do
  for pid in "${pids[@]}"; do
    kill -0 "$pid" 2>/dev/null || { show_logs; cat "$tmp"/log/*.out; skip "a Slurm daemon exited at start"; }
  done
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null | head -n 1)
  case "$state" in idle*|mixed*|allocated*) ready=1; break ;; esac
  sleep 0.5
done
[ "$ready" = 1 ] || { show_logs; skip "the node did not come up idle (state '${state:-none}')"; }
echo "slurm up: $host, slurmctld port $ctld_port, slurmd port $slurmd_port ($SECONDS s)"

# --- The bench: 2 scenes x 2 strategies, cheap. First unsharded, written where the merge will
# write (then moved aside), so that the command lines in results.md agree too.
bench=(--random 1 --objects 3..4 --strategies "planner,grasp-only" --physics kinematic --arm floating
  --perception ground-truth --jobs 1)
cluster="$tmp/cluster"
"$binary" bench "${bench[@]}" -q --out "$cluster/merged" || fail "the unsharded bench failed"
mv "$cluster/merged" "$tmp/unsharded"

submitted=$(bash "$script" -n 2 -o "$cluster" -c 1 -t 0:10:00 \
  --merge-time 0:05:00 --binary "$binary" -- "${bench[@]}") || fail "slurm_bench.sh failed"
echo "$submitted"
array_id=$(awk '/^array job /{print $3}' <<<"$submitted")
merge_id=$(awk '/^merge job /{print $3}' <<<"$submitted")
if [ -z "$array_id" ] || [ -z "$merge_id" ]; then fail "slurm_bench.sh printed no job ids"; fi
jobs_submitted=("$array_id" "$merge_id")
dependency=$(scontrol show job "$merge_id" | grep -o 'Dependency=[^ ]*')
[[ "$dependency" == "Dependency=afterok:${array_id}"* ]] ||
  fail "the merge job's dependency is '$dependency', not afterok:$array_id"

# --- Wait for the merge job, at most 10 minutes.
final=""
for _ in $(seq 1 600); do
  final=$(scontrol show job "$merge_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
  case "$final" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE) break ;; esac
  sleep 1
done
[ "$final" = COMPLETED ] || fail "the merge job ended '${final:-unknown}'"
for k in 1 2; do
  [ -f "$cluster/shard-$k/shard.json" ] || fail "shard $k wrote no shard.json"
done
echo "merge job $merge_id completed ($SECONDS s since the start)"

# --- The merged results are the unsharded ones, wall times aside.
python3 - "$tmp/unsharded" "$cluster/merged" <<'EOF' || fail "merged results differ from the unsharded run"
import sys, pathlib
a, b = (pathlib.Path(p) for p in sys.argv[1:3])
timing_csv = {"perception_s", "state_s", "planning_s", "reachability_s", "prediction_s", "wall_s"}
timing_md_cols = {"perception s", "state s", "planning s", "reachability s", "wall s"}
timing_md_lines = ("| perception [s] |", "| planning [s] |", "| push prediction [s] |")

def csv(text):
    lines = text.splitlines()
    keep = [f not in timing_csv for f in lines[0].split(",")]
    return [",".join(f for f, k in zip(l.split(","), keep) if k) for l in lines]

def md(text):
    out, keep = [], None
    for line in text.splitlines():
        if (line.startswith("- ") and " s wall " in line) or line.startswith(timing_md_lines):
            continue
        if not line.startswith("|"):
            keep = None
            out.append(line)
            continue
        cells = line.split("|")
        if keep is None:
            keep = [c.strip() not in timing_md_cols for c in cells]
        out.append("|".join(c for i, c in enumerate(cells) if i >= len(keep) or keep[i]))
    return out

ok = True
for name, norm in (("results.csv", csv), ("results.md", md), ("completion.svg", str.splitlines),
                   ("actions.svg", str.splitlines)):
    x, y = norm((a / name).read_text()), norm((b / name).read_text())
    if x != y:
        ok = False
        print(f"{name} differs:")
        for i, (p, q) in enumerate(zip(x, y)):
            if p != q:
                print(f"  line {i + 1}:\n    unsharded {p}\n    merged    {q}")
                break
        if len(x) != len(y):
            print(f"  {len(x)} vs {len(y)} lines")
rows = len((b / "results.csv").read_text().splitlines()) - 1
if rows != 4:
    ok = False
    print(f"merged results.csv has {rows} rows, not 4")
runs_a = sorted(p.name for p in (a / "runs").iterdir())
runs_b = sorted(p.name for p in (b / "runs").iterdir())
if runs_a != runs_b:
    ok = False
    print(f"runs/ differ: {runs_a} vs {runs_b}")
sys.exit(0 if ok else 1)
EOF
echo "PASSED: 2 shards on Slurm merged into the unsharded results ($SECONDS s)"
