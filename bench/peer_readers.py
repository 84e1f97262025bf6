#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Times VTK's readers on the files volsig's benchmark read, and prints the ratios."""
import json, sys, time, os
# The reader modules themselves, not `import vtk`: the umbrella import also loads
# vtkIOMPIImage, whose factory turns every vtkNrrdReader into a vtkPNrrdReader that stops
# with "No MPI Controller available" outside mpirun.
from vtkmodules.vtkIOImage import vtkNrrdReader
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

results, folder = sys.argv[1], sys.argv[2]
ours = {b["run_name"]: b["real_time"] for b in json.load(open(results))["benchmarks"]
        if b.get("aggregate_name") == "median"}

def best_of(fn, n=3):
    t = []
    for _ in range(n):
        s = time.perf_counter(); fn(); t.append(time.perf_counter() - s)
    return min(t) * 1000

def vti(path):
    r = vtkXMLImageDataReader(); r.SetFileName(path); r.Update()
    # VTK keeps the file's float32; volsig also converts and computes ranges.
    r.GetOutput().GetPointData().GetScalars().GetRange()

def nrrd(path):
    r = vtkNrrdReader(); r.SetFileName(path); r.Update()
    assert r.GetClassName() == "vtkNrrdReader", r.GetClassName()
    r.GetOutput().GetPointData().GetScalars().GetRange()

print("\n%-28s %12s %12s %8s" % ("read", "volsig ms", "VTK ms", "VTK/volsig"))
for n in (128, 256):
    for name, fn, f in (("BM_ReadVtiZlib/%d" % n, vti, "sphere%dz.vti" % n),
                        ("BM_ReadNrrdRaw/%d" % n, nrrd, "sphere%d.nrrd" % n)):
        path = os.path.join(folder, f)
        if name not in ours or not os.path.exists(path):
            continue
        theirs = best_of(lambda: fn(path))
        print("%-28s %12.1f %12.1f %8.2f" % (name, ours[name], theirs, theirs / ours[name]))
