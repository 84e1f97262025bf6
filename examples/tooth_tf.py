# SPDX-License-Identifier: MIT
"""From a CT scan to a transfer function, in the way a notebook would go (docs/PYTHON.md).

Loads the tooth CT, draws its value and value × |∇f| histograms with matplotlib, designs a
TF over value × |∇f| (a widget on the enamel's boundary arc), renders it, and exports the
1D part as a ParaView preset. Run from the repository root with the module built:

    PYTHONPATH=build/python /usr/bin/python3 examples/tooth_tf.py [TOOTH.nrrd] [OUT_DIR]

TOOTH.nrrd defaults to ../shared/data/tooth/tooth.nrrd, OUT_DIR to out/tooth-python.
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import volsig  # noqa: E402

root = pathlib.Path(__file__).resolve().parents[1]
source = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root.parent / "shared/data/tooth/tooth.nrrd"
out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else root / "out/tooth-python"
out.mkdir(parents=True, exist_ok=True)

tooth = volsig.read(source)
print(tooth)

# The histograms: value (log counts) and value × |∇f| (its arcs are the boundaries).
values = volsig.histogram(tooth, y=None, bins=256)
arcs = volsig.histogram(tooth, bins=(256, 128), range_y="p0:p99.5", smooth=1)
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
centres = 0.5 * (values.edges[0][1:] + values.edges[0][:-1])
a.semilogy(centres, np.maximum(values.counts, 1))
a.set_xlabel("value")
a.set_ylabel("samples")
(v0, v1), (g0, g1) = arcs.ranges
b.imshow(np.log1p(arcs.counts.T), origin="lower", aspect="auto", extent=(v0, v1, g0, g1), cmap="magma")
b.set_xlabel("value")
b.set_ylabel("|∇f|")
fig.tight_layout()
fig.savefig(out / "histograms.png", dpi=100)

# A TF over value × |∇f| from the data's ranges: one Kniss triangle, moved onto the arc
# between the dentine and the enamel, the brightest boundary of the scan.
doc = volsig.Document.new(tooth, space="value-gradmag", bins=[256, 128])
widgets = doc.to_dict()["tfs"][0]["widgets"]
print(f"the new document has {len(widgets)} widget(s): {widgets[0]['shape']} at {widgets[0]['centre']}")
doc.apply([{"op": "replace", "path": "/tfs/0/widgets/0/centre/0", "value": v0 + 0.82 * (v1 - v0)}],
          label="move onto the enamel")
doc.save(out / "tooth-tf.json")

image = volsig.render(tooth, doc, azimuth=40, elevation=15, width=400, height=400)
image.save(out / "tooth.png")
plt.figure(figsize=(4, 4))
plt.imshow(image.rgb())
plt.axis("off")
plt.savefig(out / "tooth-figure.png", dpi=100)
print(f"rendered {image}: {np.count_nonzero(image.rgba[..., 3] > 0.01)} pixels show the tooth")

# The colours as a ParaView preset, over a 1D document of the same value range.
curve = volsig.Document.new(tooth, space="value", presets=["viridis"])
(out / "tooth-paraview.json").write_text(curve.export_paraview(name="tooth"))
print(f"wrote {out}/histograms.png, tooth.png, tooth-figure.png, tooth-tf.json and tooth-paraview.json")
