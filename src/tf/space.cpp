// SPDX-License-Identifier: MIT
// Histogram quantities and TF spaces by name (METHODS.md §5, §7). One table maps each
// quantity to its name; the five space kinds are the ones the histograms can produce.
#include <array>
#include <string>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {

struct QuantityName {
  Quantity q;
  const char* name;
};
constexpr std::array<QuantityName, 4> kQuantities{{
    {Quantity::value, "value"},
    {Quantity::gradmag, "gradmag"},
    {Quantity::d2, "d2"},
    {Quantity::cov, "cov"},
}};

// The space kinds a histogram can have: value first, then its companions.
const std::array<std::vector<Quantity>, 5>& space_kinds() {
  static const std::array<std::vector<Quantity>, 5> kinds{{
      {Quantity::value},
      {Quantity::value, Quantity::gradmag},
      {Quantity::value, Quantity::d2},
      {Quantity::value, Quantity::cov},
      {Quantity::value, Quantity::gradmag, Quantity::d2},
  }};
  return kinds;
}

std::string join_kind(const std::vector<Quantity>& qs) {
  std::string out;
  for (const Quantity q : qs) {
    if (!out.empty()) out += '-';
    out += quantity_name(q);
  }
  return out;
}

}  // namespace

const char* quantity_name(Quantity q) {
  for (const auto& e : kQuantities)
    if (e.q == q) return e.name;
  return "?";
}

std::optional<Quantity> parse_quantity(std::string_view name) {
  for (const auto& e : kQuantities)
    if (name == e.name) return e.q;
  return std::nullopt;
}

std::string Space::kind() const {
  std::vector<Quantity> qs;
  qs.reserve(axes.size());
  for (const auto& a : axes) qs.push_back(a.quantity);
  return join_kind(qs);
}

std::optional<std::vector<Quantity>> parse_space_kind(std::string_view kind) {
  for (const auto& qs : space_kinds())
    if (kind == join_kind(qs)) return qs;
  return std::nullopt;
}

}  // namespace volsig::tf
