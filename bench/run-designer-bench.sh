#!/bin/bash
# SPDX-License-Identifier: MIT
# The designer in the browser on a 256³ grid and on Blunt Fin (187,395 tets): widget drag
# → first frame and → full frame, histogram log/linear switch (bench/designer_latency.mjs).
# Usage: bench/run-designer-bench.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d /tmp/volsig-designer-bench.XXXXXX)}
here=$(cd "$(dirname "$0")" && pwd)
volsig="$build/apps/volsig/volsig"
data="$here/../../shared/data"
if [ ! -d "$here/../tests/browser/node_modules/playwright-core" ]; then
  (cd "$here/../tests/browser" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
mkdir -p "$work/data"
[ -f "$work/data/sphere256.nrrd" ] || "$volsig" -q synth sphere --grid 256 -o "$work/data/sphere256.nrrd"
files=("$work/data/sphere256.nrrd")
if [ -f "$data/bluntfin/bluntfinxyz.bin" ]; then
  [ -f "$work/data/bluntfin.vtu" ] || "$volsig" -q convert "$data/bluntfin/bluntfinxyz.bin" \
    --q "$data/bluntfin/bluntfinq.bin" -o "$work/data/bluntfin.vtu"
  files+=("$work/data/bluntfin.vtu")
else
  echo "run-designer-bench: ../shared/data/bluntfin is absent: Blunt Fin is not timed" >&2
fi
rm -rf "$work/data/.volsig"  # start from the default documents
"$volsig" -q serve "${files[@]}" --data-root "$work/data" --port 0 >"$work/url.txt" &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
for _ in $(seq 600); do grep -q token= "$work/url.txt" 2>/dev/null && break; sleep 0.1; done
url=$(head -n1 "$work/url.txt")
node "$here/designer_latency.mjs" "$url" sphere256.nrrd "grid 256³"
if [ ${#files[@]} -gt 1 ]; then node "$here/designer_latency.mjs" "$url" bluntfin.vtu "Blunt Fin"; fi
