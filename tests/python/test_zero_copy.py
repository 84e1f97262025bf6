# SPDX-License-Identifier: MIT
# Arrays in without copies: a C-contiguous float32 array is the dataset's storage (the same
# memory, kept alive exactly as long as the dataset), other layouts are converted once, and
# every result of a borrowed dataset equals that of a copied one.
import gc
import weakref

import numpy as np
import pytest

import volsig


def blurred_ball(n=24):
    """A smooth ball, float32, (nz, ny, nx); its histograms have many filled bins."""
    z, y, x = np.meshgrid(*(np.linspace(-1, 1, n),) * 3, indexing="ij")
    return (1 / (1 + np.exp(12 * (np.sqrt(x * x + y * y + z * z) - 0.6)))).astype(np.float32)


def test_a_float32_array_is_used_in_place():
    a = blurred_ball()
    ds = volsig.Dataset.from_numpy(a)
    assert np.shares_memory(ds.values(), a)
    assert ds.values().ctypes.data == a.ctypes.data


@pytest.mark.parametrize("make", [
    lambda a: a.astype(np.float64),             # another dtype
    lambda a: np.asfortranarray(a),             # not C-contiguous
    lambda a: a[:, :, ::-1],                    # a strided view
])
def test_other_layouts_are_converted_once(make):
    a = blurred_ball()
    b = make(a)
    ds = volsig.Dataset.from_numpy(b)
    assert not np.shares_memory(ds.values(), b)
    np.testing.assert_array_equal(ds.values(), b.astype(np.float32))


def test_copy_true_copies():
    a = blurred_ball()
    ds = volsig.Dataset.from_numpy(a, copy=True)
    assert not np.shares_memory(ds.values(), a)
    a[:] = 0  # the dataset has its own values
    assert ds.values().max() > 0.9


def test_the_array_lives_exactly_as_long_as_the_dataset():
    a = blurred_ball()
    watch = weakref.ref(a)
    ds = volsig.Dataset.from_numpy(a)
    del a
    gc.collect()
    assert watch() is not None, "the dataset let go of memory it reads"
    h = volsig.histogram(ds, bins=32)  # still readable
    assert h.samples == 24 ** 3
    view = ds.values()
    del ds
    gc.collect()
    assert watch() is not None, "a view of the values outlives the dataset and needs the array"
    del view
    gc.collect()
    assert watch() is None, "the array leaked"


def test_a_series_borrows_every_step():
    steps = np.stack([blurred_ball() * (1 + 0.1 * t) for t in range(3)])
    ds = volsig.Dataset.from_numpy(steps, times=[0.0, 0.5, 1.0])
    for t in range(3):
        assert np.shares_memory(ds.values(t), steps[t])


def test_a_mesh_borrows_its_values():
    rng = np.random.default_rng(4)
    points = rng.random((200, 3))
    tets = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])
    values = points[:, 0].astype(np.float32)
    ds = volsig.Dataset.from_mesh(points, tets, values)
    assert np.shares_memory(ds.values(), values)


def test_borrowed_and_copied_datasets_give_the_same_results(tmp_path):
    a = blurred_ball()
    borrowed = volsig.Dataset.from_numpy(a, spacing=(0.5, 1.0, 2.0))
    copied = volsig.Dataset.from_numpy(a, spacing=(0.5, 1.0, 2.0), copy=True)
    for keywords in [dict(bins=64), dict(bins=64, smooth=2), dict(y="d2", bins=32), dict(y=None, bins=50)]:
        np.testing.assert_array_equal(volsig.histogram(borrowed, **keywords).counts,
                                      volsig.histogram(copied, **keywords).counts)
    d1, d2 = volsig.derive(borrowed), volsig.derive(copied)
    for key in ["values", "gx", "gy", "gz", "gradmag", "d2"]:
        np.testing.assert_array_equal(d1[key], d2[key])
    np.testing.assert_array_equal(volsig.smooth(borrowed, 3), volsig.smooth(copied, 3))
    # Writing a file reads the borrowed memory; VTK's reader sees the same values.
    volsig.write(borrowed, tmp_path / "b.vti")
    np.testing.assert_array_equal(volsig.read(tmp_path / "b.vti").values(), a)
    np.testing.assert_array_equal(a, blurred_ball())  # and nothing wrote to the array
