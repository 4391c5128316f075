#!/usr/bin/env bash
# Set up a Debian 12 machine, build Heft in Release, and run its main job on the simulated rig:
# a short look at the stereo features, then a teaching session (arm training, one object taught,
# scored against the simulator's ground truth) into build/demo.heftdb.
set -euo pipefail
cd "$(dirname "$0")/.."
./packaging/install-deps.sh
cmake --preset release
cmake --build --preset release --parallel "${HEFT_JOBS:-2}"
heft=./build/release/app/heft
textures=()
if [ -d ../shared/data/textures ]; then textures=(--textures ../shared/data/textures); fi
"$heft" demo --frames 10 "${textures[@]}" "$@"
db=build/demo.heftdb
rm -f "$db" "$db-wal" "$db-shm"
"$heft" train-arm --source sim --db "$db" "${textures[@]}" --mode improved
"$heft" teach --source sim --object "cube 0" --db "$db" "${textures[@]}" --mode improved
"$heft" db info "$db"
