// SPDX-License-Identifier: MIT
// The one table of quantity names (docs/STATISTICS.md, docs/TF_FORMAT.md).
#include "volsig/quantity.hpp"

#include <array>

namespace volsig {

namespace {

struct QuantityName {
  Quantity q;
  const char* name;
};
constexpr std::array<QuantityName, 5> kQuantities{{
    {Quantity::value, "value"},
    {Quantity::gradmag, "gradmag"},
    {Quantity::d2, "d2"},
    {Quantity::cov, "cov"},
    {Quantity::time, "time"},
}};

constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kQuantities.size(); ++i)
    if (static_cast<std::size_t>(kQuantities[i].q) != i) return false;
  return true;
}
static_assert(kQuantities.size() == static_cast<std::size_t>(Quantity::time) + 1 &&
                  rows_in_enum_order(),
              "every Quantity needs one row, in enum order (quantity_name indexes the table)");

}  // namespace

const char* quantity_name(Quantity q) { return kQuantities.at(static_cast<std::size_t>(q)).name; }

std::optional<Quantity> parse_quantity(std::string_view name) {
  for (const auto& e : kQuantities)
    if (name == e.name) return e.q;
  return std::nullopt;
}

}  // namespace volsig
