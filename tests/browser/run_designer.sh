#!/bin/sh
# SPDX-License-Identifier: MIT
# CTest Designer.browser: `volsig serve` on the built-in demo data (generated into a
# cache folder of the test's own), the designer page driven in Debian's headless Chromium
# through playwright-core (designer.mjs: screenshots after each step into OUT_DIR), then
# the exported ParaView preset loaded into ParaView's own Python (ImportPresets and
# ApplyPreset), as tests/tf/paraview_python.cpp runs it.
# Exit 77 (CTest skip) only when node or /usr/bin/chromium is absent; installs the pinned
# playwright-core (npm ci, never a browser) when tests/browser/node_modules is missing.
# Without ParaView's Python modules the last step is skipped with a message.
#   sh tests/browser/run_designer.sh VOLSIG OUT_DIR
set -eu

if [ $# -ne 2 ]; then
    echo "usage: run_designer.sh VOLSIG OUT_DIR" >&2
    exit 2
fi
volsig=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
. "$here/browser_prelude.sh"

rm -rf "$out"
mkdir -p "$out/cache"
# `volsig serve` without FILE writes its demo data to $XDG_CACHE_HOME/volsig/demo, which
# is then the data root: the test's own, so autosaves start empty.
XDG_CACHE_HOME=$(cd "$out/cache" && pwd)
export XDG_CACHE_HOME
node "$here/designer.mjs" "$volsig" "$out"

# ParaView's Python (scripts/install-deps unpacks python3-paraview beside python3-vtk9).
pvpath=""
for candidate in "${VOLSIG_PARAVIEW_PYTHONPATH:-}" \
                 /opt/volsig/paraview-python/usr/lib/python3/dist-packages \
                 "${HOME:-/nonexistent}/.cache/volsig/paraview-python/usr/lib/python3/dist-packages"; do
    if [ -n "$candidate" ] && [ -d "$candidate/paraview" ]; then
        pvpath=$candidate
        break
    fi
done
if [ -z "$pvpath" ]; then
    echo "designer: ParaView step skipped: ParaView's Python modules are absent"
    exit 0
fi
# ImportPresets saves into the user's ParaView settings: a fresh HOME keeps them apart.
pvhome=$(mktemp -d)
trap 'rm -rf "$pvhome"' EXIT
env PYTHONPATH="$pvpath" HOME="$pvhome" XDG_CONFIG_HOME="$pvhome/.config" /usr/bin/python3 -c '
import json, sys
from paraview.simple import ImportPresets, GetColorTransferFunction
from paraview import servermanager as sm
path = sys.argv[1]
with open(path) as f:
    ours = json.load(f)
ours = ours[0] if isinstance(ours, list) else ours
name = ours["Name"]
if not ImportPresets(path):
    sys.exit("ParaView did not import " + path)
presets = sm.vtkSMTransferFunctionPresets.GetInstance()
names = [presets.GetPresetName(i) for i in range(presets.GetNumberOfPresets())]
if name not in names:
    sys.exit("ParaView has no preset named %r after the import" % name)
theirs = json.loads(presets.GetPresetAsString(names.index(name)))
if not GetColorTransferFunction("volsig").ApplyPreset(name, True):
    sys.exit("ParaView did not apply the preset %r" % name)
for key in ("RGBPoints", "Points"):
    a, b = ours.get(key, []), theirs.get(key, [])
    if len(a) != len(b) or any(abs(x - y) > 1e-9 for x, y in zip(a, b)):
        sys.exit("ParaView read %s differently" % key)
print("designer: ParaView imported and applied %r (%d colour points)" % (name, len(ours["RGBPoints"]) // 4))
' "$out/designer-export.json"
