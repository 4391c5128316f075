#!/usr/bin/env bash
# The features-per-reference study of docs/results.md (issue 44): both shared recognition sets
# learned with learn.max_features=CAP and scored with recognize-eval, one line per set.
#   tests/bench/learn_cap_study.sh CAP [HEFT] [OUT-DIR]     (CAP 0: every feature)
set -euo pipefail
cap=$1
heft=${2:-build/release/app/heft}
out=${3:-$(mktemp -d /tmp/heft-cap-XXXXXX)}
data=${HEFT_SHARED_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}/recognition
mkdir -p "$out"
for set in museum grocery; do
  db="$out/$set$cap.heftdb"
  rm -f "$db" "$db".*
  /usr/bin/time -f "$set learn %e s %M KB" "$heft" learn-image --db "$db" --images "$data/$set/models" \
    --set learn.max_features="$cap" > "$out/$set$cap.learn.out" 2> "$out/$set$cap.learn.err"
  tail -1 "$out/$set$cap.learn.err"
  /usr/bin/time -f "$set eval %e s %M KB" "$heft" recognize-eval --db "$db" --images "$data/$set/queries" \
    --truth "$data/$set/truth.json" --json "$out/$set$cap.json" > "$out/$set$cap.eval.out" 2> "$out/$set$cap.eval.err"
  tail -1 "$out/$set$cap.eval.err"
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(sys.argv[2], 'cap', sys.argv[3], 'precision', j['precision'], 'recall', j['recall'])" \
    "$out/$set$cap.json" "$set" "$cap"
done
