#!/bin/bash
# Checks the GNU parallel recipes of docs/cluster.md on this host (not part of CI), with `:` as
# the only login (GNU parallel then runs the jobs here instead of over ssh). Installs `parallel`
# with apt if it is missing (as root), runs the batch recipe on a small budget and the sweep
# recipe on a small grid, runs the same batches and sweep unsharded, and checks that the union
# of the shard files equals them and that `cll report` reads the shards.
#
#   scripts/parallel-check.sh [path/to/cll]     (default: target/release/cll, else target/debug/cll)
set -euo pipefail

CLL=${1:-}
if [ -z "$CLL" ]; then
  if [ -x target/release/cll ]; then CLL=target/release/cll; else CLL=target/debug/cll; fi
fi
CLL=$(realpath "$CLL")
WORK=${WORK:-/tmp/cll-parallel-check}
[ -x "$CLL" ] || { echo "parallel-check: no cll binary at $CLL (cargo build first)" >&2; exit 2; }
if [ -e "$WORK" ]; then echo "parallel-check: $WORK exists; remove it or set WORK" >&2; exit 2; fi
if ! command -v parallel >/dev/null; then
  [ "$(id -u)" = 0 ] || { echo "parallel-check: GNU parallel is missing (apt-get install parallel)" >&2; exit 2; }
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel
fi

mkdir -p "$WORK"
cd "$WORK"
export PATH="$(dirname "$CLL"):$PATH"
echo "== $(parallel --version | head -1), $(nproc) cores"
echo '1/:' > hosts.txt
echo "== hosts.txt"
cat hosts.txt
status=0
same() { # same NAME UNSHARDED SHARD-FILES...: the union of the shards, sorted, is the unsharded file sorted
  local name=$1 whole=$2
  shift 2
  if cmp -s <(sort "$whole") <(cat "$@" | sort); then
    echo "$name: union of $# shards == unsharded ($(wc -l < "$whole") runs)"
  else
    echo "$name: shards differ from the unsharded file" >&2
    status=1
  fi
}

N=3
echo "== the batch recipe: uav-quick, 6 runs of 10 episodes a layer, $N shards per condition"
set -x
parallel --sshloginfile hosts.txt --jobs 1 --workdir . --return results/{1}-{2}.shard-{3}.jsonl \
  'mkdir -p results && cll batch uav-quick --runs 6 --episodes 10 --learner {1} --memory {2} --profile compat-2014 \
     --shard {3}/'"$N"' --resume --out results/{1}-{2}.shard-{3}.jsonl' \
  ::: ea q ::: ll cll ::: $(seq 1 $N) 2> batch.log
{ set +x; } 2>/dev/null
grep -v 'agent-steps/s, ETA' batch.log
ls results
echo "== the same batches unsharded, run here"
mkdir -p whole
for learner in ea q; do
  for memory in ll cll; do
    cll batch uav-quick --runs 6 --episodes 10 --learner "$learner" --memory "$memory" --profile compat-2014 \
      --out "whole/$learner-$memory.jsonl" 2>&1 | tail -1
    same "$learner-$memory" "whole/$learner-$memory.jsonl" results/"$learner-$memory".shard-*.jsonl
  done
done
echo "== cll report results/*.jsonl (final task)"
cll report results/*.jsonl | sed -n '/^## Final task/,/^## Tests/p' | grep '^|'

echo "== the sweep recipe: a 2 x 2 grid of lotz-8, 4 runs of 6 episodes, 4 shards, 2 at a time into one folder"
grid=(lotz-8 --grid ltm_probability=0,0.5 --grid memory=ll,cll --runs 4 --episodes 6)
set -x
parallel --sshloginfile hosts.txt --jobs 2 --workdir . \
  'cll sweep '"${grid[*]}"' --out sw --shard {}/4 --resume' ::: 1 2 3 4 2> sweep.log
{ set +x; } 2>/dev/null
grep -v 'agent-steps/s, ETA' sweep.log
ls sw
echo "== the same sweep unsharded, run here"
cll sweep "${grid[@]}" --out sw-whole 2>&1 | tail -1
for point in sw-whole/point-*.jsonl; do
  name=$(basename "$point" .jsonl)
  same "$name" "$point" sw/"$name".shard-*-of-4.jsonl
done
echo "== cll report sw (the sweep table)"
cll report sw | sed -n '/^## Sweep/,/^## Runs/p' | grep '^|'
exit $status
