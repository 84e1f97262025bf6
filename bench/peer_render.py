#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Renders the files volsig_bench_render wrote with VTK's CPU ray casters, with the same
TF, camera, image size, step and thread count, times them, measures the image error
against volsig's small-step reference image, and prints the ratios (docs/PERFORMANCE.md).

Usage: peer_render.py BENCH_DIR   (BENCH_DIR/render.json from volsig_bench_render)
Needs an X display (run-benchmarks starts Xvfb): VTK 9.1 in Debian renders through X.

Grid: vtkFixedPointVolumeRayCastMapper, sample distance = volsig's step in world units,
automatic sample/image distance adjustment off, shading on with volsig's ambient /
diffuse / specular / shininess (VTK: headlight, one-sided, quantised normals). Mesh:
vtkUnstructuredGridVolumeRayCastMapper (Bunyk traversal) with partial pre-integration
(exact for piecewise-linear TFs along each tet segment), no shading.
Timings: the first render is left out (VTK builds its gradient tables, space-leaping
volume and traversal structures there); best of the next `repeat` renders."""
import json, math, os, sys, time

import numpy as np
import vtk
from vtk.util import numpy_support

folder = sys.argv[1]
spec = json.load(open(os.path.join(folder, "render.json")))


def read_rgb8(path, w, h):
    return np.fromfile(os.path.join(folder, path), dtype=np.uint8).reshape(h, w, 3)


def rmse8(a, b):
    d = a.astype(np.float64) / 255.0 - b.astype(np.float64) / 255.0
    return math.sqrt(float(np.mean(d * d)))


def transfer_function(case):
    ctf, otf = vtk.vtkColorTransferFunction(), vtk.vtkPiecewiseFunction()
    for x, r, g, b in case["tf"]["colour"]:
        ctf.AddRGBPoint(x, r, g, b)
    for x, a in case["tf"]["opacity"]:
        otf.AddPoint(x, a)
    return ctf, otf


def volume_property(case):
    ctf, otf = transfer_function(case)
    p = vtk.vtkVolumeProperty()
    p.SetColor(ctf)
    p.SetScalarOpacity(otf)
    p.SetInterpolationTypeToLinear()
    # volsig's α is the opacity of one reference step (Δs₀); VTK's of one unit distance.
    p.SetScalarOpacityUnitDistance(case["reference_step_world"])
    light = case["lighting"]
    if light["enabled"]:
        p.ShadeOn()
        p.SetAmbient(light["ambient"])
        p.SetDiffuse(light["diffuse"])
        p.SetSpecular(light["specular"])
        p.SetSpecularPower(light["shininess"])
    else:
        p.ShadeOff()
    return p


def read_input(case):
    path = os.path.join(folder, case["file"])
    reader = vtk.vtkXMLImageDataReader() if case["kind"] == "grid" else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    data.GetPointData().SetActiveScalars(case["array"])
    return data


def make_mapper(case, data, threads):
    if case["kind"] == "grid":
        m = vtk.vtkFixedPointVolumeRayCastMapper()
        m.SetSampleDistance(case["step_world"])
        m.LockSampleDistanceToInputSpacingOff()
    else:
        m = vtk.vtkUnstructuredGridVolumeRayCastMapper()
        m.SetRayIntegrator(vtk.vtkUnstructuredGridPartialPreIntegration())
    m.AutoAdjustSampleDistancesOff()
    m.SetImageSampleDistance(1.0)
    m.SetNumberOfThreads(threads)
    m.SetInputData(data)
    return m


def set_camera(ren, cam):
    c = ren.GetActiveCamera()
    c.SetPosition(*cam["eye"])
    c.SetFocalPoint(*cam["look_at"])
    c.SetViewUp(*cam["up"])
    if cam["orthographic"]:
        c.ParallelProjectionOn()
        c.SetParallelScale(cam["half_height"])
    else:
        c.ParallelProjectionOff()
        c.SetViewAngle(cam["fov_y"])
    ren.ResetCameraClippingRange()


def grab(rw, w, h):
    f = vtk.vtkWindowToImageFilter()
    f.SetInput(rw)
    f.SetInputBufferTypeToRGB()
    f.ReadFrontBufferOff()
    f.Update()
    img = numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars())
    return np.flipud(img.reshape(h, w, 3))  # VTK's rows go bottom to top


def run_vtk(case, data, threads, repeat):
    vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
    cam = case["camera"]
    w, h = cam["width"], cam["height"]
    ren = vtk.vtkRenderer()
    ren.SetBackground(0, 0, 0)
    rw = vtk.vtkRenderWindow()
    rw.SetSize(w, h)
    rw.SetMultiSamples(0)
    rw.AddRenderer(ren)
    vol = vtk.vtkVolume()
    vol.SetMapper(make_mapper(case, data, threads))
    vol.SetProperty(volume_property(case))
    ren.AddVolume(vol)
    set_camera(ren, cam)
    s = time.perf_counter()
    rw.Render()  # builds VTK's caches: reported, not compared
    first = time.perf_counter() - s
    times = []
    for _ in range(repeat):
        ren.GetActiveCamera().Modified()
        s = time.perf_counter()
        rw.Render()
        times.append(time.perf_counter() - s)
    img = grab(rw, w, h)
    rw.Finalize()
    return {"first_s": first, "best_s": min(times), "all_s": times}, img


results = {"threads": spec["threads"], "cases": {}}
for name, case in spec["cases"].items():
    cam = case["camera"]
    w, h = cam["width"], cam["height"]
    ref = read_rgb8(case["images"]["reference"], w, h)
    ours = read_rgb8(case["images"]["default"], w, h)
    data = read_input(case)
    out = {"vtk": {}, "rmse_ours": rmse8(ours, ref)}
    for threads in sorted(int(k) for k in case["ours"]):
        t, img = run_vtk(case, data, threads, case["repeat"])
        out["vtk"][str(threads)] = t
        if threads == spec["threads"]:
            out["rmse_vtk"] = rmse8(img, ref)
            img.tofile(os.path.join(folder, name + "_vtk.rgb"))
            vtk_png = vtk.vtkPNGWriter()
            im = vtk.vtkImageData()
            im.SetDimensions(w, h, 1)
            arr = numpy_support.numpy_to_vtk(np.flipud(img).reshape(-1, 3).copy(), deep=1)
            im.GetPointData().SetScalars(arr)
            vtk_png.SetInputData(im)
            vtk_png.SetFileName(os.path.join(folder, name + "_vtk.png"))
            vtk_png.Write()
    results["cases"][name] = out

json.dump(results, open(os.path.join(folder, "peer_render.json"), "w"), indent=1)

print("\n%-34s %8s %10s %10s %8s %9s %9s" % ("rendering (%d threads max)" % spec["threads"], "threads",
                                            "volsig ms", "VTK ms", "ratio", "RMSE ours", "RMSE VTK"))
for name, case in spec["cases"].items():
    out = results["cases"][name]
    for threads in sorted(int(k) for k in case["ours"]):
        mine = case["ours"][str(threads)]["best_s"]
        peer = out["vtk"][str(threads)]["best_s"]
        print("%-34s %8d %10.1f %10.1f %8.2f %9.4f %9.4f" % (
            case["label"], threads, mine * 1e3, peer * 1e3, peer / mine, out["rmse_ours"], out["rmse_vtk"]))
    print("%-34s first VTK render %.1f ms (%d threads), target ratio >= %g" % (
        "", out["vtk"][str(spec["threads"])]["first_s"] * 1e3, spec["threads"], case["target_ratio"]))
for p in spec.get("progressive", []):
    print("progressive %dx%d, subsample %d, %d threads: %.1f ms (target < 50 ms)" % (
        p["width"], p["height"], p["subsample"], p["threads"], p["best_s"] * 1e3))
