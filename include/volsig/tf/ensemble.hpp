// SPDX-License-Identifier: MIT
#pragma once
// Ensembles (METHODS.md §7): the operators that combine weighted TFs entry by entry, and
// ensembles of members (TF or ensemble ids) over one space.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/tf/rgba.hpp"

namespace volsig::tf {

// METHODS.md §7. Each input is first multiplied (colour and opacity) by its weight; then
// entry by entry: add: C1+C2, α1+α2; and: max C, min α; xor: fuzzy x⊕y = max(min(x,1−y),
// min(1−x,y)) per channel and α; subtract: C1−C2, α1−α2; max: max C, max α; multiply:
// C1·C2, α1·α2. Every result is clamped to [0, 1].
enum class Operator { add, and_, xor_, subtract, max, multiply };
const char* operator_name(Operator op);  // "add", "and", "xor", "subtract", "max", "multiply"
std::optional<Operator> parse_operator(std::string_view name);
struct OperatorInfo {
  Operator id;
  const char* name;
  const char* summary;
};
std::span<const OperatorInfo> operator_registry();
Rgba combine(Operator op, Rgba a, Rgba b);  // both already weighted; result clamped
Rgba weighted(Rgba c, double w);             // colour and opacity × w (not clamped)

struct Member {
  std::string ref;      // a TF or ensemble id
  double weight = 1;    // ≥ 0
  Operator op = Operator::add;  // how it combines with the members before it (ignored on
                                // the first member, which starts the result)
  friend bool operator==(const Member&, const Member&) = default;
};
// Members left to right over one space. A member over fewer axes is extruded (replicated
// along the missing axes); one over more axes is reduced with the histogram counts of its
// own space (METHODS.md §7), so baking it needs that histogram.
struct Ensemble {
  std::string id, space, name;
  std::vector<Member> members;
  friend bool operator==(const Ensemble&, const Ensemble&) = default;
};

}  // namespace volsig::tf
