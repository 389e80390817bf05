#!/usr/bin/env bash
# The studies of docs/BEYOND.md, at the paper's budget (profile `paper`, uav-paper):
#   1. the long-term-memory probability T for the EA and Q-learning, with an LL reference each;
#   2. the EA's mutation rate under LL and CLL.
# Usage: scripts/beyond.sh DIR [MUTATION_RUNS]   (needs `cll` on PATH; DIR must not hold other sweeps)
set -euo pipefail
dir=${1:?usage: scripts/beyond.sh DIR [MUTATION_RUNS]}
mutation_runs=${2:-100}
mkdir -p "$dir"
/usr/bin/time -v cll sweep uav-paper --profile paper --memory cll \
    --grid learner=ea,q --grid ltm_probability=0,0.25,0.5,0.75,1 \
    --point memory=ll,ltm_probability=0.75 --runs 100 --out "$dir/t" 2> "$dir/t.time"
/usr/bin/time -v cll sweep uav-paper --profile paper --learner ea \
    --grid ea.mutation_rate=0.05,0.1,0.25,0.5 --grid memory=ll,cll --runs "$mutation_runs" \
    --out "$dir/mutation" 2> "$dir/mutation.time"
cll sweep "$dir/t" --table > "$dir/t.md"
cll sweep "$dir/mutation" --table > "$dir/mutation.md"
