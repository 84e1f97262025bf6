#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Times VTK's vtkImageGradientMagnitude and Teem's vprobe (gm) + unu jhisto on the 256^3
sphere that volsig_bench_grid_hist wrote, and prints the ratios against volsig's fused
value x |grad f| histogram and against one streaming read (docs/PERFORMANCE.md)."""
import json, os, subprocess, sys, time

import numpy as np
import vtk
from vtk.util import numpy_support

results, folder, threads = sys.argv[1], sys.argv[2], int(sys.argv[3])
N = 256
ours = {b["run_name"]: b["real_time"] for b in json.load(open(results))["benchmarks"]
        if b.get("aggregate_name", "median") == "median"}
raw = os.path.join(folder, "sphere%d.f32" % N)
if not os.path.exists(raw):
    sys.exit("peer_gradient.py: %s is missing (run volsig_bench_grid_hist first)" % raw)


def best_of(fn, n=3):
    t = []
    for _ in range(n):
        s = time.perf_counter(); fn(); t.append(time.perf_counter() - s)
    return min(t) * 1000


# VTK, same thread count as volsig (TBB's default: all cores).
vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
vtk.vtkSMPTools.Initialize(threads)
img = vtk.vtkImageData()
img.SetDimensions(N, N, N)
img.SetSpacing(1.0 / (N - 1), 1.0 / (N - 1), 1.0 / (N - 1))
arr = numpy_support.numpy_to_vtk(np.fromfile(raw, dtype=np.float32), deep=1)
arr.SetName("f")
img.GetPointData().SetScalars(arr)
gm = vtk.vtkImageGradientMagnitude()
gm.SetDimensionality(3)
gm.SetInputData(img)
gm.SetNumberOfThreads(threads)


def vtk_gm():
    gm.Modified(); gm.Update()


vtk_ms = best_of(vtk_gm)

# (a) What a VTK user runs for the joint histogram: the magnitude, then numpy's
# histogram2d over (value, |grad f|) with 256 x 256 bins over the data's ranges.
values_np = numpy_support.vtk_to_numpy(arr)


def vtk_histogram():
    vtk_gm()
    g = numpy_support.vtk_to_numpy(gm.GetOutput().GetPointData().GetScalars())
    np.histogram2d(values_np, g, bins=256)


vtk_hist_ms = best_of(vtk_histogram)

# (b) The derivative path like for like: the gradient volume and its magnitude, as
# `volsig derive` (volsig's grid_derivatives, BM_GridDerivativesPrewitt) makes both.
grad = vtk.vtkImageGradient()
grad.SetDimensionality(3)
grad.SetInputData(img)
grad.SetNumberOfThreads(threads)


def vtk_derive():
    grad.Modified(); grad.Update()
    vtk_gm()


vtk_derive_ms = best_of(vtk_derive)

# One thread, in CPU time: comparable with BM_FusedPrewittHistogram1Thread on a loaded box.
gm.SetNumberOfThreads(1)
vtk_cpu_ms = []
for _ in range(3):
    s = time.process_time(); vtk_gm(); vtk_cpu_ms.append((time.process_time() - s) * 1000)
vtk_cpu_ms = min(vtk_cpu_ms)

# Teem: a detached NRRD header over the same raw file, gage's gradient magnitude with the
# central-difference kernel (closest to volsig's stencils), then the joint histogram.
nhdr = os.path.join(folder, "sphere%d.nhdr" % N)
with open(nhdr, "w") as f:
    f.write("NRRD0004\ntype: float\ndimension: 3\nsizes: %d %d %d\nspacings: %r %r %r\n"
            "endian: little\nencoding: raw\ndata file: %s\n" % (N, N, N, 1 / (N - 1), 1 / (N - 1),
                                                              1 / (N - 1), os.path.basename(raw)))
gm_nrrd, jh = os.path.join(folder, "gm%d.nrrd" % N), os.path.join(folder, "jhisto%d.nrrd" % N)
teem = {}
for name, cmd in (("vprobe", ["teem-vprobe", "-i", nhdr, "-k", "scalar", "-q", "gm", "-s", "1", "1", "1",
                              "-k00", "tent", "-k11", "cendif", "-o", gm_nrrd]),
                  ("jhisto", ["teem-unu", "jhisto", "-i", nhdr, gm_nrrd, "-b", "256", "256", "-o", jh])):
    s = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    teem[name] = (time.perf_counter() - s) * 1000
    if r.returncode != 0:
        print("teem %s failed: %s" % (name, r.stderr.strip()))

fused = ours.get("BM_FusedPrewittHistogram/%d/real_time" % N)
fused1 = ours.get("BM_FusedPrewittHistogram1Thread/%d" % N)
cpu = {b["run_name"]: b["cpu_time"] for b in json.load(open(results))["benchmarks"]
       if b.get("aggregate_name", "median") == "median"}
fused1_cpu, read_cpu = cpu.get("BM_FusedPrewittHistogram1Thread/%d" % N), cpu.get("BM_StreamingRead/%d" % N)
given = ours.get("BM_FusedPrewittHistogramGivenRange/%d/real_time" % N)
read = ours.get("BM_StreamingRead/%d" % N)
print("\n%-44s %10s" % ("grid gradient, %d^3 float, %d threads" % (N, threads), "ms"))
for label, ms in (("volsig fused histogram (auto ranges)", fused),
                  ("volsig fused histogram (given |grad f| range)", given),
                  ("one streaming read of the volume", read),
                  ("VTK vtkImageGradientMagnitude", vtk_ms),
                  ("volsig fused, 1 thread, CPU time", fused1_cpu),
                  ("one streaming read, CPU time", read_cpu),
                  ("VTK gradient magnitude, 1 thread, CPU time", vtk_cpu_ms),
                  ("Teem vprobe -q gm (1 thread)", teem.get("vprobe")),
                  ("Teem unu jhisto", teem.get("jhisto"))):
    if ms is not None:
        print("%-44s %10.1f" % (label, ms))
if fused and read:
    print("fused / read          %6.2f   (target <= 3)" % (fused / read))
if fused:
    print("VTK gm / fused        %6.2f" % (vtk_ms / fused))
    print("(a) VTK gm + numpy histogram2d: %.1f ms; / fused %6.2f   (target >= 5)" % (vtk_hist_ms, vtk_hist_ms / fused))
derive = ours.get("BM_GridDerivativesPrewitt/%d/real_time" % N)
if derive:
    print("(b) derive: volsig grid_derivatives %.1f ms, VTK vtkImageGradient + vtkImageGradientMagnitude %.1f ms;"
          " VTK / volsig %5.2f   (target >= 2)" % (derive, vtk_derive_ms, vtk_derive_ms / derive))
if fused1_cpu:
    print("1 thread, CPU time: fused / read %5.2f, VTK gm / fused %5.2f" % (fused1_cpu / read_cpu, vtk_cpu_ms / fused1_cpu))
    if "vprobe" in teem:
        print("Teem (vprobe+jhisto) / fused %6.2f" % ((teem["vprobe"] + teem["jhisto"]) / fused))
