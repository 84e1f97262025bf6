// SPDX-License-Identifier: MIT
// volsig.Document (a TF document with its undo history, docs/TF_FORMAT.md), its bake into
// a lookup table, ParaView presets, and combining or key-framing documents.
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "arrays.hpp"
#include "bindings.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace volsig::python {

namespace {

tf::Operator operator_of(const std::string& name) {
  const auto op = tf::parse_operator(name);
  if (!op) throw Error("", "ops", "expected " + choices("ensemble-operator") + ", got '" + name + "'");
  return *op;
}

// A table's RGBA as float32 indexed [ix, iy, iz, channel], as histogram counts are.
py::array_t<float> table_array(tf::Table&& t) {
  std::vector<int> bins;
  for (const tf::SpaceAxis& a : t.axes) bins.push_back(a.bins);
  Layout l = x_fastest(bins, sizeof(tf::Rgba));
  l.shape.push_back(4);
  l.strides.push_back(sizeof(float));
  static_assert(sizeof(tf::Rgba) == 4 * sizeof(float));
  auto* owned = new std::vector<tf::Rgba>(std::move(t.rgba));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<tf::Rgba>*>(p); });
  return py::array_t<float>(l.shape, l.strides, &owned->data()->r, owner);
}

}  // namespace

void bind_transfer(py::module_& m) {
  py::class_<tf::Editor>(m, "Document",
                         "A TF document (docs/TF_FORMAT.md): spaces, TFs, ensembles, a timeline and a range map, "
                         "with the undo history of its edits.")
      .def(py::init([](const py::object& document) { return tf::Editor::load(json_text(document)); }),
           py::arg("document"), "From JSON text or a dict; a saved history comes with it")
      .def_static("load", [](const py::object& path) {
        return tf::load_document_file(path_of(path));
      }, py::arg("path"), "Reads a document file (with its history, when saved with one)")
      .def_static("new", [](const PyDataset& d, const std::string& space, const std::optional<std::vector<int>>& bins,
                           const std::vector<std::string>& presets) {
        const std::vector<Quantity> quantities = tf::space_quantities(space, "space");
        const std::size_t n = quantities.size();
        const std::vector<int> b = bins ? *bins : tf::default_space_bins(n);
        if (b.size() != n) throw Error("", "bins", "expected " + std::to_string(n) + " sizes for space " + space);
        const auto h = wait_for(d.engine->histogram_job(tf::request_for(quantities, b)));
        return tf::Editor(tf::new_document(tf::space_of(space, h.histogram), presets));
      }, py::arg("dataset"), py::arg("space") = "value-gradmag", py::arg("bins") = py::none(),
         py::arg("presets") = std::vector<std::string>{},
         "A new document over the dataset's ranges, as `volsig tf new --from FILE` makes it")
      .def_static("from_paraview", [](const py::object& preset, const std::string& name) {
        if (py::hasattr(preset, "__fspath__") ||
            (py::isinstance<py::str>(preset) && preset.cast<std::string>().find('[') == std::string::npos &&
             preset.cast<std::string>().find('{') == std::string::npos))
          return tf::Editor(tf::import_paraview_preset_file(path_of(preset), name));
        return tf::Editor(tf::import_paraview_preset(json_text(preset), {}, name));
      }, py::arg("preset"), py::arg("name") = "",
         "From a ParaView colour-map preset (a file, its JSON text or the parsed list); `name` picks one of several")
      .def_property_readonly("json", [](const tf::Editor& e) { return tf::serialise_document(e.document()); },
                             "The document as JSON text (without its history)")
      .def("to_dict", [](const tf::Editor& e) { return parsed_json(tf::serialise_document(e.document())); })
      .def_property_readonly("output", [](const tf::Editor& e) { return e.document().output; },
                             "The node bake, render and export use by default")
      .def_property_readonly("can_undo", &tf::Editor::can_undo)
      .def_property_readonly("can_redo", &tf::Editor::can_redo)
      .def("apply", [](tf::Editor& e, const py::object& patch, const std::string& label, bool merge) {
        e.apply(json_text(patch), label, merge);
      }, py::arg("patch"), py::arg("label") = "", py::arg("merge") = false,
         "Applies a JSON Patch (RFC 6902: text, or a list of operations) as one undo step; merge=True joins it "
         "to the previous step of the same label (a drag). The result is validated; a patch that breaks the "
         "document raises volsig.Error naming the path.")
      .def("undo", &tf::Editor::undo, "Takes the last step back; False when there is none")
      .def("redo", &tf::Editor::redo)
      .def("save", [](const tf::Editor& e, const py::object& path) {
        tf::save_document_file(e, path_of(path));
      }, py::arg("path"), "Writes the document with its history (atomically)")
      .def("bake", [](const tf::Editor& e, const std::string& node, const std::optional<std::vector<int>>& size,
                      std::optional<double> time) {
        tf::BakeRequest r;
        r.node = node;
        if (size) r.size = *size;
        r.time = time;
        tf::Table t;
        {
          py::gil_scoped_release nogil;
          t = tf::bake(e.document(), r);
        }
        return table_array(std::move(t));
      }, py::arg("node") = "", py::arg("size") = py::none(), py::arg("time") = py::none(),
         "The node's lookup table (default: the output) as float32 RGBA indexed [ix, iy, iz, channel], over "
         "the raw values (the range map composed in); `time` for a timeline.")
      .def("set_range_map", [](tf::Editor& e, const std::string& kind,
                               const std::optional<std::vector<std::pair<double, double>>>& points,
                               const std::optional<stats::HistogramResult>& histogram) {
        const auto k = tf::parse_range_map_kind(kind);
        if (!k) throw Error("", "kind", "expected " + choices("range-map") + ", got '" + kind + "'");
        tf::RangeMap map;
        if (*k == tf::RangeMap::Kind::equalize) {
          if (!histogram) throw Error("", "histogram", "equalize needs the value histogram it flattens");
          map = tf::equalize(histogram->histogram);
        } else {
          map.kind = *k;
          if (points) map.points = *points;
        }
        map.validate("points");
        // The map as the document's JSON writes it, set by one patch: an undo step like any edit.
        tf::Document with = e.document();
        with.range_map = map;
        const nlohmann::json value = nlohmann::json::parse(tf::serialise_document(with)).at("range_map");
        const nlohmann::json patch = nlohmann::json::array({{{"op", "add"}, {"path", "/range_map"}, {"value", value}}});
        e.apply(patch.dump(), "range map");
      }, py::arg("kind"), py::arg("points") = py::none(), py::arg("histogram") = py::none(),
         ("Sets the range map (high-dynamic-range data, docs/TRANSFER_FUNCTIONS.md) as one undo step: " +
          choices("range-map") + "; piecewise takes points [(x, y), …] in [0, 1], equalize a 1D value "
          "Histogram.").c_str())
      .def("export_paraview", [](const tf::Editor& e, const std::string& node, const std::string& name, int samples,
                                 double time) { return tf::export_paraview_preset(e.document(), node, name, samples, time); },
           py::arg("node") = "", py::arg("name") = "volsig", py::arg("samples") = 256, py::arg("time") = 0.0,
           "A ParaView preset (JSON text, for ImportPresets) of a 1D node")
      .def("__repr__", [](const tf::Editor& e) {
        const tf::Document& d = e.document();
        std::ostringstream s;
        s << "<volsig.Document '" << d.name << "': " << d.tfs.size() << " TF(s), " << d.ensembles.size()
          << " ensemble(s), output '" << d.output << "'>";
        return s.str();
      });

  m.def("combine", [](const std::vector<tf::Editor>& documents, const std::vector<std::string>& ops,
                      const std::vector<double>& weights, const std::string& space) {
    std::vector<tf::Document> docs;
    for (const tf::Editor& e : documents) docs.push_back(e.document());
    std::vector<tf::Operator> operators;
    for (const std::string& op : ops) operators.push_back(operator_of(op));
    return tf::Editor(tf::combine_documents(docs, operators, weights, space));
  }, py::arg("documents"), py::arg("ops") = std::vector<std::string>{}, py::arg("weights") = std::vector<double>{},
        py::arg("space") = "",
        ("One document whose output is an ensemble of the inputs' outputs, as `volsig tf combine`: ops "
         "(one per input after the first; " + choices("ensemble-operator") + ") and weights (one per input).").c_str());

  m.def("keyframe", [](const std::vector<std::pair<double, tf::Editor>>& keys, const std::vector<std::string>& curves) {
    std::vector<std::pair<double, tf::Document>> docs;
    for (const auto& [t, e] : keys) docs.emplace_back(t, e.document());
    std::vector<tf::TransitionCurve> transitions;
    for (const std::string& c : curves) {
      const auto kind = tf::parse_curve_kind(c);
      if (!kind) throw Error("", "curves", "expected " + choices("transition-curve") + ", got '" + c + "'");
      transitions.push_back({.kind = *kind});
    }
    return tf::Editor(tf::keyframe_documents(docs, transitions));
  }, py::arg("keys"), py::arg("curves") = std::vector<std::string>{},
        ("A timeline document from (time, document) keys, as `volsig tf keyframe`; curves: one per transition, " +
         choices("transition-curve") + ".").c_str());

  m.def("presets", [] {
    py::list out;
    for (const tf::PresetInfo& p : tf::presets()) {
      py::dict d;
      d["name"] = p.name;
      d["kind"] = p.kind;
      d["description"] = p.description;
      out.append(d);
    }
    return out;
  }, "The built-in colour and opacity presets");
}

}  // namespace volsig::python
