// SPDX-License-Identifier: MIT
// The data root, the open session and its document (docs/SERVER.md).
#include "workspace.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/summary.hpp"
#include "volsig/tf.hpp"

namespace volsig::server::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStateFolder = ".volsig";
constexpr std::size_t kMaxListed = 1000;

bool readable_extension(const fs::path& p) {
  static const std::vector<std::string> exts = [] {
    std::vector<std::string> e = io::readable_extensions();
    // Headerless raw volumes and PLOT3D need options the page does not ask for.
    std::erase_if(e, [](const std::string& x) { return x == ".raw" || x == ".bin" || x == ".q" || x == ".xyz"; });
    return e;
  }();
  if (p.filename().string().ends_with(".nii.gz")) return true;
  const std::string ext = p.extension().string();
  return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

// `full`, when given, is the path on disk: a folder is a DICOM series (a grid) or an
// OpenFOAM case (a mesh over time).
std::string kind_of(const fs::path& p, const fs::path& full = {}) {
  std::error_code ec;
  if (!full.empty() && fs::is_directory(full, ec)) return io::is_dicom_folder(full) ? "grid" : "series";
  const std::string ext = p.extension().string();
  if (ext == ".vtu" || ext == ".off") return "mesh";
  // Simulation formats hold a mesh over many times.
  if (ext == ".foam" || ext == ".case" || ext == ".e" || ext == ".exo" || ext == ".ex2")
    return "series";
  if (ext == ".pvd") return "series";
  if (ext == ".vtk") return "vtk";
  return "grid";
}

std::optional<tf::PresetInfo> builtin_preset(const std::string& name) {
  for (const tf::PresetInfo& p : tf::presets())
    if (p.name == name) return p;
  return std::nullopt;
}

}  // namespace

tf::Document default_document(Session& session) {
  const stats::EstimatorOptions estimator = session.estimator();
  const auto space_over = [&](const std::string& id, std::vector<Quantity> q, std::vector<int> bins) {
    stats::HistogramRequest r = tf::request_for(q, bins);
    r.estimator = estimator;
    // |∇f| and f'' have long thin tails on real data: the space ends at the 99.5th
    // percentile (f'' from the 0.5th), so the histogram's body fills the view.
    if (q.size() > 1)
      r.range_y = q[1] == Quantity::gradmag ? hist::RangeSpec{.kind = hist::RangeSpec::Kind::percentile, .a = 0, .b = 99.5}
                                            : hist::RangeSpec{.kind = hist::RangeSpec::Kind::percentile, .a = 0.5, .b = 99.5};
    const stats::HistogramResult h = session.histogram(r);
    return std::make_pair(tf::space_of(id, h.histogram), h.histogram);
  };
  tf::Document doc;
  doc.name = fs::path(session.dataset().source).filename().string();
  const tf::Space value = space_over("value", {Quantity::value}, {256}).first;
  const tf::Space gradient = space_over("value-gradmag", {Quantity::value, Quantity::gradmag}, {256, 128}).first;
  doc.spaces = {value, gradient, space_over("value-d2", {Quantity::value, Quantity::d2}, {256, 128}).first};

  // The 1D curve starts transparent (a ramp would fog every volume whose bulk is bright,
  // the outside of the demo sphere too); the boundary shows through Kniss's triangle
  // over value × |∇f|, as `volsig tf new` places it.
  const tf::SpaceAxis& axis = value.axes[0];
  tf::Curve1D curve;
  tf::apply_preset(curve, "viridis", axis.min, axis.max);
  curve.opacity = {{axis.min, 0}, {axis.max, 0}};
  doc.tfs.push_back({.id = "curve", .space = "value", .name = "1D curve", .body = curve});
  tf::TransferFunction widgets = tf::new_document(gradient).tfs.front();
  widgets.id = "widgets";
  widgets.space = gradient.id;
  widgets.name = "value × |∇f| widgets";
  doc.tfs.push_back(std::move(widgets));
  doc.tfs.push_back({.id = "widgets-d2", .space = "value-d2", .name = "value × f'' widgets",
                     .body = tf::WidgetSet{}});
  doc.ensembles.push_back({.id = "design", .space = "value-gradmag", .name = "design",
                           .members = {{.ref = "curve"}, {.ref = "widgets"}}});
  doc.output = "design";
  tf::validate(doc);
  return doc;
}

Workspace::Workspace(const Options& options, Broadcast broadcast)
    : options_(options), broadcast_(std::move(broadcast)) {
  std::vector<std::string> inputs = options.inputs;
  if (options.data_root.empty() && inputs.empty()) {
    root_ = demo_cache_dir();
    inputs = ensure_demo_data(root_);
  } else if (options.data_root.empty()) {
    root_ = fs::absolute(inputs.front()).parent_path();
  } else {
    root_ = options.data_root;
  }
  std::error_code ec;
  if (!fs::is_directory(root_, ec))
    throw Error(root_.string(), "--data-root", "is not a folder");
  root_ = fs::canonical(root_);
  for (const std::string& input : inputs) {
    // Inputs name files relative to the working folder (the command line) or, for the
    // demo, to the data root; either way they must lie under the root.
    fs::path p = fs::path(input).is_absolute() || fs::exists(input) ? fs::absolute(input) : root_ / input;
    const fs::path rel = fs::weakly_canonical(p).lexically_relative(root_);
    if (rel.empty() || *rel.begin() == "..")
      throw Error(input, "--data-root", "is outside the data root " + root_.string());
    listed_.push_back(rel.generic_string());
  }
  if (listed_.empty()) {
    const json all = datasets();
    if (all.empty()) throw Error(root_.string(), "--data-root", "holds no dataset volsig can read");
    listed_.push_back(all.front()["path"].get<std::string>());
  }
  std::lock_guard lock(mutex_);
  open_dataset(listed_.front());
}

Workspace::~Workspace() = default;

std::shared_ptr<Session> Workspace::session() const {
  std::lock_guard lock(mutex_);
  return session_;
}

std::string Workspace::dataset() const {
  std::lock_guard lock(mutex_);
  return relative_;
}

fs::path Workspace::resolve(const std::string& relative, const std::string& field) const {
  if (relative.empty()) throw Error("", field, "is empty");
  if (relative.find('\0') != std::string::npos) throw Error("", field, "holds a NUL byte");
  const fs::path p(relative);
  if (p.is_absolute()) throw Error(relative, field, "must be relative to the data root");
  for (const auto& part : p)
    if (part == "..") throw Error(relative, field, "must not contain '..'");
  std::error_code ec;
  const fs::path full = fs::weakly_canonical(root_ / p, ec);
  if (ec) throw Error(relative, field, "cannot be resolved: " + ec.message());
  const fs::path rel = full.lexically_relative(root_);
  if (rel.empty() || *rel.begin() == "..")
    throw Error(relative, field, "leads outside the data root (a symbolic link?)");
  if (!rel.empty() && rel.begin()->string() == kStateFolder)
    throw Error(relative, field, "is in the server's state folder");
  return full;
}

fs::path Workspace::document_path(const std::string& relative) const {
  return root_ / kStateFolder / "documents" / (relative + ".tf.json");
}

fs::path Workspace::presets_dir() const { return root_ / kStateFolder / "presets"; }

void Workspace::open_dataset(const std::string& relative) {
  const fs::path path = resolve(relative, "path");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) && !io::is_dataset_folder(path))
    throw Error(relative, "path", "is not a file (or a DICOM or OpenFOAM folder) under the data root");
  SessionOptions so;
  so.memory_budget = options_.memory_budget;
  io::ReadOptions read;
  read.max_memory = options_.max_memory;
  std::shared_ptr<Session> session = Session::open({path.string()}, read, so);
  const fs::path saved = document_path(relative);
  bool restored = false;
  if (fs::exists(saved, ec)) {
    try {
      session->set_document(tf::load_document_file(saved));
      restored = true;
    } catch (const Error&) {
      // An unreadable autosave (another version, a damaged file) is kept aside, not lost.
      fs::rename(saved, fs::path(saved.string() + ".unreadable"), ec);
    }
  }
  if (!restored) {
    session->set_document(default_document(*session));
    autosave(*session, relative);
  }
  Session* raw = session.get();
  session->subscribe([this, raw, relative](const Change& c) {
    autosave(*raw, relative);
    json message = change_message(*raw, c);
    {
      std::lock_guard lock(mutex_);
      if (session_.get() != raw) return;  // a dataset no longer shown
    }
    broadcast_(message);
  });
  session_ = std::move(session);
  relative_ = relative;
}

void Workspace::autosave(Session& session, const std::string& relative) {
  // The session's state now (not the change's): whichever thread saves last writes the
  // newest document, and the rename makes each write all or nothing.
  std::lock_guard lock(save_mutex_);
  const fs::path path = document_path(relative);
  fs::create_directories(path.parent_path());
  write_file_atomically(path, session.save_document());
}

json Workspace::change_message(const Session& session, const Change& c) const {
  static const char* kinds[] = {"edit", "undo", "redo", "replace", "estimator"};
  json m = state_of(session);
  m["type"] = "change";
  m["kind"] = kinds[static_cast<int>(c.kind)];
  m["label"] = c.label;
  return m;
}

json Workspace::document_state() const { return state_of(*session()); }

json Workspace::state_of(const Session& s) const {
  // From the snapshot and the editor's own flags, not from save_document(): the history
  // can be thousands of edits long, and this runs after every one.
  const std::uint64_t revision = s.revision();
  return json{{"document", json::parse(tf::serialise_document(*s.document()))},
              {"revision", revision},
              {"can_undo", s.can_undo()},
              {"can_redo", s.can_redo()},
              {"undo_label", s.undo_label()},
              {"redo_label", s.redo_label()},
              {"dataset", dataset()}};
}

std::string Workspace::document_file() const { return session()->save_document(); }

json Workspace::datasets() const {
  json list = json::array();
  std::vector<std::string> seen;
  const auto add = [&](const std::string& rel) {
    if (std::find(seen.begin(), seen.end(), rel) != seen.end()) return;
    seen.push_back(rel);
    list.push_back(json{{"path", rel}, {"kind", kind_of(rel, root_ / rel)}});
  };
  for (const std::string& rel : listed_) add(rel);
  std::error_code ec;
  fs::recursive_directory_iterator it(root_, fs::directory_options::skip_permission_denied, ec), end;
  for (; !ec && it != end && seen.size() < kMaxListed; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.filename().string().starts_with(".")) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (it.depth() >= 3) it.disable_recursion_pending();
    // A DICOM folder is one dataset, not its slices; an OpenFOAM case folder is offered
    // when no .foam marker in it stands for it (and may hold an EnSight export too).
    bool folder = false;
    if (it->is_directory(ec)) {
      if (io::is_dicom_folder(p)) {
        it.disable_recursion_pending();
        folder = true;
      } else if (io::is_dataset_folder(p)) {
        bool marker = false;
        for (fs::directory_iterator f(p, ec), e; !ec && f != e && !marker; f.increment(ec))
          marker = f->path().extension() == ".foam";
        folder = !marker;
      }
    }
    if (!folder && (!it->is_regular_file(ec) || !readable_extension(p))) continue;
    const std::string rel = p.lexically_relative(root_).generic_string();
    try {
      resolve(rel, "path");  // a symbolic link that leads out is not offered
    } catch (const Error&) {
      continue;
    }
    add(rel);
  }
  // A series file stands for its steps: the files a .pvd lists beside it
  // (<stem>_<NNN>.vti, io::write_series) are not offered one by one.
  std::vector<std::string> series;
  for (const json& d : list)
    if (d["kind"] == "series") {
      const fs::path p(d["path"].get<std::string>());
      series.push_back((p.parent_path() / p.stem()).generic_string() + "_");
    }
  json kept = json::array();
  for (json& d : list) {
    const std::string p = d["path"].get<std::string>();
    const bool step = d["kind"] != "series" && std::any_of(series.begin(), series.end(), [&](const std::string& s) {
      return p.rfind(s, 0) == 0 && std::find(listed_.begin(), listed_.end(), p) == listed_.end();
    });
    if (!step) kept.push_back(std::move(d));
  }
  return kept;
}

json Workspace::info() const {
  const std::shared_ptr<Session> s = session();
  return json::parse(summary_json(summarize(s->dataset()), dataset()));
}

json Workspace::state() const {
  const std::shared_ptr<Session> s = session();
  json j = document_state();
  j["datasets"] = datasets();
  j["info"] = info();
  j["estimator"] = estimator_to_json(s->estimator(), s->dataset());
  j["steps"] = s->dataset().steps.size();
  return j;
}

json Workspace::open(const json& body) {
  const std::string relative = required_string(body, "", "path");
  resolve(relative, "path");  // refuse before taking the lock
  {
    std::lock_guard lock(mutex_);
    if (relative != relative_) {
      if (std::find(listed_.begin(), listed_.end(), relative) == listed_.end())
        if (!readable_extension(relative) && !io::is_dataset_folder(resolve(relative, "path")))
          throw Error(relative, "path", "is not a dataset volsig reads (" + kind_of(relative) + ")");
      open_dataset(relative);
    }
  }
  json m = document_state();
  m["type"] = "change";
  m["kind"] = "dataset";
  m["label"] = "open " + relative;
  broadcast_(m);
  return state();
}

void Workspace::replace_document(Session& session, const tf::Document& next, const std::string& label) {
  tf::validate(next);
  const json before = json::parse(tf::serialise_document(*session.document()));
  const json after = json::parse(tf::serialise_document(next));
  session.apply(json::diff(before, after).dump(), label);
}

std::uint64_t Workspace::operate(const json& op) {
  const std::shared_ptr<Session> s = session();
  const std::string kind = required_string(op, "", "op");
  if (kind == "patch") {
    const json* patch = member(op, "patch");
    if (patch == nullptr) throw Error("", "patch", "is required");
    if (!patch->is_array()) throw Error("", "patch", "must be a JSON Patch (an array of operations)");
    for (std::size_t i = 0; i < patch->size(); ++i) {
      const json& o = (*patch)[i];
      const std::string p = "patch[" + std::to_string(i) + "]";
      if (!o.is_object()) throw Error("", p, "must be an object");
      const std::string name = required_string(o, p, "op");
      if (name != "add" && name != "remove" && name != "replace" && name != "move" &&
          name != "copy" && name != "test")
        throw Error("", p + ".op", "expected add, remove, replace, move, copy or test");
      required_string(o, p, "path");
    }
    try {
      s->apply(patch->dump(), string_member(op, "", "label", "edit"), bool_member(op, "", "merge", false));
    } catch (const Error& e) {
      // The editor names a failed operation "patch[i]" and a member that does not validate
      // by its path in the document ("tfs[0].opacity[2][1]").
      const std::string& f = e.field();
      throw Error("", f.empty() ? "patch" : f.starts_with("patch") ? f : "document." + f, e.detail());
    }
  } else if (kind == "undo") {
    s->undo();
  } else if (kind == "redo") {
    s->redo();
  } else if (kind == "replace") {
    const json* doc = member(op, "document");
    if (doc == nullptr || !doc->is_object()) throw Error("", "document", "must be a volsig-tf document object");
    tf::Document next;
    try {
      next = tf::parse_document(doc->dump());
    } catch (const Error& e) {
      throw Error("", "document." + e.field(), e.detail());
    }
    replace_document(*s, next, string_member(op, "", "label", "load document"));
  } else if (kind == "preset") {
    const std::string name = required_string(op, "", "name");
    tf::Document next = *s->document();
    if (builtin_preset(name)) {
      const std::string id = string_member(op, "", "tf", "curve");
      auto it = std::find_if(next.tfs.begin(), next.tfs.end(), [&](const tf::TransferFunction& t) { return t.id == id; });
      if (it == next.tfs.end() || !std::holds_alternative<tf::Curve1D>(it->body))
        throw Error("", "tf", "'" + id + "' is not a 1D curve of the document");
      const tf::SpaceAxis& axis = next.space_of(id).axes[0];
      tf::apply_preset(std::get<tf::Curve1D>(it->body), name, axis.min, axis.max);
    } else {
      next = saved_preset(name);
    }
    replace_document(*s, next, "preset " + name);
  } else if (kind == "output") {
    const std::string node = required_string(op, "", "node");
    try {
      s->apply(tf::patch::set_output(*s->document(), node), "output " + node);
    } catch (const Error& e) {
      throw Error("", "node", e.detail());
    }
  } else if (kind == "auto-boundary") {
    const std::string emphasis_text = string_member(op, "", "emphasis", "tent:1");
    const tf::Emphasis emphasis = tf::parse_emphasis(emphasis_text, "emphasis");
    const int dims = static_cast<int>(integer_member(op, "", "dims", 1, 1, 2));
    const std::string colour = string_member(op, "", "colour", "cool-warm");
    const double min_gradient = number_member(op, "", "min_gradient", tf::kDefaultMinGradient);
    if (!(min_gradient >= 0 && min_gradient < 1)) throw Error("", "min_gradient", "must lie in [0, 1)");
    stats::HistogramRequest base;
    base.estimator = s->estimator();
    const std::vector<int> bins = tf::default_space_bins(3);
    const hist::Histogram volume =
        s->histogram(tf::histogram_volume_request(bins[0], bins[1], bins[2], base)).histogram;
    tf::Document found;
    try {
      found = tf::automatic_boundary_tf(volume, emphasis, dims, colour, min_gradient);
    } catch (const Error& e) {
      throw Error("", e.field().empty() ? "colour" : e.field(), e.detail());
    }
    tf::Document next = *s->document();
    const std::string id = tf::merge(next, found);
    next.output = id;
    replace_document(*s, next, "automatic boundary TF");
  } else if (kind == "auto-arcs") {
    tf::Document next = *s->document();
    const std::string id = tf::merge(next, arcs_document(*s));
    next.output = id;
    replace_document(*s, next, "TF from the arcs");
  } else {
    throw Error("", "op", "unknown operation '" + kind +
                              "': expected patch, undo, redo, replace, preset, output, auto-boundary or auto-arcs");
  }
  return s->revision();
}

json Workspace::set_estimator(const json& body) {
  const std::shared_ptr<Session> s = session();
  const stats::EstimatorOptions e = estimator_from_json(body, s->estimator(), s->dataset());
  s->set_estimator(e);
  return json{{"estimator", estimator_to_json(e, s->dataset())}};
}

std::string Workspace::export_paraview(const std::string& node) const {
  const std::shared_ptr<const tf::Document> doc = session()->document();
  std::string id = node;
  if (id.empty()) {
    // The output when it is 1D, else the first 1D curve: ParaView presets are 1D.
    id = doc->output;
    if (id.empty() || doc->space_of(id).dims() != 1)
      for (const tf::TransferFunction& t : doc->tfs)
        if (doc->space_of(t.id).dims() == 1) {
          id = t.id;
          break;
        }
  }
  try {
    return tf::export_paraview_preset(*doc, id, doc->name.empty() ? "volsig" : doc->name);
  } catch (const Error& e) {
    throw Error("", "node", e.detail());
  }
}

json Workspace::presets() const {
  json list = json::array();
  for (const tf::PresetInfo& p : tf::presets())
    list.push_back(json{{"name", p.name}, {"kind", p.kind}, {"description", p.description}});
  std::error_code ec;
  std::vector<std::string> saved;
  for (fs::directory_iterator it(presets_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.ends_with(".tf.json") && !f.starts_with(".")) saved.push_back(f.substr(0, f.size() - 8));
  }
  std::sort(saved.begin(), saved.end());
  for (const std::string& n : saved)
    list.push_back(json{{"name", n}, {"kind", "saved"}, {"description", "saved from the designer"}});
  return list;
}

tf::Document Workspace::saved_preset(const std::string& name) const {
  const fs::path file = presets_dir() / (name + ".tf.json");
  std::error_code ec;
  if (name.empty() || name.find_first_of("/\\") != std::string::npos || name.starts_with(".") ||
      !fs::exists(file, ec))
    throw Error("", "name", "no preset is called '" + name + "'");
  return tf::load_document_file(file).document();
}

std::vector<std::uint8_t> Workspace::preset_thumbnail(const std::string& name) const {
  constexpr int kWidth = 128, kHeight = 24;
  tf::Curve1D curve;
  std::optional<tf::Document> saved;
  double min = 0, max = 1;
  if (const auto preset = builtin_preset(name)) {
    // Opacity presets are in Hounsfield units: their thumbnail spans −1000 … 2000 HU;
    // colour maps are shown opaque over [0, 1].
    if (preset->kind == "opacity") min = -1000, max = 2000;
    else curve.opacity = {{0, 1}, {1, 1}};
    tf::apply_preset(curve, name, min, max);
  } else {
    saved = saved_preset(name);
  }
  // A saved document's output baked at kWidth entries along value; a 2D or 3D node shows,
  // per value, its most opaque entry across the other axes (as plot_timeline does).
  std::optional<tf::Table> table;
  if (saved) {
    tf::BakeRequest br;
    br.node = saved->output;
    br.size = {kWidth};
    for (int i = 1; i < saved->space_of(br.node).dims(); ++i) br.size.push_back(32);
    try {
      table = tf::bake(*saved, br);
    } catch (const Error&) {
      // A node that needs histograms for its reductions: its thumbnail stays blank.
    }
  }
  Rgb8Image img(kWidth, kHeight);
  for (int x = 0; x < kWidth; ++x) {
    tf::Rgba c{0, 0, 0, 0};
    if (!saved) c = curve.at(min + (max - min) * (x + 0.5) / kWidth);
    else if (table)
      for (int j = 0; j < table->size(1); ++j)
        for (int k = 0; k < table->size(2); ++k)
          if (table->at(x, j, k).a >= c.a) c = table->at(x, j, k);
    for (int y = 0; y < kHeight; ++y) {
      // Colour × opacity over a checkerboard, as tf::plot_tf draws the colour bar.
      const float check = ((x / 6 + y / 6) % 2) ? 0.8f : 0.55f;
      const auto byte = [&](float colour) {
        const float v = c.a * colour + (1 - c.a) * check;
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255));
      };
      img.at(x, y) = Rgb8{byte(c.r), byte(c.g), byte(c.b)};
    }
  }
  return picture::encode_png(img);
}

json Workspace::save_preset(const json& body) {
  const std::string name = required_string(body, "", "name");
  if (name.empty() || name.size() > 64 || name.starts_with(".") ||
      name.find_first_of("/\\\0", 0, 3) != std::string::npos)
    throw Error("", "name", "must be 1–64 characters, without '/', '\\' or a leading '.'");
  if (builtin_preset(name)) throw Error("", "name", "'" + name + "' is a built-in preset's name");
  fs::create_directories(presets_dir());
  tf::save_document_file(*session()->document(), presets_dir() / (name + ".tf.json"));
  return presets();
}

}  // namespace volsig::server::detail
