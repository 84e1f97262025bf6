# SPDX-License-Identifier: MIT
# examples/tooth_tf.py runs to its end on the tooth CT and writes what it says it writes.
import os
import subprocess
import sys

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

from conftest import ROOT, shared_file


def test_tooth_example_writes_its_figures_tf_and_preset(tmp_path):
    tooth = shared_file("tooth/tooth.nrrd")
    pytest.importorskip("matplotlib")
    subprocess.run([sys.executable, str(ROOT / "examples" / "tooth_tf.py"), str(tooth), str(tmp_path)],
                   check=True, env=dict(os.environ), capture_output=True, text=True)
    for name in ("histograms.png", "tooth.png", "tooth-figure.png", "tooth-tf.json", "tooth-paraview.json"):
        assert (tmp_path / name).stat().st_size > 0, name
    reader = vtkPNGReader()
    reader.SetFileName(str(tmp_path / "tooth.png"))
    reader.Update()
    pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
    assert np.count_nonzero(pixels.max(axis=1) > 0) > 1000, "the rendered tooth is (nearly) black"
