#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""What a user waits for: from a file on disk to the first shaded 512² image, volsig
against VTK (docs/PERFORMANCE.md, "From the file to the first image").

Usage: file_to_first_image.py VOLSIG WORK_DIR [THREADS]

The 256³ float sphere as a raw NRRD (64 MiB; made by `volsig synth`, rewritten raw by
Teem's `unu`), with volsig's automatic boundary TF (`volsig tf auto`) for both:
- volsig: the whole `volsig render FILE --tf TF -o out.png` process (start, read,
  gradients, caster set-up, the frame, the PNG), best of 3;
- VTK: vtkNrrdReader + vtkFixedPointVolumeRayCastMapper with shading, the same TF points,
  step (0.5 voxel) and threads, timed inside a fresh Python process from the reader's
  creation to the end of the first Render (Python's start and VTK's imports, which a VTK
  user waits for too, are left out: this favours VTK), best of 3.
Needs an X display for VTK (run-benchmarks starts Xvfb). The file is in the page cache
for both (each side runs once before it is timed)."""
import json, os, subprocess, sys, time

VTK_CHILD = r'''
import json, sys, time
# The modules themselves, not `import vtk` (whose vtkIOMPIImage turns vtkNrrdReader into
# vtkPNrrdReader, which stops outside mpirun).
from vtkmodules.vtkIOImage import vtkNrrdReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkCommonCore import vtkMultiThreader
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the render window's factory)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401 (the volume's; without it VTK crashes)
path, tf_path, threads = sys.argv[1], sys.argv[2], int(sys.argv[3])
tf = json.load(open(tf_path))
vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
start = time.perf_counter()
reader = vtkNrrdReader()
reader.SetFileName(path)
reader.Update()
image = reader.GetOutput()
lo, hi = tf["range"]
spacing = min(image.GetSpacing())
ctf, otf = vtkColorTransferFunction(), vtkPiecewiseFunction()
for x, r, g, b in tf["colour"]:
    ctf.AddRGBPoint(lo + x * (hi - lo), r, g, b)
for x, a in tf["opacity"]:
    otf.AddPoint(lo + x * (hi - lo), a)
prop = vtkVolumeProperty()
prop.SetColor(ctf)
prop.SetScalarOpacity(otf)
prop.SetInterpolationTypeToLinear()
prop.SetScalarOpacityUnitDistance(spacing)  # volsig's alpha: per reference step of a voxel
prop.ShadeOn()
mapper = vtkFixedPointVolumeRayCastMapper()
mapper.SetSampleDistance(0.5 * spacing)
mapper.LockSampleDistanceToInputSpacingOff()
mapper.AutoAdjustSampleDistancesOff()
mapper.SetImageSampleDistance(1.0)
mapper.SetNumberOfThreads(threads)
mapper.SetInputData(image)
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
ren = vtkRenderer()
ren.AddVolume(volume)
window = vtkRenderWindow()
window.SetSize(512, 512)
window.SetMultiSamples(0)
window.AddRenderer(ren)
ren.ResetCamera()
ren.GetActiveCamera().Azimuth(30)
ren.GetActiveCamera().Elevation(20)
ren.ResetCameraClippingRange()
window.Render()
print(time.perf_counter() - start)
window.Finalize()
'''


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def main():
    volsig, work = sys.argv[1], sys.argv[2]
    threads = int(sys.argv[3]) if len(sys.argv) > 3 else os.cpu_count()
    os.makedirs(work, exist_ok=True)
    gz, raw = os.path.join(work, "sphere256_gz.nrrd"), os.path.join(work, "sphere256_raw.nrrd")
    tf_doc, tf_points = os.path.join(work, "sphere256_tf.json"), os.path.join(work, "sphere256_tf_points.json")
    if not os.path.exists(raw):
        run([volsig, "synth", "sphere", "--grid", "256", "-o", gz])
        run(["teem-unu", "save", "-i", gz, "-o", raw, "-e", "raw", "-f", "nrrd"])
    run([volsig, "tf", "auto", raw, "-o", tf_doc])
    doc = json.load(open(tf_doc))
    tf = next(t for t in doc["tfs"] if t["id"] == doc["output"])
    space = next(s for s in doc["spaces"] if s["id"] == tf["space"])
    axis = space["axes"][0]
    json.dump({"range": [axis["min"], axis["max"]], "colour": tf["colour"], "opacity": tf["opacity"]},
              open(tf_points, "w"))

    out = os.path.join(work, "first_image.png")
    ours_cmd = [volsig, "render", raw, "--tf", tf_doc, "-o", out, "--size", "512x512", "--threads", str(threads)]
    run(ours_cmd)  # the page cache and the libraries, for both sides alike
    ours = []
    for _ in range(3):
        s = time.perf_counter()
        run(ours_cmd)
        ours.append(time.perf_counter() - s)
    child = [sys.executable, "-c", VTK_CHILD, raw, tf_points, str(threads)]
    run(child)
    theirs, whole = [], []
    for _ in range(3):
        s = time.perf_counter()
        theirs.append(float(run(child).stdout.strip().splitlines()[-1]))
        whole.append(time.perf_counter() - s)
    print("\n%-44s %10s %10s %8s" % ("file -> first 512^2 image (%d threads)" % threads, "volsig s", "VTK s",
                                        "VTK/volsig"))
    print("%-44s %10.3f %10.3f %8.2f" % ("256^3 float sphere, raw NRRD, shaded", min(ours), min(theirs),
                                         min(theirs) / min(ours)))
    print("%-44s %10s %10.3f" % ("  VTK's whole process (Python, imports)", "", min(whole)))
    print("  target: VTK/volsig >= 2")


main()
