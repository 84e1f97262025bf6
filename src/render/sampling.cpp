// SPDX-License-Identifier: MIT
// What both ray casters resolve once per render (sampling.hpp): which channel feeds each
// TF table axis, and whether the options make sense.
#include <cmath>
#include <string>
#include <utility>

#include "sampling.hpp"
#include "volsig/error.hpp"

namespace volsig::render {

const FloatBuffer* SampleChannels::channel(tf::Quantity q) const {
  const FloatBuffer* c = nullptr;
  switch (q) {
    case tf::Quantity::value: c = &value; break;
    case tf::Quantity::gradmag: c = &gradmag; break;
    case tf::Quantity::d2: c = &d2; break;
    case tf::Quantity::cov: c = &cov; break;
    case tf::Quantity::time: break;  // no channel: a TF space is never over time
  }
  return c != nullptr && !c->empty() ? c : nullptr;
}

namespace detail {

AxisChannels resolve_axes(const tf::Table& table, const SampleChannels& channels) {
  const int dims = static_cast<int>(table.axes.size());
  if (dims < 1 || dims > 3)
    throw Error("", "render/table", "a TF table has 1 to 3 axes, not " + std::to_string(dims));
  std::size_t entries = 1;
  for (const auto& a : table.axes) entries *= static_cast<std::size_t>(a.bins > 0 ? a.bins : 0);
  if (entries == 0 || table.rgba.size() != entries)
    throw Error("", "render/table", "the TF table holds " + std::to_string(table.rgba.size()) +
                                " entries, not the " + std::to_string(entries) + " its axes give");
  std::string kind;
  for (const auto& a : table.axes) kind += (kind.empty() ? "" : " × ") + std::string(tf::quantity_name(a.quantity));
  AxisChannels out;
  out.dims = dims;
  for (int a = 0; a < dims; ++a) {
    const tf::Quantity q = table.axes[static_cast<std::size_t>(a)].quantity;
    out.channel[static_cast<std::size_t>(a)] = channels.channel(q);
    if (out.channel[static_cast<std::size_t>(a)] == nullptr)
      throw Error("", "render/table", "the TF is over " + kind + ": the renderer has no " + tf::quantity_name(q));
  }
  return out;
}

void check_options(const RenderOptions& o) {
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(o.step)) throw Error("", "render/step_length", "must be > 0");
  if (!positive(o.reference_step)) throw Error("", "reference_step", "must be > 0");
  if (o.tile < 1) throw Error("", "tile", "must be ≥ 1 pixel");
  if (o.threads < 0) throw Error("", "threads", "must be ≥ 0 (0: oneTBB's default)");
  if (o.subsample != 1 && o.subsample != 2 && o.subsample != 4 && o.subsample != 8)
    throw Error("", "subsample", "must be 1, 2, 4 or 8, not " + std::to_string(o.subsample));
  if (!(o.termination > 0)) throw Error("", "termination", "must be > 0 (≥ 1: never stop early)");
  const Lighting& l = o.lighting;
  for (double v : {l.ambient, l.diffuse, l.specular, l.shininess})
    if (!(v >= 0) || !std::isfinite(v))
      throw Error("", "lighting", "ambient, diffuse, specular and shininess must be finite and ≥ 0");
}

void check_channels(const SampleChannels& c, std::size_t samples, const char* unit) {
  const std::pair<const char*, const FloatBuffer*> all[] = {
      {"value", &c.value}, {"gradmag", &c.gradmag}, {"d2", &c.d2}, {"cov", &c.cov},
      {"gx", &c.gx},       {"gy", &c.gy},           {"gz", &c.gz}};
  if (c.value.empty()) throw Error("", "value", "the renderer needs the value channel");
  for (const auto& [name, v] : all)
    if (!v->empty() && v->size() != samples) {
      std::string what = "has ";  // appended, not chained: GCC 12 warns falsely on chains
      what += std::to_string(v->size());
      what += " values for ";
      what += std::to_string(samples);
      what += ' ';
      what += unit;
      throw Error("", name, what);
    }
  const bool any_g = !c.gx.empty() || !c.gy.empty() || !c.gz.empty();
  if (any_g && (c.gx.empty() || c.gy.empty() || c.gz.empty()))
    throw Error("", "gradient", "needs all of gx, gy, gz or none");
}

}  // namespace detail
}  // namespace volsig::render
