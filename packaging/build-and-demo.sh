#!/usr/bin/env bash
# Set up a Debian 12 machine, build Heft in Release, and run its main job on the simulated rig.
set -euo pipefail
cd "$(dirname "$0")/.."
./packaging/install-deps.sh
cmake --preset release
cmake --build --preset release
./build/release/app/heft demo "$@"
