#!/usr/bin/env bash
# The scale benchmark of docs/results.md (issue 44): libraries of N references cut from the shared
# paintings (heft_scale_library), learned in one batch, then a photo recognised by a fresh process
# (the library's files in the page cache, as on a robot that recognises again and again) and the
# library's 100 photos scored by recognize-eval. One line per size:
#   N learn_s db_MB store_MB features open_ms photo_s photo_MB eval_ms_per_photo precision recall
#   tests/bench/scale_benchmark.sh OUT-DIR N [N ...]   (HEFT, HEFT_SCALE_LIBRARY: the programs)
set -euo pipefail
out=$1
shift
heft=${HEFT:-build/release/app/heft}
make=${HEFT_SCALE_LIBRARY:-build/release/tests/heft_scale_library}
mkdir -p "$out"
echo "refs learn_s db_MB store_MB features open_ms photo_s photo_MB eval_ms_per_photo precision recall"
for n in "$@"; do
  lib="$out/lib$n"
  rm -rf "$lib"
  "$make" --out "$lib" --refs "$n" --photos 100 > /dev/null
  db="$lib/library.heftdb"
  start=$(date +%s.%N)
  "$heft" learn-image --db "$db" --images "$lib/models" --json "$lib/learn.json" > "$lib/learn.out" 2> "$lib/learn.err"
  learn_s=$(echo "$(date +%s.%N) - $start" | bc)
  # A fresh process per photo: what opening the library costs (the first photo), then the batch.
  /usr/bin/time -f "%e %M" -o "$lib/photo.time" "$heft" recognize --db "$db" --image "$lib/queries/q0000.jpg" \
    --json "$lib/photo.json" > /dev/null 2>&1
  "$heft" recognize-eval --db "$db" --images "$lib/queries" --truth "$lib/truth.json" --json "$lib/eval.json" > /dev/null 2>&1
  python3 - "$n" "$learn_s" "$db" "$lib" <<'PY'
import json, os, sys
n, learn_s, db, lib = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
photo = json.load(open(os.path.join(lib, "photo.json")))
seconds, kb = open(os.path.join(lib, "photo.time")).read().split()[-2:]
ev = json.load(open(os.path.join(lib, "eval.json")))
photo_ms = sum(ev["timings_ms"]["per_image"].values())
mb = lambda p: os.path.getsize(p) / 1e6 if os.path.exists(p) else 0
print(n, round(learn_s, 1), round(mb(db), 1), round(mb(db + ".features"), 1), photo["database_features"],
      round(photo["timings_ms"]["open"]), seconds, round(int(kb) / 1024), round(photo_ms), ev["precision"], ev["recall"])
PY
done
