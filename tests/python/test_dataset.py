# SPDX-License-Identifier: MIT
# volsig.Dataset between NumPy, files and VTK: axes, spacing and origin survive (checked by
# VTK's own readers), arrays come back as views of the dataset's storage, and bad input
# raises volsig.Error naming the field.
import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLUnstructuredGridReader

import volsig


def vtk_read(reader_class, path):
    """What VTK's own reader makes of a file volsig wrote."""
    reader = reader_class()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def test_grid_round_trip_keeps_axes_spacing_and_origin(tmp_path, asymmetric):
    ds = volsig.Dataset.from_numpy(asymmetric, spacing=(0.5, 1.0, 2.0), origin=(1.0, 2.0, 3.0), name="density")
    assert ds.kind == "structured"
    assert ds.shape == (3, 4, 5)
    assert ds.spacing == pytest.approx((0.5, 1.0, 2.0))
    assert ds.bounds == pytest.approx((1.0, 3.0, 2.0, 5.0, 3.0, 7.0))
    np.testing.assert_array_equal(ds.values(), asymmetric)

    path = tmp_path / "grid.vti"
    volsig.write(ds, path)
    # VTK's reader is the peer: x fastest, dims (nx, ny, nz).
    image = vtk_read(vtkXMLImageDataReader, path)
    assert image.GetDimensions() == (5, 4, 3)
    assert image.GetSpacing() == pytest.approx((0.5, 1.0, 2.0))
    assert image.GetOrigin() == pytest.approx((1.0, 2.0, 3.0))
    values = vtk_to_numpy(image.GetPointData().GetArray("density"))
    np.testing.assert_array_equal(values.reshape(3, 4, 5), asymmetric)
    # Point (x=4, y=1, z=2) is where VTK puts it, and holds 100·2 + 10·1 + 4.
    pid = image.FindPoint(1.0 + 4 * 0.5, 2.0 + 1 * 1.0, 3.0 + 2 * 2.0)
    assert values[pid] == 214

    back = volsig.read(path)
    assert back.shape == (3, 4, 5)
    assert back.spacing == pytest.approx((0.5, 1.0, 2.0))
    np.testing.assert_array_equal(back.values(), asymmetric)


def test_other_dtypes_are_converted_and_remembered(asymmetric):
    ds = volsig.Dataset.from_numpy(asymmetric.astype(np.uint16))
    np.testing.assert_array_equal(ds.values(), asymmetric)
    assert ds.info()["original_type"] == "uint16"


def test_values_are_read_only_views_of_the_dataset():
    ds = volsig.Dataset.from_numpy(np.random.default_rng(1).random((4, 5, 6)))
    a, b = ds.values(), ds.values()
    assert np.shares_memory(a, b), "each call copied the values"
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1
    del ds  # the view keeps the dataset's storage alive
    assert np.isfinite(a).all() and a.shape == (4, 5, 6)


def test_time_series_from_a_4d_array():
    steps = np.stack([np.full((2, 3, 4), float(t)) for t in range(5)])
    ds = volsig.Dataset.from_numpy(steps, times=[0.0, 0.5, 1.0, 1.5, 2.0])
    assert ds.steps == 5
    assert ds.times == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0])
    assert ds.values(3).min() == 3 and ds.values(3).max() == 3
    with pytest.raises(volsig.Error) as e:
        ds.values(5)
    assert e.value.field == "step"


def test_mesh_round_trip_through_vtu(tmp_path):
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=np.float64)
    tets = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])
    values = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    ds = volsig.Dataset.from_mesh(points, tets, values, name="pressure")
    assert ds.kind == "unstructured"
    np.testing.assert_array_equal(ds.points, points)
    np.testing.assert_array_equal(ds.tets, tets)
    path = tmp_path / "mesh.vtu"
    volsig.write(ds, path)
    grid = vtk_read(vtkXMLUnstructuredGridReader, path)
    np.testing.assert_allclose(vtk_to_numpy(grid.GetPoints().GetData()), points)
    assert grid.GetNumberOfCells() == 2
    ids = [[grid.GetCell(c).GetPointId(i) for i in range(4)] for c in range(2)]
    assert ids == tets.tolist()
    np.testing.assert_array_equal(vtk_to_numpy(grid.GetPointData().GetArray("pressure")), values)


@pytest.mark.parametrize("call, field", [
    (lambda: volsig.Dataset.from_numpy(np.zeros((4, 4))), "values"),
    (lambda: volsig.Dataset.from_numpy(np.zeros((2, 2, 2)), spacing=(1, 1)), "spacing"),
    (lambda: volsig.Dataset.from_numpy(np.array([["a"]] * 2 * 2, dtype=object).reshape(2, 2, 1)), "values"),
    (lambda: volsig.Dataset.from_mesh(np.zeros((3, 3)), np.array([[0, 1, 2, 3]]), np.zeros(3)), "tets"),
    (lambda: volsig.Dataset.from_mesh(np.zeros((4, 3)), np.array([[0, 1, 2, 3]]), np.zeros(5)), "values"),
    (lambda: volsig.Dataset.from_mesh(np.zeros((4, 2)), np.array([[0, 1, 2, 3]]), np.zeros(4)), "points"),
])
def test_bad_arrays_raise_errors_naming_the_field(call, field):
    with pytest.raises(volsig.Error) as e:
        call()
    assert e.value.field == field, str(e.value)


def test_a_missing_file_names_the_file(tmp_path):
    missing = tmp_path / "nothing.nrrd"
    with pytest.raises(volsig.Error) as e:
        volsig.read(missing)
    assert str(missing) in e.value.file or str(missing) in str(e.value)


def test_max_memory_refuses_a_volume_that_would_not_fit(tmp_path):
    # 16³ float32 samples need 16 KiB as volsig's floats: 16 KiB reads, one byte less does not.
    path = tmp_path / "cube.vti"
    volsig.write(volsig.Dataset.from_numpy(np.zeros((16, 16, 16), np.float32)), path)
    assert volsig.read(path, max_memory=16 * 1024).shape == (16, 16, 16)
    assert volsig.read(path, max_memory="16K").shape == (16, 16, 16)
    with pytest.raises(volsig.Error) as e:
        volsig.read(path, max_memory=16 * 1024 - 1)
    assert "--max-memory" in str(e.value) and str(path) in str(e.value)
    for bad in ("lots", 0, -5):
        with pytest.raises(volsig.Error) as e:
            volsig.read(path, max_memory=bad)
        assert e.value.field == "max_memory", str(e.value)
