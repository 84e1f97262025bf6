# SPDX-License-Identifier: MIT
# histogram(), derive() and smooth() against NumPy's own histogram2d and gradient, and
# against the volsig command line on a real file.
import resource

import numpy as np
import pytest

import volsig
from conftest import shared_file


def integer_field(seed=3, shape=(12, 10, 9)):
    return np.random.default_rng(seed).integers(0, 21, size=shape).astype(np.float32)


def test_value_gradmag_histogram_equals_numpy_histogram2d():
    # Integer values on a unit grid: central differences are multiples of ½ and |∇f| is
    # either exact (a perfect square) or far (≥ 1e-3) from every integer bin edge, so the
    # float32 library and float64 NumPy must agree bin for bin.
    f = integer_field()
    ds = volsig.Dataset.from_numpy(f)
    h = volsig.histogram(ds, x="value", y="gradmag", bins=(21, 40), range_x=(0, 21), range_y=(0, 40),
                         gradient="central", second="none")
    gz, gy, gx = np.gradient(f.astype(np.float64), edge_order=1)
    mag = np.sqrt(gx * gx + gy * gy + gz * gz)
    expected, ex, ey = np.histogram2d(f.ravel(), mag.ravel(), bins=(21, 40), range=((0, 21), (0, 40)))
    assert h.counts.shape == (21, 40)
    np.testing.assert_array_equal(h.counts, expected.astype(np.uint64))
    np.testing.assert_allclose(h.edges[0], ex)
    np.testing.assert_allclose(h.edges[1], ey)
    assert h.samples == f.size
    assert h.gradient == "central"


def test_1d_value_histogram_equals_numpy_histogram():
    f = np.random.default_rng(5).normal(size=(20, 20, 20)).astype(np.float32)
    ds = volsig.Dataset.from_numpy(f)
    h = volsig.histogram(ds, x="value", y=None, bins=64, range_x=(-3, 3))
    expected, edges = np.histogram(f.astype(np.float64).ravel(), bins=64, range=(-3, 3))
    np.testing.assert_array_equal(h.counts, expected)
    assert h.out_of_range == int(np.sum(np.abs(f) > 3))


def test_a_vanishing_gradient_tail_goes_to_the_overflow_row():
    # A ramp with three spikes: the spikes' neighbours have |∇f| hundreds of times the
    # ramp's, a vanishing tail (METHODS.md §5). The overflow row must hold exactly those
    # samples, binned over value as numpy.histogram bins them; "exact" keeps them all.
    z, y, x = np.mgrid[0:40, 0:40, 0:40].astype(np.float32)
    f = (x + 0.5 * y + 0.25 * z) / 40
    for p in ((10, 10, 10), (20, 25, 30), (30, 5, 12)):
        f[p] = 500
    ds = volsig.Dataset.from_numpy(np.ascontiguousarray(f))
    h = volsig.histogram(ds, bins=(32, 32), gradient="central", second="none")
    g = np.asarray(volsig.derive(ds, gradient="central", second="none")["gradmag"]).ravel()
    assert h.clipped == [False, True]
    top = h.ranges[1][1]
    beyond = g > top
    assert 0 < beyond.sum() <= f.size * 0.0005
    expected, _ = np.histogram(f.ravel()[beyond], bins=h.edges[0])
    np.testing.assert_array_equal(h.overflow, expected)
    assert h.underflow.sum() == 0
    assert h.out_of_range == beyond.sum()
    exact = volsig.histogram(ds, bins=(32, 32), gradient="central", second="none", range_y="exact")
    assert exact.clipped == [False, False]
    assert exact.ranges[1] == h.exact_ranges[1] == (0.0, pytest.approx(float(g.max())))
    assert exact.overflow.sum() == 0 and exact.out_of_range == 0


def test_counts_are_a_read_only_view():
    ds = volsig.Dataset.from_numpy(integer_field())
    h = volsig.histogram(ds, bins=16)
    c = h.counts
    assert np.shares_memory(c, h.counts)
    assert not c.flags.writeable
    del h
    assert int(c.sum()) == integer_field().size


def test_derive_central_equals_numpy_gradient_on_anisotropic_grid():
    f = np.random.default_rng(7).random((6, 7, 8)).astype(np.float32)
    spacing = (0.5, 2.0, 3.0)  # x, y, z
    d = volsig.derive(volsig.Dataset.from_numpy(f, spacing=spacing), gradient="central", second="none")
    gz, gy, gx = np.gradient(f.astype(np.float64), spacing[2], spacing[1], spacing[0], edge_order=1)
    for name, peer in (("gx", gx), ("gy", gy), ("gz", gz)):
        assert d[name].shape == f.shape
        np.testing.assert_allclose(d[name], peer, rtol=1e-5, atol=1e-5, err_msg=name)
    np.testing.assert_allclose(d["gradmag"], np.sqrt(gx**2 + gy**2 + gz**2), rtol=1e-5, atol=1e-5)
    assert d["d2"] is None


def test_prewitt_recovers_a_linear_field_in_the_right_axes():
    z, y, x = np.meshgrid(np.arange(5) * 3.0, np.arange(6) * 2.0, np.arange(7) * 0.5, indexing="ij")
    f = (2.0 * x - 1.0 * y + 0.25 * z).astype(np.float32)
    d = volsig.derive(volsig.Dataset.from_numpy(f, spacing=(0.5, 2.0, 3.0)), gradient="prewitt")
    inner = (slice(1, -1),) * 3
    np.testing.assert_allclose(d["gx"][inner], 2.0, rtol=1e-5)
    np.testing.assert_allclose(d["gy"][inner], -1.0, rtol=1e-5)
    np.testing.assert_allclose(d["gz"][inner], 0.25, rtol=1e-5)
    np.testing.assert_allclose(d["d2"][inner], 0.0, atol=1e-4)


def test_smooth_keeps_a_constant_and_a_ramp_away_from_the_borders():
    f = np.full((8, 8, 8), 5.0, dtype=np.float32)
    np.testing.assert_allclose(volsig.smooth(volsig.Dataset.from_numpy(f), 2), 5.0, rtol=1e-6)
    # A normalised symmetric kernel (METHODS.md §3: σ = 2, cut off at 3 samples) leaves a
    # linear ramp as it is wherever it does not reach the clamped border: 2 levels, 6 samples.
    ramp = np.broadcast_to(np.arange(20, dtype=np.float32), (4, 4, 20)).copy()
    out = volsig.smooth(volsig.Dataset.from_numpy(ramp), 2)
    np.testing.assert_allclose(out[..., 6:14], ramp[..., 6:14], atol=1e-4)
    assert abs(out[0, 0, 0] - ramp[0, 0, 0]) > 0.1, "the clamped border should pull the ends in"


def test_module_and_cli_give_the_same_counts_on_the_tooth(tmp_path, cli):
    tooth = shared_file("tooth/tooth.nrrd")
    cli("hist", tooth, "--bins", "64x32", "--smooth", "1", "-o", tmp_path / "h.png", "--counts", tmp_path / "h.csv")
    rows = np.loadtxt(tmp_path / "h.csv", delimiter=",", comments="#", dtype=np.uint64)  # a row per y bin
    h = volsig.histogram(volsig.read(tooth), bins=(64, 32), smooth=1)
    assert rows.shape == (32, 64)
    np.testing.assert_array_equal(h.counts, rows.T)


def test_bad_keywords_raise_errors_naming_them():
    ds = volsig.Dataset.from_numpy(integer_field())
    for kwargs, field in (({"x": "colour"}, "x"), ({"gradient": "magic"}, "gradient"), ({"bins": (4, 4, 4)}, "bins"),
                          ({"range_x": (3, 1)}, "range_x"), ({"neighbourhood": "far"}, "neighbourhood")):
        with pytest.raises(volsig.Error) as e:
            volsig.histogram(ds, **kwargs)
        assert e.value.field == field, (kwargs, str(e.value))


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def test_a_thousand_calls_do_not_leak():
    f = integer_field(shape=(16, 16, 16))

    def round_trip():
        ds = volsig.Dataset.from_numpy(f)
        h = volsig.histogram(ds, bins=(32, 32))
        counts = h.counts
        d = volsig.derive(ds, gradient="central", second="none")
        return int(counts.sum()) + d["gx"].size

    for _ in range(100):  # allocator pools and caches settle first
        round_trip()
    before = rss_bytes()
    for _ in range(1000):
        assert round_trip() == 2 * f.size
    growth = rss_bytes() - before
    # Each round allocates ~100 KiB: a leak of one round's buffers would be ≥ 100 MiB here.
    assert growth < 16 * 2**20, f"resident memory grew by {growth / 2**20:.1f} MiB over 1,000 calls"
