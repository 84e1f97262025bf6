// SPDX-License-Identifier: MIT
// Boundary emphasis functions b(p) for the automatic boundary TF (METHODS.md §7,
// tf/auto_boundary.hpp): p is the position relative to the boundary in units of σ, so one
// emphasis ("tent:1") suits data of any boundary thickness.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/tf/auto_boundary.hpp"

namespace volsig::tf {

double Emphasis::operator()(double p_in_sigma) const {
  if (!std::isfinite(p_in_sigma)) return 0;  // no boundary information: transparent
  const double d = (p_in_sigma - offset) / width;
  switch (kind) {
    case Kind::tent: return peak * std::max(0.0, 1.0 - std::abs(d));
    case Kind::box: return std::abs(d) <= 1.0 ? peak : 0.0;
    case Kind::gaussian: return peak * std::exp(-0.5 * d * d);
  }
  throw std::logic_error("Emphasis: unknown kind");
}

namespace {

constexpr std::array<EmphasisInfo, 3> kKinds{{
    {Emphasis::Kind::tent, "tent", "max(0, 1 - |p - o|/w): a tent of half-width w about o"},
    {Emphasis::Kind::box, "box", "1 for |p - o| <= w, else 0"},
    {Emphasis::Kind::gaussian, "gaussian", "exp(-((p - o)/w)^2/2)"},
}};
static_assert(kKinds.size() == static_cast<std::size_t>(Emphasis::Kind::gaussian) + 1,
              "one row per Emphasis::Kind");

std::string kind_names() {
  std::string out;
  for (std::size_t i = 0; i < kKinds.size(); ++i)
    out += (i == 0 ? "" : i + 1 == kKinds.size() ? " or " : ", ") + std::string(kKinds[i].name);
  return out;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// A finite number filling the whole text, else nullopt.
std::optional<double> number(const std::string& s) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front()))) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::span<const EmphasisInfo> emphasis_registry() { return kKinds; }

Emphasis parse_emphasis(const std::string& text, const std::string& option) {
  const std::string usage = "expected KIND:WIDTH[:OFFSET[:PEAK]] with KIND " + kind_names() +
                            " (e.g. tent:1.5:0:0.8), got '" + text + "'";
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() < 2 || parts.size() > 4) throw Error("", option, usage);
  Emphasis e;
  bool known = false;
  for (const EmphasisInfo& k : kKinds)
    if (parts[0] == k.name) {
      e.kind = k.id;
      known = true;
    }
  if (!known) throw Error("", option, "unknown emphasis '" + parts[0] + "'; " + usage);
  std::array<double*, 3> fields{&e.width, &e.offset, &e.peak};
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const auto v = number(parts[i]);
    if (!v) throw Error("", option, "'" + parts[i] + "' is not a number; " + usage);
    *fields[i - 1] = *v;
  }
  if (e.width <= 0) throw Error("", option, "the width must be > 0 (in σ), got '" + parts[1] + "'");
  if (e.peak <= 0 || e.peak > 1)
    throw Error("", option, "the peak opacity must be in (0, 1], got '" + parts[3] + "'");
  return e;
}

}  // namespace volsig::tf
