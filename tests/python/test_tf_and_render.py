# SPDX-License-Identifier: MIT
# volsig.Document (edits with undo, bake, ParaView export, combine, keyframe), render()
# against the command line's PNG, the Session, and Ctrl+C cancelling a long call.
import _thread
import io
import json
import threading

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

import volsig


def sphere(n=40):
    """A blurred ball: value 1 inside radius 0.35, 0 outside, a smooth step between."""
    c = (np.arange(n) + 0.5) / n - 0.5
    z, y, x = np.meshgrid(c, c, c, indexing="ij")
    r = np.sqrt(x * x + y * y + z * z)
    return (0.5 - 0.5 * np.tanh((r - 0.35) / 0.04)).astype(np.float32)


def png_pixels(data, tmp_path):
    """PNG bytes decoded by VTK's reader, as uint8 (height, width, channels), row 0 on top."""
    path = tmp_path / "decode.png"
    path.write_bytes(data)
    reader = vtkPNGReader()
    reader.SetFileName(str(path))
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    a = vtk_to_numpy(image.GetPointData().GetScalars())
    return a.reshape(h, w, -1)[::-1]  # VTK's rows run bottom-up


@pytest.fixture
def ball():
    return volsig.Dataset.from_numpy(sphere(), spacing=(1 / 40,) * 3)


def test_edit_undo_redo_round_trip(ball):
    doc = volsig.Document.new(ball, space="value")
    before = doc.to_dict()
    tf = before["tfs"][0]
    doc.apply([{"op": "replace", "path": "/tfs/0/opacity/0/1", "value": 0.75}], label="raise")
    assert doc.to_dict()["tfs"][0]["opacity"][0][1] == 0.75
    assert doc.can_undo
    assert doc.undo()
    assert doc.to_dict() == before
    assert doc.redo()
    assert doc.to_dict()["tfs"][0]["opacity"][0][1] == 0.75
    assert tf["id"] == doc.to_dict()["tfs"][0]["id"]


def test_a_patch_that_breaks_the_document_names_the_path(ball):
    doc = volsig.Document.new(ball, space="value")
    before = doc.to_dict()
    with pytest.raises(volsig.Error) as e:
        doc.apply([{"op": "replace", "path": "/tfs/0/opacity/0/1", "value": 7}])
    assert "opacity" in e.value.field, str(e.value)
    assert doc.to_dict() == before, "a refused patch changed the document"


def test_bake_of_a_1d_curve_interpolates_its_points(ball):
    doc = volsig.Document.new(ball, space="value", bins=[64])
    lo, hi = doc.to_dict()["spaces"][0]["axes"][0]["min"], doc.to_dict()["spaces"][0]["axes"][0]["max"]
    doc.apply([{"op": "replace", "path": "/tfs/0/opacity", "value": [[lo, 0.0], [hi, 1.0]]}])
    table = doc.bake()
    assert table.shape == (64, 4)
    alpha = table[:, 3]
    assert np.all(np.diff(alpha) >= -1e-6), "a ramp from 0 to 1 baked to a non-monotone alpha"
    assert alpha[0] < 0.05 and alpha[-1] > 0.95


def test_paraview_export_and_import_agree(ball, tmp_path):
    doc = volsig.Document.new(ball, space="value", presets=["viridis"])
    text = doc.export_paraview(name="ball")
    preset = json.loads(text)
    assert preset[0]["Name"] == "ball" and len(preset[0]["RGBPoints"]) % 4 == 0
    (tmp_path / "ball.json").write_text(text)
    back = volsig.Document.from_paraview(tmp_path / "ball.json")
    ours = doc.bake(size=[32])
    theirs = back.bake(size=[32])
    np.testing.assert_allclose(theirs[:, :3], ours[:, :3], atol=0.02)


def test_combine_and_keyframe_make_an_ensemble_and_a_timeline(ball):
    a = volsig.Document.new(ball, space="value")
    b = volsig.Document.new(ball, space="value")
    both = volsig.combine([a, b], ops=["max"], weights=[1.0, 0.5])
    d = both.to_dict()
    assert d["output"] in [e["id"] for e in d["ensembles"]]
    timeline = volsig.keyframe([(0.0, a), (1.0, b)], curves=["ease-in-out"])
    assert timeline.output == "timeline"
    with pytest.raises(volsig.Error) as e:
        volsig.combine([a, b], ops=["divide"])
    assert e.value.field == "ops"


def test_render_equals_the_command_line_png(ball, tmp_path, cli):
    volsig.write(ball, tmp_path / "ball.nrrd")
    ds = volsig.read(tmp_path / "ball.nrrd")
    doc = volsig.Document.new(ds, space="value-gradmag", bins=[64, 64])
    # The triangle up to the top of the |∇f| axis, where the ball's boundary arc peaks.
    top = doc.to_dict()["spaces"][0]["axes"][1]["max"]
    doc.apply([{"op": "replace", "path": "/tfs/0/widgets/0/half/1", "value": top}])
    doc.save(tmp_path / "doc.json")
    cli("render", tmp_path / "ball.nrrd", "--tf", tmp_path / "doc.json", "--size", "80x60", "--azimuth", "40",
        "-o", tmp_path / "cli.png")
    image = volsig.render(ds, doc, azimuth=40, width=80, height=60)
    assert (image.width, image.height) == (80, 60)
    ours = image.rgb()
    assert ours.shape == (60, 80, 3)
    theirs = png_pixels((tmp_path / "cli.png").read_bytes(), tmp_path)[..., :3]
    np.testing.assert_array_equal(ours, theirs)
    assert ours.max() > 0, "the picture is black: the test would pass for a broken renderer"
    # The notebook display is the same picture.
    assert image._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    np.testing.assert_array_equal(png_pixels(image._repr_png_(), tmp_path)[..., :3], ours)
    rgba = image.rgba
    assert rgba.shape == (60, 80, 4) and not rgba.flags.writeable


def test_session_edits_undo_and_renders(ball):
    doc = volsig.Document.new(ball, space="value-gradmag", bins=[64, 64])
    s = volsig.Session(ball, document=doc)
    r0 = s.revision
    first = s.render(width=48, height=48)
    assert first.revision == r0
    s.apply([{"op": "replace", "path": "/name", "value": "edited"}], label="rename")
    assert s.document["name"] == "edited"
    assert s.state()["undo_label"] == "rename"
    assert s.revision == r0 + 1
    assert s.render(width=48, height=48).revision == r0 + 1
    assert s.undo()
    assert s.document["name"] == doc.to_dict()["name"]
    # The session's estimator is the default one: the same counts as histogram() gives.
    h1 = s.histogram(bins=(32, 32))
    np.testing.assert_array_equal(h1.counts, volsig.histogram(ball, bins=(32, 32)).counts)
    # A new estimator is computed once, when set; the histogram then reads it from the cache.
    s.set_estimator(smooth=1)
    hits = s.memory()["hits"]
    h2 = s.histogram(bins=(32, 32))
    assert s.memory()["hits"] > hits, "the histogram recomputed what set_estimator had computed"
    np.testing.assert_array_equal(h2.counts, volsig.histogram(ball, bins=(32, 32), smooth=1).counts)


def test_ctrl_c_cancels_a_long_histogram_and_the_dataset_stays_usable():
    request = {"smooth": 100, "bins": 64}
    # What a completed call leaves in the dataset's cache (smoothed values, ∇f, |∇f|, …):
    small = volsig.Dataset.from_numpy(np.random.default_rng(2).random((8, 8, 8), dtype=np.float32))
    volsig.histogram(small, **request)
    complete = small.memory()["entries"]
    assert complete > 0

    # 100 levels of smoothing over 160³ samples take seconds; Ctrl+C comes after 0.3 s.
    big = volsig.Dataset.from_numpy(np.random.default_rng(2).random((160, 160, 160), dtype=np.float32))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            volsig.histogram(big, **request)
    finally:
        timer.cancel()
    # A call that ran to its end (Ctrl+C seen only on return) would have cached it all.
    assert big.memory()["entries"] < complete, "the interrupted histogram was computed to the end"
    after = volsig.histogram(big, x="value", y=None, bins=8)
    assert after.samples == 160**3


def test_range_maps_are_undoable_edits(ball):
    doc = volsig.Document.new(ball, space="value")
    doc.set_range_map("piecewise", points=[(0.0, 0.0), (0.2, 0.8), (1.0, 1.0)])
    assert doc.to_dict()["range_map"]["kind"] == "piecewise"
    values = volsig.histogram(ball, y=None, bins=64)
    doc.set_range_map("equalize", histogram=values)
    m = doc.to_dict()["range_map"]
    assert m["kind"] == "equalize"
    # METHODS.md: the points are (b/B, Σ_{j<b} H_j / Σ H_j), b = 0 … B — the value
    # histogram's normalised cumulative sum at its bin edges.
    counts = values.counts.astype(np.float64)
    expected = np.concatenate([[0.0], np.cumsum(counts) / counts.sum()])
    np.testing.assert_allclose([p[0] for p in m["points"]], np.arange(65) / 64, atol=1e-12)
    np.testing.assert_allclose([p[1] for p in m["points"]], expected, atol=1e-9)
    assert doc.undo()
    assert doc.to_dict()["range_map"]["kind"] == "piecewise"
    with pytest.raises(volsig.Error) as e:
        doc.set_range_map("piecewise", points=[(0.0, 0.5), (0.5, 0.2)])
    assert e.value.field.startswith("points"), str(e.value)


@pytest.mark.parametrize("kwargs, field", [({"width": 0}, "width"), ({"height": 20000}, "height"),
                                           ({"step_length": 0}, "step_length"), ({"node": "nowhere"}, None)])
def test_bad_render_keywords_raise_errors_naming_them(ball, kwargs, field):
    doc = volsig.Document.new(ball, space="value")
    with pytest.raises(volsig.Error) as e:
        volsig.render(ball, doc, **kwargs)
    if field:
        assert e.value.field == field, str(e.value)
    else:
        assert "nowhere" in str(e.value)


def test_ctrl_c_cancels_derive_too():
    small = volsig.Dataset.from_numpy(np.random.default_rng(4).random((8, 8, 8), dtype=np.float32))
    volsig.derive(small, smooth=100)
    complete = small.memory()["entries"]
    big = volsig.Dataset.from_numpy(np.random.default_rng(4).random((160, 160, 160), dtype=np.float32))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            volsig.derive(big, smooth=100)
    finally:
        timer.cancel()
    assert big.memory()["entries"] < complete, "the interrupted derive was computed to the end"
