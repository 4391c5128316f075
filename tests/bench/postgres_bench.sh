#!/usr/bin/env bash
# Runs the store benchmarks (tests/bench/bench_db_server.cpp) against a private PostgreSQL
# cluster: initdb and pg_ctl into a temporary folder, a Unix socket there and no TCP port, run as
# Debian's `postgres` user when this runs as root; stopped and removed at the end.
#   tests/bench/postgres_bench.sh [build/release/tests/heft_bench] [more heft_bench options]
set -euo pipefail
bench=${1:-build/release/tests/heft_bench}
shift || true
bin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
[ -x "$bin/initdb" ] || { echo "postgres_bench: no PostgreSQL server installed (packaging/install-deps.sh)" >&2; exit 2; }
dir=$(mktemp -d /tmp/heft-pg-bench-XXXXXX)
chmod 777 "$dir"
as=""
[ "$(id -u)" -eq 0 ] && as="runuser -u postgres --"
cleanup() { $as "$bin/pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true; rm -rf "$dir"; }
trap cleanup EXIT
$as "$bin/initdb" -D "$dir/data" -U heft --auth=trust -E UTF8 --no-sync >/dev/null
$as "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w \
  -o "-c listen_addresses='' -c unix_socket_directories='$dir' -c max_connections=60" start >/dev/null
"$bin/psql" -X -q -h "$dir" -U heft -d postgres -c "CREATE DATABASE bench"
HEFT_BENCH_POSTGRES="postgresql://heft@/bench?host=$dir" "$bench" --benchmark_filter=store "$@"
