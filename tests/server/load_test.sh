#!/bin/sh
# SPDX-License-Identifier: MIT
# CTest Server.load_wrk: `volsig serve --port 0` on a small sphere grid, then Debian's wrk
# for 10 s with 32 connections on 2 threads against GET /api/methods (the token in an
# Authorization header). Fails unless wrk saw 0 socket errors, 0 answers outside 2xx and
# at least one answer, and the server is still running afterwards.
# Exit 77 (CTest skip) only when wrk is absent.
#   sh tests/server/load_test.sh VOLSIG WORK_DIR
set -eu

if [ $# -ne 2 ]; then
    echo "usage: load_test.sh VOLSIG WORK_DIR" >&2
    exit 2
fi
volsig=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
wrk=${VOLSIG_WRK:-/usr/bin/wrk}
if [ ! -x "$wrk" ]; then
    echo "load test skipped: $wrk is absent (apt-get install wrk)"
    exit 77
fi

rm -rf "$work"
mkdir -p "$work/data"
"$volsig" synth sphere --grid 32 -o "$work/data/sphere.nrrd" >/dev/null

server_pid=""
stop_server() {
    if [ -n "$server_pid" ]; then
        kill "$server_pid" 2>/dev/null || true
        wait "$server_pid" 2>/dev/null || true
        server_pid=""
    fi
}
trap stop_server EXIT INT TERM

"$volsig" serve "$work/data/sphere.nrrd" --port 0 >"$work/serve.out" 2>"$work/serve.err" &
server_pid=$!

# The one line the server prints: http://127.0.0.1:PORT/?token=HEX
url=""
tries=0
while [ -z "$url" ]; do
    if ! kill -0 "$server_pid" 2>/dev/null; then
        echo "volsig serve exited before printing its URL:" >&2
        cat "$work/serve.err" >&2
        exit 1
    fi
    tries=$((tries + 1))
    if [ "$tries" -gt 600 ]; then
        echo "volsig serve printed no URL within 120 s" >&2
        exit 1
    fi
    url=$(grep -o 'http://[^ ]*token=[0-9a-fA-F]*' "$work/serve.out" 2>/dev/null | head -n 1 || true)
    [ -n "$url" ] || sleep 0.2
done
port=$(printf '%s\n' "$url" | sed -n 's|^http://[^/]*:\([0-9][0-9]*\)/.*|\1|p')
token=$(printf '%s\n' "$url" | sed -n 's|.*token=\([0-9a-fA-F][0-9a-fA-F]*\).*|\1|p')
if [ -z "$port" ] || [ -z "$token" ]; then
    echo "cannot read the port and token from '$url'" >&2
    exit 1
fi
echo "server at port $port"

"$wrk" -t2 -c32 -d10s --latency -s "$here/wrk_report.lua" \
    -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/methods" | tee "$work/wrk.txt"

if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "FAIL: the server died under load" >&2
    cat "$work/serve.err" >&2
    exit 1
fi

# wrk_report.lua's lines (wrk itself prints its error lines only when they are not 0).
requests=$(sed -n 's/^volsig: requests \([0-9][0-9]*\)$/\1/p' "$work/wrk.txt")
non2xx=$(sed -n 's/^volsig: non-2xx \([0-9][0-9]*\)$/\1/p' "$work/wrk.txt")
errors=$(sed -n 's/^volsig: socket errors \([0-9][0-9]*\)$/\1/p' "$work/wrk.txt")
status=0
if [ -z "$requests" ] || [ -z "$non2xx" ] || [ -z "$errors" ]; then
    echo "FAIL: wrk's report lacks the script's summary" >&2
    exit 1
fi
if [ "$requests" -eq 0 ]; then
    echo "FAIL: no request answered" >&2
    status=1
fi
if [ "$errors" -ne 0 ] || grep -q '^ *Socket errors' "$work/wrk.txt"; then
    echo "FAIL: $errors socket errors" >&2
    status=1
fi
if [ "$non2xx" -ne 0 ] || grep -q 'Non-2xx' "$work/wrk.txt"; then
    echo "FAIL: $non2xx answers outside 2xx" >&2
    status=1
fi
[ "$status" -ne 0 ] || echo "load test passed: $requests requests, 0 socket errors, all 2xx"
exit "$status"
