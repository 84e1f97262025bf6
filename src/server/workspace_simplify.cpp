// SPDX-License-Identifier: MIT
// The designer's buttons for the arcs and the simplification (docs/SERVER.md: the
// `auto-arcs` operation and POST /api/simplify): the boundaries `volsig arcs` finds as a
// TF of the document, and the open mesh simplified into a file under the data root.
#include "volsig/error.hpp"
#include "volsig/simplify.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/arcs_tf.hpp"
#include "request_json.hpp"
#include "workspace.hpp"

namespace volsig::server::detail {

namespace fs = std::filesystem;

tf::Document Workspace::arcs_document(Session& s) const {
  const Session::FoundArcs found = s.find_arcs();
  if (found.arcs.empty()) throw Error("", "arcs", "no boundary arcs were found in the value × |∇f| histogram");
  return tf::tf_from_arcs(found.histogram, found.arcs);
}

json Workspace::simplify(const json& body) {
  const double target = number_member(body, "", "target", simplify::SimplifyOptions{}.target);
  const std::string relative = required_string(body, "", "path");
  if (fs::path(relative).extension() != ".vtu") throw Error(relative, "path", "expected a .vtu file");
  const fs::path out = resolve(relative, "path");
  const auto s = session();
  const Dataset& data = s->dataset();
  if (data.structured()) throw Error(dataset(), "dataset", "simplification needs a tetrahedral mesh, not a grid");
  simplify::SimplifyOptions options;
  options.target = target;
  if (const auto g = deriv::parse_gradient(string_member(body, "", "gradient", "knn-wls")); g)
    options.gradient = *g;
  else
    throw Error("", "gradient", "unknown estimator");
  const auto step = static_cast<std::size_t>(
      integer_member(body, "", "step", 0, 0, static_cast<long long>(data.steps.size()) - 1));
  const std::span<const float> f = data.steps[step].values.span();
  // The arcs of the step that is simplified.
  const Session::FoundArcs found = s->find_arcs(step);
  const simplify::FeatureZone zone =
      found.arcs.empty() ? simplify::FeatureZone{} : simplify::arcs_zone(found.histogram, found.arcs);
  const simplify::SimplifyResult r = simplify::simplify_mesh(data.mesh(), f, zone, options);
  Dataset small;
  small.geometry = r.mesh;
  ScalarField field = data.steps[step];
  field.values = FloatBuffer(r.values);
  update_stats(field);
  small.steps.push_back(std::move(field));
  io::write(small, out);
  const simplify::MeshComparison c = simplify::compare_meshes(data.mesh(), f, r.mesh, r.values, zone, options.gradient);
  return {{"path", relative},
          {"tets_before", data.mesh().tets.size()},
          {"tets_after", r.mesh.tets.size()},
          {"reached_target", r.reached_target},
          {"l1", c.l1},
          {"emd", c.emd},
          {"zone", zone.empty() ? std::string("none (no arcs found)") : zone.description},
          {"feature_samples_before", c.feature_samples_before},
          {"feature_samples_after", c.feature_samples_after},
          {"f_error_max", c.at_original_points.max},
          {"f_error_rms", c.at_original_points.rms},
          {"seconds", r.seconds}};
}

}  // namespace volsig::server::detail
