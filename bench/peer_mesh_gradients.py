#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""volsig's default per-vertex |grad f| on every tetrahedral mesh of shared/data against
VTK's vtkGradientFilter on the same tets, and each mesh's default value x |grad f|
histogram with its exact-range twin (docs/DERIVATIVES.md, "Every mesh against VTK").

usage: peer_mesh_gradients.py VOLSIG DATA_DIR OUT_DIR
Writes OUT_DIR/<mesh>_default.png and <mesh>_exact.png and prints a Markdown table."""
import json, os, subprocess, sys, tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkFiltersGeneral import vtkGradientFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

vtkObject.GlobalWarningDisplayOff()
volsig, data, out = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
MESHES = [
    ("bluntfin", ["bluntfin/bluntfinxyz.bin", "--q", "bluntfin/bluntfinq.bin"]),
    ("comb", ["comb/combxyz.bin", "--q", "comb/combq.bin"]),
    ("loxpost", ["loxpost/postxyz.bin", "--q", "loxpost/postq.bin", "--array", "Energy"]),
    ("loxpost_tets", ["loxpost_tets/post.vtk"]),
    ("utah_torso", ["utah_torso/utah_torso.vtu"]),
    ("cylinder_tets", ["cylinder_tets/CylinderLinear.vtk"]),
    ("tetramesh_small", ["tetramesh_small/tetraMesh.vtk"]),
]


def args_of(spec):
    return [os.path.join(data, a) if i == 0 or spec[i - 1] == "--q" else a for i, a in enumerate(spec)]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("peer_mesh_gradients.py: %s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return r.stdout


rows = []
with tempfile.TemporaryDirectory() as tmp:
    for name, spec in MESHES:
        if not os.path.exists(os.path.join(data, spec[0])):
            print("skip %s: %s is missing" % (name, spec[0]), file=sys.stderr)
            continue
        inp = args_of(spec)
        vtu = os.path.join(tmp, name + ".vtu")
        d = json.loads(run([volsig, "derive", *inp, "-o", vtu, "--json", "-q"]))
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(vtu)
        r.Update()
        ug = r.GetOutput()
        pd = ug.GetPointData()
        g = vtkGradientFilter()
        g.SetInputData(ug)
        g.SetInputScalars(0, pd.GetArrayName(0))
        g.SetResultArrayName("vtk_gradient")
        g.Update()
        ref = np.linalg.norm(vtk_to_numpy(g.GetOutput().GetPointData().GetArray("vtk_gradient")).astype(np.float64), axis=1)
        ours = vtk_to_numpy(pd.GetArray("gradmag")).astype(np.float64)
        xyz = vtk_to_numpy(ug.GetPoints().GetData())
        twins = len(xyz) - len(np.unique(xyz, axis=0))  # points merged for the k-NN search
        finite = np.isfinite(ref)
        vmax = ref[finite].max()
        ok = finite & (ref > 0)
        rel = np.abs(ours[ok] - ref[ok]) / ref[ok] if ok.any() else np.zeros(1)
        hists = {}
        for kind in ("default", "exact"):
            png = os.path.join(out, "%s_%s.png" % (name, kind))
            extra = ["--range-y", "exact"] if kind == "exact" else []
            hists[kind] = json.loads(run([volsig, "hist", *inp, "--bins", "256x256", *extra, "-o", png, "--json", "-q"]))
        h = hists["default"]
        rows.append((name, ug.GetNumberOfPoints(), twins, d.get("widened", 0), vmax, ours[np.isfinite(ours)].max(),
                     np.median(rel), np.percentile(rel, 99), rel.max(), int((ours > 3 * vmax).sum()),
                     hists["exact"]["range_y"][1], h["range_y"][1], h["overflow"]))

print("| mesh | points | twins | widened | VTK max | volsig max | rel. diff median | p99 | max | > 3x VTK max | exact axis to | default axis to | overflow |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| %s | %d | %d | %d | %.4g | %.4g | %.3f | %.3f | %.3g | %d | %.4g | %.4g | %d |" % r)
