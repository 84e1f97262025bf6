# SPDX-License-Identifier: MIT
# NIfTI, OpenFOAM, EnSight and Exodus II as volsig reads them, checked against references
# volsig did not make: the NIfTI header and voxels parsed here with struct and numpy from
# the published layout, and VTK's own readers and filters for the simulation formats.
import gzip
import struct

import numpy as np
import pytest

import volsig
from conftest import DATA, ROOT, shared_file

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

NIFTI_TYPES = {2: np.uint8, 4: np.int16, 8: np.int32, 16: np.float32, 64: np.float64,
               256: np.int8, 512: np.uint16, 768: np.uint32}


def nifti1(path):
    """(voxels as (t, z, y, x) in stored units, slope, intercept, 3×4 sform) from the bytes."""
    raw = path.read_bytes()
    if path.suffix == ".gz":
        raw = gzip.decompress(raw)
    e = "<" if struct.unpack("<i", raw[:4])[0] == 348 else ">"
    dim = struct.unpack(e + "8h", raw[40:56])
    datatype = struct.unpack(e + "h", raw[70:72])[0]
    offset = int(struct.unpack(e + "f", raw[108:112])[0])
    slope, inter = struct.unpack(e + "2f", raw[112:120])
    sform_code = struct.unpack(e + "h", raw[254:256])[0]
    srow = np.array(struct.unpack(e + "12f", raw[280:328]), dtype=np.float64).reshape(3, 4)
    assert sform_code > 0, "these files carry an sform"
    shape = [max(1, d) for d in dim[1:5]]
    dtype = np.dtype(NIFTI_TYPES[datatype]).newbyteorder(e)
    count = int(np.prod(shape))
    voxels = np.frombuffer(raw, dtype=dtype, count=count, offset=offset).reshape(shape[::-1])
    return voxels, slope, inter, srow


@pytest.mark.parametrize("name", ["anatomical.nii", "functional.nii", "example4d.nii.gz"])
def test_nifti_voxels_sit_where_the_sform_puts_them(name):
    path = shared_file(f"nifti/{name}")
    voxels, slope, inter, srow = nifti1(path)
    real = voxels.astype(np.float64) * (slope if slope != 0 else 1) + (inter if slope != 0 else 0)
    data = volsig.read(path)
    assert data.steps == voxels.shape[0]
    o, d, s = np.array(data.origin), np.asarray(data.direction), np.array(data.spacing)
    # Every voxel of the file: its world position by the sform, then the volsig node at
    # that position, which must hold the voxel's value.
    t, z, y, x = np.meshgrid(*[np.arange(n) for n in voxels.shape], indexing="ij")
    world = srow[:, :3] @ np.stack([x.ravel(), y.ravel(), z.ravel()]) + srow[:, 3:4]
    index = (d.T @ (world - o[:, None])) / s[:, None]
    nearest = np.rint(index)
    assert np.abs(index - nearest).max() < 1e-3, "a voxel falls between volsig's nodes"
    nx, ny, nz = data.shape[::-1]
    i, j, k = nearest.astype(int)
    assert i.min() == 0 and i.max() == nx - 1 and j.max() == ny - 1 and k.max() == nz - 1
    for step in range(data.steps):
        got = np.asarray(data.values(step))
        sel = t.ravel() == step
        np.testing.assert_allclose(got[k[sel], j[sel], i[sel]], real[t.ravel()[sel], z.ravel()[sel], y.ravel()[sel], x.ravel()[sel]],
                                   rtol=2e-7, atol=1e-3)


def test_nifti_time_points_are_steps_in_seconds():
    data = volsig.read(shared_file("nifti/functional.nii"))
    # pixdim[4] = 2 with seconds as the unit: one step every 2 s.
    assert data.times == pytest.approx([2.0 * n for n in range(20)])


def foam_reader(t):
    r = vtk.vtkOpenFOAMReader()
    r.SetFileName(str(DATA / "openfoam_flange" / "flange.foam"))
    r.CreateCellToPointOn()
    r.SkipZeroTimeOff()
    r.UpdateInformation()
    r.UpdateTimeStep(t)
    r.Update()
    return r.GetOutput().GetBlock(0)


def test_openfoam_case_is_every_written_time_on_the_points_paraview_shows():
    shared_file("openfoam_flange/flange.foam")
    data = volsig.read(DATA / "openfoam_flange")
    assert data.kind == "unstructured"
    assert data.steps == 31
    assert data.times == pytest.approx([0.1 * n for n in range(31)])
    for step, t in [(0, 0.0), (10, 1.0), (30, 3.0)]:
        mesh = foam_reader(t)
        np.testing.assert_array_equal(np.asarray(data.points), vtk_to_numpy(mesh.GetPoints().GetData()))
        np.testing.assert_array_equal(np.asarray(data.values(step)),
                                      vtk_to_numpy(mesh.GetPointData().GetArray("T")))


def test_openfoam_gradient_exists_only_where_openfoam_wrote_it():
    shared_file("openfoam_flange/flange.foam")
    data = volsig.read(DATA / "openfoam_flange" / "flange.foam", array="gradTx")
    assert data.times == pytest.approx([1.0, 2.0, 3.0])


def test_openfoam_split_fills_each_cell_exactly_and_conforms():
    shared_file("openfoam_flange/flange.foam")
    data = volsig.read(DATA / "openfoam_flange" / "flange.foam")
    mesh = foam_reader(0.0)
    sizes = vtk.vtkCellSizeFilter()
    sizes.SetInputData(mesh)
    sizes.ComputeVolumeOn()
    sizes.Update()
    cell_volume = vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Volume")).sum()
    p, t = np.asarray(data.points), np.asarray(data.tets).astype(np.int64)
    a, b, c, d = (p[t[:, n]] for n in range(4))
    tet_volume = np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6
    # The flange's hexahedra are slightly warped (non-planar faces), and a warped cell's
    # volume depends on how its faces are cut: VTK's cell sizes cut them otherwise, so the
    # totals agree to the warp (0.1 %), not to rounding; the count catches a lost cell.
    assert tet_volume == pytest.approx(cell_volume, rel=2e-3)
    types = [mesh.GetCellType(n) for n in range(mesh.GetNumberOfCells())]
    assert len(t) == 6 * types.count(vtk.VTK_HEXAHEDRON) + 3 * types.count(vtk.VTK_WEDGE)
    # Every triangle inside the mesh is shared by exactly two tets; only the outer
    # surface's triangles are single, two per outer quadrilateral face.
    faces = np.sort(np.concatenate([t[:, [1, 2, 3]], t[:, [0, 2, 3]], t[:, [0, 1, 3]], t[:, [0, 1, 2]]]), axis=1)
    _, counts = np.unique(faces, axis=0, return_counts=True)
    assert counts.max() == 2
    surface = vtk.vtkGeometryFilter()
    surface.SetInputData(mesh)
    surface.Update()
    polys = surface.GetOutput()
    expected = sum(polys.GetCell(n).GetNumberOfPoints() - 2 for n in range(polys.GetNumberOfCells()))
    assert (counts == 1).sum() == expected


def test_ensight_case_matches_the_openfoam_case_it_was_written_from():
    shared_file("openfoam_flange/EnSight/flange.case")
    data = volsig.read(DATA / "openfoam_flange" / "EnSight" / "flange.case")
    assert data.steps == 26
    assert data.times == pytest.approx([0.5 + 0.1 * n for n in range(26)])
    # foamToEnsight wrote OpenFOAM's cell T; volsig averages it to the points as VTK's
    # vtkCellDataToPointData does, so the peer is that filter on OpenFOAM's own read.
    for step, t in [(0, 0.5), (25, 3.0)]:
        mesh = foam_reader(t)
        mesh.GetPointData().Initialize()
        to_points = vtk.vtkCellDataToPointData()
        to_points.SetInputData(mesh)
        to_points.Update()
        expected = vtk_to_numpy(to_points.GetOutput().GetPointData().GetArray("T"))
        np.testing.assert_allclose(np.asarray(data.values(step)), expected, rtol=2e-6)


EXODUS_WRITER = """
import sys, vtk
from vtk.util.vtkAlgorithm import VTKPythonAlgorithmBase
out = sys.argv[1]

def mesh(t):
    # Tets on [0, 1]³ and hexes on [1, 2] × [0, 1]², sharing the 9 nodes on x = 1; the
    # writer puts each cell type in an element block of its own. f = x + 10·t.
    right = vtk.vtkImageData(); right.SetDimensions(3, 3, 3); right.SetOrigin(1, 0, 0); right.SetSpacing(0.5, 0.5, 0.5)
    left = vtk.vtkImageData(); left.SetDimensions(3, 3, 3); left.SetSpacing(0.5, 0.5, 0.5)
    tets = vtk.vtkDataSetTriangleFilter(); tets.SetInputData(left); tets.Update()
    join = vtk.vtkAppendFilter(); join.MergePointsOn(); join.AddInputData(tets.GetOutput()); join.AddInputData(right); join.Update()
    ug = join.GetOutput()
    f = vtk.vtkDoubleArray(); f.SetName("f")
    for i in range(ug.GetNumberOfPoints()):
        f.InsertNextValue(ug.GetPoint(i)[0] + 10 * t)
    ug.GetPointData().AddArray(f)
    return ug

class Source(VTKPythonAlgorithmBase):
    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1, outputType="vtkUnstructuredGrid")
    def RequestInformation(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        info.Set(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS(), [0.0, 0.5, 1.0], 3)
        info.Set(vtk.vtkStreamingDemandDrivenPipeline.TIME_RANGE(), [0.0, 1.0], 2)
        return 1
    def RequestData(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        vtk.vtkUnstructuredGrid.GetData(outInfo).ShallowCopy(mesh(info.Get(vtk.vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP())))
        return 1

source = Source()
w = vtk.vtkExodusIIWriter()
w.SetInputConnection(source.GetOutputPort())
w.SetFileName(out)
w.WriteAllTimeStepsOn()
w.Write()
r = vtk.vtkExodusIIReader(); r.SetFileName(out); r.UpdateInformation()
assert r.GetNumberOfElementBlockArrays() == 2 and r.GetNumberOfTimeSteps() == 3
"""


def test_exodus_written_by_vtk_reads_as_one_mesh_with_its_time_steps(tmp_path):
    import subprocess
    import sys
    path = tmp_path / "blocks.exo"
    subprocess.run([sys.executable, "-c", EXODUS_WRITER, str(path)], check=True, capture_output=True)
    data = volsig.read(path, array="f")
    assert data.times == pytest.approx([0.0, 0.5, 1.0])
    p = np.asarray(data.points)
    # 27 + 27 nodes, the 9 on x = 1 shared by both blocks.
    assert len(p) == 45
    t = np.asarray(data.tets).astype(np.int64)
    a, b, c, d = (p[t[:, n]] for n in range(4))
    volume = np.abs(np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))).sum() / 6
    assert volume == pytest.approx(2.0)
    for step, time in enumerate([0.0, 0.5, 1.0]):
        np.testing.assert_allclose(np.asarray(data.values(step)), p[:, 0] + 10 * time, rtol=1e-6)


def write_dicom(volume, folder, *extra):
    import subprocess
    import sys
    script = ROOT / "scripts" / "volume-to-dicom"
    subprocess.run([sys.executable, str(script), str(volume), str(folder), *map(str, extra)],
                   check=True, capture_output=True)


def test_dicom_ct_series_in_shuffled_files_equals_the_metaimage_it_was_written_from(tmp_path):
    pytest.importorskip("pydicom")
    mha = shared_file("lidc2/LIDC2.mha")
    # Stored as value + 1024 with RescaleIntercept −1024: only a reader that applies the
    # rescale gets the MetaImage's values back, and only one that sorts by position
    # gets its slices in order (the file names and InstanceNumbers are shuffled).
    write_dicom(mha, tmp_path / "ct", "--shuffle", 11)
    ct = volsig.read(tmp_path / "ct")
    ref = volsig.read(mha)
    assert ct.shape == ref.shape
    np.testing.assert_allclose(ct.spacing, ref.spacing, rtol=1e-9)
    np.testing.assert_allclose(ct.origin, ref.origin, atol=1e-9)
    np.testing.assert_allclose(ct.direction, ref.direction, atol=1e-9)
    np.testing.assert_array_equal(np.asarray(ct.values(0)), np.asarray(ref.values(0)))
    a = volsig.histogram(ct, bins=(64, 64))
    b = volsig.histogram(ref, bins=(64, 64))
    np.testing.assert_array_equal(a.counts, b.counts)
    # The same slices given as a list of files read as one volume, not a time series.
    files = sorted((tmp_path / "ct").iterdir())
    listed = volsig.read([str(f) for f in files])
    assert listed.steps == 1
    np.testing.assert_array_equal(np.asarray(listed.values(0)), np.asarray(ref.values(0)))


def test_dicom_rescale_slope_gives_real_units(tmp_path):
    pytest.importorskip("pydicom")
    values = np.arange(4 * 5 * 6, dtype=np.float32).reshape(4, 5, 6) * 2.5 - 300
    vti = tmp_path / "v.vti"
    volsig.write(volsig.Dataset.from_numpy(values, spacing=(0.5, 0.75, 2.0), origin=(1, 2, 3)), vti)
    write_dicom(vti, tmp_path / "s", "--slope", 2.5, "--intercept", -300, "--shuffle", 2)
    got = volsig.read(tmp_path / "s")
    np.testing.assert_array_equal(np.asarray(got.values(0)), values)
    assert got.spacing == pytest.approx((0.5, 0.75, 2.0))
    assert got.origin == pytest.approx((1, 2, 3))


def test_dicom_folder_with_a_missing_slice_or_two_series_is_refused(tmp_path, cli):
    pytest.importorskip("pydicom")
    import shutil
    import subprocess
    values = np.zeros((6, 4, 4), dtype=np.float32)
    vti = tmp_path / "v.vti"
    volsig.write(volsig.Dataset.from_numpy(values), vti)
    write_dicom(vti, tmp_path / "gap")
    (tmp_path / "gap" / "IM00003.dcm").unlink()
    write_dicom(vti, tmp_path / "two")
    write_dicom(vti, tmp_path / "other")
    for f in (tmp_path / "other").iterdir():
        shutil.copy(f, tmp_path / "two" / ("B" + f.name))
    for folder, field in [("gap", "missing slice"), ("two", "2 series")]:
        with pytest.raises(subprocess.CalledProcessError) as e:
            cli("info", tmp_path / folder)
        assert e.value.returncode == 2
        lines = e.value.stderr.strip().splitlines()
        assert len(lines) == 1 and str(tmp_path / folder) in lines[0] and field in lines[0], lines


@pytest.mark.parametrize("keep, message", [(200, "crashed"), (5000, "PixelData")])
def test_a_truncated_dicom_slice_is_one_error_line(tmp_path, cli, keep, message):
    # Cut in its header, GDCM (built with assertions) aborts: volsig's dry run in a child
    # turns that into an error. Cut in its pixels, GDCM reads zeros: volsig checks sizes.
    pytest.importorskip("pydicom")
    import subprocess
    vti = tmp_path / "v.vti"
    volsig.write(volsig.Dataset.from_numpy(np.zeros((3, 64, 64), dtype=np.float32)), vti)
    write_dicom(vti, tmp_path / "s")
    first = sorted((tmp_path / "s").iterdir())[0]
    first.write_bytes(first.read_bytes()[:keep])
    with pytest.raises(subprocess.CalledProcessError) as e:
        cli("info", tmp_path / "s")
    assert e.value.returncode == 2
    lines = e.value.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and first.name in lines[0], lines


QUADRATIC_SURFACE_BLOCK = """
import sys, vtk
img = vtk.vtkImageData(); img.SetDimensions(3, 3, 3); img.SetSpacing(0.5, 0.5, 0.5)
tets = vtk.vtkDataSetTriangleFilter(); tets.SetInputData(img); tets.Update()
ug = vtk.vtkUnstructuredGrid(); ug.DeepCopy(tets.GetOutput())
pts = ug.GetPoints(); base = pts.GetNumberOfPoints()
for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0.5, 0, 0), (0.5, 0.5, 0), (0, 0.5, 0)]:
    pts.InsertNextPoint(p)
ids = vtk.vtkIdList()
for i in range(6):
    ids.InsertNextId(base + i)
ug.InsertNextCell(vtk.VTK_QUADRATIC_TRIANGLE, ids)
f = vtk.vtkDoubleArray(); f.SetName("f")
for i in range(ug.GetNumberOfPoints()):
    f.InsertNextValue(ug.GetPoint(i)[0])
ug.GetPointData().AddArray(f)
w = vtk.vtkExodusIIWriter(); w.SetInputData(ug); w.SetFileName(sys.argv[1]); w.Write()
"""


def test_a_quadratic_surface_block_is_left_out_of_the_volume(tmp_path):
    # Cell type ids do not follow dimension: a quadratic triangle (22) is 2D, and a block of
    # them (a boundary patch) must be left out, not refused as an unsupported volume cell.
    import subprocess
    import sys
    path = tmp_path / "with_surface.exo"
    subprocess.run([sys.executable, "-c", QUADRATIC_SURFACE_BLOCK, str(path)], check=True, capture_output=True)
    data = volsig.read(path, array="f")
    assert len(np.asarray(data.tets)) == 8 * 5  # the 8 voxels' tets only
    p = np.asarray(data.points)
    np.testing.assert_allclose(np.asarray(data.values(0)), p[:, 0], rtol=1e-6)
