#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""volsig simplify against VTK's vtkUnstructuredGridQuadricDecimation, same mesh, same
target, same run (docs/SIMPLIFY.md "Against VTK").

Usage: simplify_vs_vtk.py VOLSIG_CLI WORK_DIR [SHARED_DATA]

Meshes: the blurred sphere on the boundary-refined point set (10^5 points, Delaunay) and
Blunt Fin (PLOT3D, tetrahedralised), when SHARED_DATA holds it. Targets: 20 % and 5 % of the
tets. Each simplified mesh is measured by `volsig simplify --compare` (the value x |grad f|
histogram distances and the feature samples, one code for both), and f's interpolation
error at every original vertex is measured by VTK's vtkProbeFilter, which volsig's
simplification shares no code with. Prints a table and the ratios volsig / VTK; writes
WORK_DIR/simplify_vs_vtk.json.
"""
import json
import os
import subprocess
import sys
import time

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"simplify_vs_vtk: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return r.stdout


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def scalar_name(grid):
    pd = grid.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        if a is not None and a.GetNumberOfComponents() == 1:
            return a.GetName()
    raise SystemExit("simplify_vs_vtk: the mesh has no scalar point array")


def probe_error(original, simplified, name):
    """f of `simplified` probed at every original vertex, against the original f."""
    probe = vtk.vtkProbeFilter()
    probe.SetInputData(original)  # the points to probe at
    probe.SetSourceData(simplified)
    probe.Update()
    out = probe.GetOutput()
    # VTK's decimation renames the scalars ("scalars"): the simplified mesh's own name.
    got = vtk_to_numpy(out.GetPointData().GetArray(scalar_name(simplified))).astype(np.float64)
    valid = vtk_to_numpy(out.GetPointData().GetArray(probe.GetValidPointMaskArrayName())).astype(bool)
    want = vtk_to_numpy(original.GetPointData().GetArray(name)).astype(np.float64)
    err = np.abs(got - want)[valid]
    return {"max": float(err.max()), "rms": float(np.sqrt(np.mean(err ** 2))), "outside": int((~valid).sum())}


def vtk_decimate(path, target, name, out_path):
    grid = read_vtu(path)
    t0 = time.perf_counter()
    dec = vtk.vtkUnstructuredGridQuadricDecimation()
    dec.SetInputData(grid)
    dec.SetTargetReduction(1.0 - target)
    dec.SetScalarsName(name)
    dec.Update()
    seconds = time.perf_counter() - t0
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(out_path)
    writer.SetInputData(dec.GetOutput())
    writer.Write()
    return dec.GetOutput(), seconds


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    cli, work = sys.argv[1], sys.argv[2]
    shared = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data")
    os.makedirs(work, exist_ok=True)
    meshes = []
    sphere = os.path.join(work, "sphere_boundary.vtu")
    if not os.path.exists(sphere):
        run([cli, "-q", "synth", "sphere", "--points", "100000", "--distribution", "boundary", "-o", sphere])
    meshes.append(("sphere (boundary, 1e5 points)", sphere))
    fin = os.path.join(shared, "bluntfin")
    if os.path.isdir(fin):
        path = os.path.join(work, "bluntfin.vtu")
        if not os.path.exists(path):
            run([cli, "-q", "convert", os.path.join(fin, "bluntfinxyz.bin"), "--q", os.path.join(fin, "bluntfinq.bin"),
                 "-o", path])
        meshes.append(("Blunt Fin", path))
    else:
        print(f"simplify_vs_vtk: {fin} is absent: Blunt Fin is left out")

    rows = []
    for label, path in meshes:
        original = read_vtu(path)
        name = scalar_name(original)
        for target in (0.2, 0.05):
            vtk_path = os.path.join(work, f"vtk_{target}.vtu")
            vtk_out, vtk_seconds = vtk_decimate(path, target, name, vtk_path)
            theirs = json.loads(run([cli, "-q", "simplify", path, "--compare", vtk_path, "--json"]))
            # VTK may stop short of the target: volsig then runs at the target and, to
            # compare like with like, at the fraction VTK reached.
            reached = theirs["tets_after"] / theirs["tets_before"]
            runs = [target] + ([round(reached, 4)] if reached > 1.05 * target else [])
            for ours_target in runs:
                rows.append(measure(cli, path, original, name, label, target, ours_target, theirs, vtk_out, vtk_seconds,
                                    work))
    with open(os.path.join(work, "simplify_vs_vtk.json"), "w") as f:
        json.dump(rows, f, indent=2)


def measure(cli, path, original, name, label, target, ours_target, theirs, vtk_out, vtk_seconds, work):
    """volsig at `ours_target` against VTK's result for `target`: one row of the table."""
    ours_path = os.path.join(work, f"ours_{ours_target}.vtu")
    t0 = time.perf_counter()
    ours = json.loads(run([cli, "-q", "simplify", path, "--target", str(ours_target), "-o", ours_path, "--json"]))
    ours_wall = time.perf_counter() - t0
    row = {"mesh": label, "target": target, "volsig_target": ours_target, "tets": ours["tets_before"]}
    for who, m, seconds, out in (("volsig", ours, ours["seconds"]["simplify"], read_vtu(ours_path)),
                                  ("vtk", theirs, vtk_seconds, vtk_out)):
        row[who] = {"tets": m["tets_after"], "l1": m["l1"], "emd": m["emd"],
                    "features": [m["feature_samples_before"], m["feature_samples_after"]],
                    "f_error": probe_error(original, out, name), "seconds": seconds}
    row["volsig"]["wall"] = ours_wall
    v, k = row["volsig"], row["vtk"]
    print(f"{label:30s} {target:4.2f} (volsig at {ours_target:6.4f})  tets {row['tets']:8d} -> volsig {v['tets']:7d} vtk {k['tets']:7d}  "
          f"L1 {v['l1']:.3f}/{k['l1']:.3f} ({v['l1'] / k['l1']:.2f}x)  "
          f"EMD {v['emd']:.4f}/{k['emd']:.4f} ({v['emd'] / k['emd']:.2f}x)  "
          f"f rms {v['f_error']['rms']:.4f}/{k['f_error']['rms']:.4f}  "
          f"max {v['f_error']['max']:.3f}/{k['f_error']['max']:.3f}  "
          f"features {v['features'][1]}/{k['features'][1]} of {v['features'][0]}  "
          f"time {v['seconds']:.1f}/{k['seconds']:.1f} s", flush=True)
    return row


if __name__ == "__main__":
    main()
