// SPDX-License-Identifier: MIT
// render() and volsig.Image: a dataset drawn with a TF document, through the same session
// path as `volsig render`, so the same options give the same picture.
#include <array>
#include <cstring>
#include <sstream>
#include <string>

#include "arrays.hpp"
#include "bindings.hpp"
#include "volsig/camera.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/render.hpp"

namespace volsig::python {

namespace {

std::array<float, 3> colour_of(const std::vector<double>& c) {
  if (c.size() != 3) throw Error("", "background", "expected (r, g, b) in [0, 1]");
  for (const double v : c)
    if (!(v >= 0 && v <= 1)) throw Error("", "background", "expected components in [0, 1]");
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

Rgb8Image picture_of(const Frame& f, const std::vector<double>& background) {
  return render::to_picture(f.image, colour_of(background));
}

py::bytes png_of(const Frame& f, const std::vector<double>& background) {
  const std::vector<std::uint8_t> png = picture::encode_png(picture_of(f, background));
  return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}

const std::vector<double> kBlack{0, 0, 0};

}  // namespace

RenderRequest render_request(const View& v) {
  // The library's own check names the CLI's --size; here the keywords are width, height.
  for (const auto& [side, field] : {std::pair{v.width, "width"}, std::pair{v.height, "height"}})
    if (side < 1 || side > 16384) throw Error("", field, "expected 1 to 16384 pixels, got " + std::to_string(side));
  RenderRequest r;
  r.camera.azimuth = v.azimuth;
  r.camera.elevation = v.elevation;
  r.camera.zoom = v.zoom;
  r.camera.orthographic = v.orthographic;
  r.camera.width = v.width;
  r.camera.height = v.height;
  render::View(r.camera, {0, 1, 0, 1, 0, 1});  // checks the camera's own limits
  if (!(v.step_length > 0) || v.step_length > 100) throw Error("", "step_length", "expected a step in (0, 100]");
  r.step_length = v.step_length;
  r.shading = v.shading;
  r.node = v.node;
  r.step = v.step;
  r.time = v.time;
  return r;
}

py::object render_frame(Session& session, const RenderRequest& request) {
  return py::cast(wait_for(session.render_job(request)));
}

void bind_rendering(py::module_& m) {
  py::class_<Frame>(m, "Image", "A rendered frame: premultiplied RGBA in float, drawn over a background on request.")
      .def_property_readonly("width", [](const Frame& f) { return f.image.width; })
      .def_property_readonly("height", [](const Frame& f) { return f.image.height; })
      .def_property_readonly("revision", [](const Frame& f) { return f.revision; },
                             "The revision of the document it shows")
      .def_property_readonly("step", [](const Frame& f) { return f.step; }, "The time step it shows")
      .def_property_readonly("rgba", [](py::object self) {
        const Frame& f = self.cast<const Frame&>();
        const std::vector<py::ssize_t> shape{f.image.height, f.image.width, 4};
        return view<float>(f.image.pixels.data()->data(), shape, c_strides(shape, sizeof(float)), self, false);
      }, "float32 (height, width, 4), premultiplied by alpha, row 0 at the top: a read-only view")
      .def("rgb", [](const Frame& f, const std::vector<double>& background) {
        const Rgb8Image img = picture_of(f, background);
        std::vector<std::uint8_t> bytes(img.pixel_count() * 3);
        std::memcpy(bytes.data(), img.pixels.data(), bytes.size());
        return adopt(std::move(bytes), {img.height, img.width, 3});
      }, py::arg("background") = kBlack, "uint8 (height, width, 3) over the background, as the PNG has it")
      .def("png", &png_of, py::arg("background") = kBlack, "The PNG `volsig render` writes, as bytes")
      .def("save", [](const Frame& f, const py::object& path, const std::vector<double>& background) {
        picture::write_png(picture_of(f, background), path_of(path));
      }, py::arg("path"), py::arg("background") = kBlack, "Writes the PNG (atomically)")
      .def("_repr_png_", [](const Frame& f) { return png_of(f, kBlack); })
      .def("__repr__", [](const Frame& f) {
        std::ostringstream s;
        s << "<volsig.Image " << f.image.width << "×" << f.image.height << " of revision " << f.revision << ">";
        return s.str();
      });

  m.def("render", [](const PyDataset& d, const tf::Editor& document, double azimuth, double elevation, double zoom,
                     int width, int height, bool orthographic, bool shading, double step_length,
                     const std::string& node, std::size_t step, std::optional<double> time) {
    const RenderRequest r = render_request({azimuth, elevation, zoom, orthographic, width, height, shading, step_length,
                                            node, step, time});
    d.engine->set_document(document);
    return render_frame(*d.engine, r);
  }, py::arg("dataset"), py::arg("document"), py::arg("azimuth") = kRenderDefaults.camera.azimuth,
        py::arg("elevation") = kRenderDefaults.camera.elevation, py::arg("zoom") = kRenderDefaults.camera.zoom,
        py::arg("width") = kRenderDefaults.camera.width, py::arg("height") = kRenderDefaults.camera.height,
        py::arg("orthographic") = kRenderDefaults.camera.orthographic, py::arg("shading") = kRenderDefaults.shading,
        py::arg("step_length") = kRenderDefaults.step_length, py::arg("node") = "", py::arg("step") = 0,
        py::arg("time") = py::none(),
        ("Ray-casts the dataset with the document's node, as `volsig render`; node='' draws the document's "
         "output. Runs in the background; Ctrl+C cancels it." +
         keywords({"azimuth", "elevation", "zoom", "width", "height", "orthographic", "shading", "step_length", "node",
                   "step", "time"}))
            .c_str());
}

}  // namespace volsig::python
