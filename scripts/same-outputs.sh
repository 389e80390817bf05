#!/usr/bin/env bash
# Writes what users' scripts read from `cll` into DIR: run, batch records, report, explain,
# atlas, replay frames, lesson frames and scenario JSON. Two builds that write the same DIR
# (`diff -r`) behave the same for those users; a refactoring is checked this way.
# Usage: scripts/same-outputs.sh PATH/TO/cll DIR
set -euo pipefail
cll=$(realpath "$1")
out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
cd "$out"
# Versions and timings differ between builds by design; everything else must not.
scrub() { sed -E 's/"version": ?"[^"]*"/"version":"-"/g; s/"(elapsed|wall|seconds|steps_per_second)[a-z_]*": ?[0-9.e+-]+/"\1":0/g'; }

for s in lotz-8 lotz-20 uav-quick uav-mono; do
  "$cll" scenarios "$s" > "scenario-$s.json"
  for l in ea q; do
    for m in ll cll; do
      "$cll" run "$s" --learner "$l" --memory "$m" --seed 7 --format json | scrub > "run-$s-$l-$m.json"
      "$cll" run "$s" --learner "$l" --memory "$m" --seed 7 > "run-$s-$l-$m.txt"
    done
  done
done
"$cll" run uav-quick --profile compat-2014 --learner q --memory cll --seed 3 --format json | scrub > run-uav-quick-compat.json
"$cll" run uav-paper --episodes 30 --seed 2 --format json | scrub > run-uav-paper-30.json

for l in ea q; do
  for m in ll cll; do
    "$cll" batch lotz-8 --runs 12 --learner "$l" --memory "$m" --seed 5 --jobs 2 --out "b-lotz-$l-$m.jsonl" 2>/dev/null
    "$cll" batch uav-quick --runs 4 --learner "$l" --memory "$m" --seed 5 --jobs 2 --out "b-uav-$l-$m.jsonl" 2>/dev/null
  done
done
for f in b-*.jsonl; do scrub < "$f" > "$f.s" && mv "$f.s" "$f"; done
"$cll" report b-lotz-*.jsonl b-uav-*.jsonl > report.md
"$cll" report b-lotz-*.jsonl b-uav-*.jsonl --format json | scrub > report.json
"$cll" report b-lotz-*.jsonl --format csv > report.csv

"$cll" explain lotz-8 --learner q --memory cll --seed 665 > explain-lotz-q.md
"$cll" explain lotz-8 --learner q --memory cll --seed 665 --format json | scrub > explain-lotz-q.json
"$cll" explain lotz-8 --learner ea --memory ll --seed 3 --format json | scrub > explain-lotz-ea.json
"$cll" explain uav-quick --seed 4 --format json | scrub > explain-uav.json
"$cll" explain uav-quick --seed 4 --pair 'A:0' > explain-uav-pair.md
"$cll" explain --from b-lotz-ea-cll.jsonl --run 3 --format json | scrub > explain-from.json
"$cll" atlas b-lotz-ea-cll.jsonl --format json 2>/dev/null | scrub > atlas-lotz.json
"$cll" atlas b-uav-ea-ll.jsonl 2>/dev/null > atlas-uav.md

mkdir -p replays
for r in "$root"/tests/replays/*.replay; do
  n=$(basename "$r" .replay)
  "$cll" replay "$r" --out "replays/$n" > "replays/$n.stdout" 2>/dev/null || echo "exit $?" > "replays/$n.exit"
done
mkdir -p lessons
for n in lotz lotz-ll-cll lotz-ea-q lotz-reintroduction uav-refuel; do
  "$cll" walkthrough "$n" --headless --out "lessons/$n" > /dev/null 2>&1 || echo "exit $?" > "lessons/$n.exit"
  "$cll" walkthrough "$n" --check > "lessons/$n.check" 2>&1 || echo "exit $?" >> "lessons/$n.check"
done
