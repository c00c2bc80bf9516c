#!/usr/bin/env bash
# Runs `tableclear bench` on a Slurm cluster: N shards as one job array (`bench --shard K/N`,
# task K writing OUT/shard-K), then `bench merge` as a job that starts when every shard has
# succeeded (--dependency=afterok), writing OUT/merged: the results one unsharded run gives.
# The binary and OUT must be on a filesystem every node sees. docs/cli.md, "Benches on a cluster".
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/slurm_bench.sh -n N -o OUT [options] -- BENCH ARGS...

Submits `tableclear bench BENCH ARGS --shard K/N --out OUT/shard-K` for K = 1..N as a job
array (sbatch --array=1-N) and `tableclear bench merge OUT/shard-1 .. OUT/shard-N --out
OUT/merged` as a job dependent on it (--dependency=afterok:ARRAY). Prints the job ids.

  -n, --shards N        number of shards (array tasks), 1..10000
  -o, --out OUT         output folder, on a filesystem shared by the nodes (made if need be):
                        OUT/shard-K, OUT/merged, OUT/slurm (job scripts and logs)
  -p, --partition P     partition of both jobs (default: the cluster's default)
  -t, --time T          time limit per shard, Slurm syntax (default 2:00:00)
  -c, --cpus C          CPUs per shard (default 4); bench gets --jobs C unless BENCH ARGS say
      --mem M           memory per shard, Slurm syntax (default: the cluster's default)
      --merge-time T    time limit of the merge job (default 0:15:00)
      --binary PATH     the tableclear binary (default: build/apps/tableclear/tableclear of this
                        repository, else `tableclear` on PATH); its programs lie beside it
      --sbatch-arg ARG  passed to both sbatch calls (repeatable), e.g. --sbatch-arg=--account=x
      --dry-run         write the job scripts and print the sbatch commands, submit nothing
  -h, --help            this text

BENCH ARGS are `tableclear bench`'s (scenes, strategies, physics, seed ...), without --out,
--shard or -q. Example:
  scripts/slurm_bench.sh -n 20 -o /shared/bench18 -p cpu -t 4:00:00 -c 8 -- \
      --random 20 --objects 5,7,10 --designed 5 --strategies planner,reactive,grasp-only

Output on stdout, one line each: `array job ID` and `merge job ID`.
Exit codes: 0 submitted, 2 bad usage, 3 sbatch missing or refused.
EOF
}

die_usage() {
  echo "slurm_bench: $1 (--help for usage)" >&2
  exit 2
}

shards="" out="" partition="" time_limit="2:00:00" cpus=4 mem="" merge_time="0:15:00"
binary="" dry_run=0
sbatch_extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    -n|--shards) [ $# -ge 2 ] || die_usage "$1 needs a value"; shards=$2; shift 2 ;;
    -o|--out) [ $# -ge 2 ] || die_usage "$1 needs a value"; out=$2; shift 2 ;;
    -p|--partition) [ $# -ge 2 ] || die_usage "$1 needs a value"; partition=$2; shift 2 ;;
    -t|--time) [ $# -ge 2 ] || die_usage "$1 needs a value"; time_limit=$2; shift 2 ;;
    -c|--cpus) [ $# -ge 2 ] || die_usage "$1 needs a value"; cpus=$2; shift 2 ;;
    --mem) [ $# -ge 2 ] || die_usage "$1 needs a value"; mem=$2; shift 2 ;;
    --merge-time) [ $# -ge 2 ] || die_usage "$1 needs a value"; merge_time=$2; shift 2 ;;
    --binary) [ $# -ge 2 ] || die_usage "$1 needs a value"; binary=$2; shift 2 ;;
    --sbatch-arg) [ $# -ge 2 ] || die_usage "$1 needs a value"; sbatch_extra+=("$2"); shift 2 ;;
    --sbatch-arg=*) sbatch_extra+=("${1#--sbatch-arg=}"); shift ;;
    --dry-run) dry_run=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) die_usage "unknown option '$1' (bench's arguments go after --)" ;;
  esac
done
bench_args=("$@")

if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]] || [ "$shards" -gt 10000 ]; then
  die_usage "-n: expected a number of shards 1..10000, got '$shards'"
fi
[ -n "$out" ] || die_usage "-o OUT is required"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die_usage "-c: expected a number of CPUs, got '$cpus'"
[ ${#bench_args[@]} -gt 0 ] || die_usage "no bench arguments after -- (scenes: --scenes, --random or --designed)"
has_jobs=0
for a in "${bench_args[@]}"; do
  case "$a" in
    --out|--out=*|--shard|--shard=*) die_usage "bench argument '$a': the script sets --out and --shard" ;;
    -q|--quiet) die_usage "bench argument '$a': the script passes -q itself" ;;
    --jobs|--jobs=*) has_jobs=1 ;;
  esac
done
[ "$has_jobs" = 1 ] || bench_args+=(--jobs "$cpus")

if [ -z "$binary" ]; then
  repo=$(cd "$(dirname "$0")/.." && pwd)
  if [ -x "$repo/build/apps/tableclear/tableclear" ]; then
    binary="$repo/build/apps/tableclear/tableclear"
  else
    binary=$(command -v tableclear || true)
  fi
fi
if [ -z "$binary" ] || [ ! -x "$binary" ]; then
  die_usage "no tableclear binary${binary:+ at $binary} (--binary PATH)"
fi
binary=$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")

mkdir -p "$out/slurm"
out=$(cd "$out" && pwd)

# The job scripts, written into OUT/slurm with their sbatch settings, so that what ran can be
# read, and a shard rerun alone (sbatch --array=K OUT/slurm/shard.sbatch), later.
directives() {  # the #SBATCH lines common to both jobs
  printf '#SBATCH --chdir=%s\n' "$out"
  [ -n "$partition" ] && printf '#SBATCH --partition=%s\n' "$partition"
  local a
  for a in "${sbatch_extra[@]}"; do printf '#SBATCH %s\n' "$a"; done
}
quoted_args=$(printf ' %q' "${bench_args[@]}")
{
  echo '#!/usr/bin/env bash'
  echo "# Shard \$SLURM_ARRAY_TASK_ID of $shards of a tableclear bench (scripts/slurm_bench.sh)."
  echo '#SBATCH --job-name=tableclear-bench'
  echo "#SBATCH --cpus-per-task=$cpus"
  echo "#SBATCH --time=$time_limit"
  [ -n "$mem" ] && echo "#SBATCH --mem=$mem"
  echo "#SBATCH --output=$out/slurm/shard-%a.log"
  directives
  echo 'set -euo pipefail'
  echo "exec $(printf '%q' "$binary") bench$quoted_args -q \\"
  echo "  --shard \"\$SLURM_ARRAY_TASK_ID/$shards\" --out $(printf '%q' "$out")/shard-\"\$SLURM_ARRAY_TASK_ID\""
} >"$out/slurm/shard.sbatch"
shard_dirs=$(for k in $(seq 1 "$shards"); do printf ' %q' "$out/shard-$k"; done)
{
  echo '#!/usr/bin/env bash'
  echo "# Joins the $shards shards of a tableclear bench (scripts/slurm_bench.sh)."
  echo '#SBATCH --job-name=tableclear-merge'
  echo '#SBATCH --cpus-per-task=1'
  echo "#SBATCH --time=$merge_time"
  echo "#SBATCH --output=$out/slurm/merge.log"
  directives
  echo 'set -euo pipefail'
  echo "exec $(printf '%q' "$binary") bench merge$shard_dirs --out $(printf '%q' "$out/merged")"
} >"$out/slurm/merge.sbatch"

array_cmd=(sbatch --parsable --array="1-$shards" "$out/slurm/shard.sbatch")
merge_cmd=(sbatch --parsable --kill-on-invalid-dep=yes)

if [ "$dry_run" = 1 ]; then
  printf '%q ' "${array_cmd[@]}"; echo
  printf '%q ' "${merge_cmd[@]}" --dependency=afterok:ARRAY_JOB_ID "$out/slurm/merge.sbatch"; echo
  echo "slurm_bench: job scripts in $out/slurm (shard.sbatch, merge.sbatch)" >&2
  exit 0
fi

command -v sbatch >/dev/null || { echo "slurm_bench: sbatch not found" >&2; exit 3; }
array_id=$("${array_cmd[@]}") || { echo "slurm_bench: sbatch refused the shard array" >&2; exit 3; }
array_id=${array_id%%;*}  # --parsable: "id" or "id;cluster"
# afterok: only when every task of the array exited 0; a failed shard cancels the merge
# (--kill-on-invalid-dep) instead of leaving it pending for ever.
merge_id=$("${merge_cmd[@]}" --dependency="afterok:$array_id" "$out/slurm/merge.sbatch") || {
  echo "slurm_bench: sbatch refused the merge job (shard array $array_id is queued)" >&2
  exit 3
}
merge_id=${merge_id%%;*}
echo "array job $array_id"
echo "merge job $merge_id"
echo "slurm_bench: $shards shards -> $out/shard-K, merged into $out/merged once all succeed" \
  "(logs: $out/slurm)" >&2
