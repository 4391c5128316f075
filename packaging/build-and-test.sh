#!/usr/bin/env bash
# Set up a Debian 12 machine, build Heft in Release, and run the whole test suite.
# HEFT_JOBS (default 2) sets the build's and the tests' parallelism; HEFT_WERROR=ON (CI) turns
# compiler warnings into errors.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${HEFT_JOBS:-2}"
./packaging/install-deps.sh
cmake --preset release -DHEFT_WERROR="${HEFT_WERROR:-OFF}"
cmake --build --preset release --parallel "$jobs"
ctest --preset release --parallel "$jobs"
