# SPDX-License-Identifier: MIT
"""volsig: function statistics, transfer functions and volume rendering of 3D scalar fields.

Grids and tetrahedral meshes come in from files (``volsig.read``) or NumPy
(``volsig.Dataset.from_numpy``, ``volsig.Dataset.from_mesh``); histograms of value, |∇f|,
f'', CoV and time (``volsig.histogram``), derivatives (``volsig.derive``), TF documents
(``volsig.Document``) and renders (``volsig.render``) come back as NumPy arrays. A
``volsig.Session`` is the designer's live engine, for interactive work. docs/PYTHON.md.
"""
from ._core import (  # noqa: F401
    Dataset,
    Document,
    Error,
    Histogram,
    Image,
    Session,
    combine,
    derive,
    histogram,
    keyframe,
    methods,
    presets,
    read,
    render,
    smooth,
    write,
)

__all__ = [
    "Dataset", "Document", "Error", "Histogram", "Image", "Session", "combine", "derive",
    "histogram", "keyframe", "methods", "presets", "read", "render", "smooth", "write",
]
