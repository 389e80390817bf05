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
# The CLL batch's layer-2 events are LL's (the runs are the same until the final layer), so only
# the CLL batch is explained there; in layer 3 both are, to compare their drops.
timed atlas-ea-cll-refuel-l2 cll atlas ea/point-2.jsonl --subtask refuel --layer 2 --format json --jobs 1
for memory in cll ll; do
    point=$([ "$memory" = cll ] && echo 2 || echo 1)   # point-1 is LL, point-2 CLL
    timed "atlas-ea-$memory-refuel-l3" cll atlas "ea/point-$point.jsonl" --subtask refuel --layer 3 --format json --jobs 1
    timed "atlas-ea-$memory-takeoff-l3" cll atlas "ea/point-$point.jsonl" --subtask takeoff_survey --layer 3 --format json --jobs 1
done
for k in 1 4 6; do   # T = 0, T = 0.75, LL
    head -n "$q_atlas_runs" "q/point-$k.jsonl" > "q/first10-point-$k.jsonl"
    timed "atlas-q-survey-p$k" cll atlas "q/first10-point-$k.jsonl" --subtask survey --layer 3 --format json --jobs 1
done
for k in 6 4; do
    timed "atlas-q-refuel-l3-p$k" cll atlas "q/first10-point-$k.jsonl" --subtask refuel --layer 3 --format json --jobs 1
done
python3 "$here/mechanisms.py" ea ea/point-1.jsonl ea/point-2.jsonl \
    atlas-ea-cll-refuel-l2.out atlas-ea-cll-refuel-l3.out atlas-ea-cll-takeoff-l3.out \
    atlas-ea-ll-refuel-l3.out atlas-ea-ll-takeoff-l3.out > mechanisms-ea.txt
python3 "$here/mechanisms.py" q q atlas-q-survey-p1.out atlas-q-survey-p4.out atlas-q-survey-p6.out \
    atlas-q-refuel-l3-p6.out atlas-q-refuel-l3-p4.out > mechanisms-q.txt
cll sweep q --table > q-table.md
