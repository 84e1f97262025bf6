// SPDX-License-Identifier: MIT
#pragma once
// ParaView colour-map/opacity presets: the JSON that ParaView's "Import/Export presets"
// and paraview.simple.ImportPresets read, exported from and imported into documents.
#include <filesystem>
#include <string>
#include <string_view>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

// Exports a 1D node (a Curve1D TF exactly; a 1D ensemble, sampled TF or 1D timeline at
// `time` by baking it at `samples` entries) as a one-element ParaView preset array:
// {"Name", "ColorSpace": "RGB", "RGBPoints": [x, r, g, b, …], "Points": [x, a, 0.5, 0, …]}.
// Throws volsig::Error for 2D/3D nodes (ParaView cannot hold them).
std::string export_paraview_preset(const Document& doc, std::string_view node,
                                   const std::string& name, int samples = 256,
                                   double time = 0);

// Imports one preset from a ParaView preset file (an array of presets or one object):
// the one named `name`, or the first with RGBPoints when `name` is empty. ColorSpace RGB
// is taken as is; Lab, CIELAB, Diverging, HSV and Step are converted to RGB points
// through the same interpolation as vtkColorTransferFunction; opacity Points with
// midpoint ≠ 0.5 or sharpness ≠ 0 are densified as vtkPiecewiseFunction evaluates them.
// The result: a document with space "value" over the points' range and one TF.
// Errors name the file and the JSON path ("[0].RGBPoints: expected 4·n numbers").
Document import_paraview_preset(const std::string& json_text, const std::string& file = {},
                                const std::string& name = {});
// The same from a preset file, its size checked (at most 64 MiB) before it is read.
Document import_paraview_preset_file(const std::filesystem::path& path, const std::string& name = {});

}  // namespace volsig::tf
