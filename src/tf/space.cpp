// SPDX-License-Identifier: MIT
// TF spaces by name (METHODS.md §5, §7): the five space kinds are the ones the histograms
// can produce (the quantity names are volsig/quantity.hpp's).
#include <array>
#include <string>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {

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
