#!/usr/bin/env bash
# The mechanism studies of docs/BEYOND.md ("Testing the mechanisms with the forgetting atlas"):
#   (a) the EA under LL and CLL, and the atlas of refuel's and take-off's drops in layers 2 and 3;
#   (b) Q-learning at T = 0, 0.25, 0.5, 0.75, 1 and LL, and the atlas of the survey score's drops.
# Usage: scripts/mechanisms.sh DIR [EA_RUNS] [Q_RUNS] [Q_ATLAS_RUNS]   (needs `cll` on PATH)
set -euo pipefail
dir=${1:?usage: scripts/mechanisms.sh DIR [EA_RUNS] [Q_RUNS] [Q_ATLAS_RUNS]}
ea_runs=${2:-50}
q_runs=${3:-20}
q_atlas_runs=${4:-10}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
cd "$dir"
timed() { local name=$1; shift; /usr/bin/time -v "$@" > "$name.out" 2> "$name.err"; }
timed ea cll sweep uav-paper --profile paper --learner ea --grid memory=ll,cll --runs "$ea_runs" --jobs 1 --out ea
timed q cll sweep uav-paper --profile paper --learner q --memory cll \
    --grid ltm_probability=0,0.25,0.5,0.75,1 --point memory=ll,ltm_probability=0.75 \
    --runs "$q_runs" --jobs 1 --out q
for memory in 1 2; do   # point-1 is LL, point-2 CLL
    timed "atlas-ea-p$memory-refuel-l2" cll atlas ea/point-$memory.jsonl --subtask refuel --layer 2 --format json --jobs 1
    timed "atlas-ea-p$memory-refuel-l3" cll atlas ea/point-$memory.jsonl --subtask refuel --layer 3 --format json --jobs 1
    timed "atlas-ea-p$memory-takeoff-l3" cll atlas ea/point-$memory.jsonl --subtask takeoff_survey --layer 3 --format json --jobs 1
done
for k in 1 2 3 4 5 6; do
    head -n "$q_atlas_runs" "q/point-$k.jsonl" > "q/first-point-$k.jsonl"
    timed "atlas-q-survey-p$k" cll atlas "q/first-point-$k.jsonl" --subtask survey --layer 3 --format json --jobs 1
done
python3 "$here/mechanisms.py" ea ea/point-1.jsonl ea/point-2.jsonl atlas-ea-p2-*.out > mechanisms-ea.txt
python3 "$here/mechanisms.py" q q atlas-q-survey-p*.out > mechanisms-q.txt
cll sweep q --table > q-table.md
