// SPDX-License-Identifier: MIT
// Ensemble operators (METHODS.md §7), entry by entry on weighted inputs. One table of
// names in enum order; every result is clamped to [0, 1] so a chain of
// members left to right stays a valid TF after each step.
#include <algorithm>
#include <array>

#include "volsig/tf/ensemble.hpp"

namespace volsig::tf {

namespace {

constexpr OperatorInfo kOperators[] = {
    {Operator::add, "add", "colour c1 + c2, opacity a1 + a2"},
    {Operator::and_, "and", "colour max(c1, c2), opacity min(a1, a2)"},
    {Operator::xor_, "xor", "fuzzy exclusive or per channel: max(min(x, 1 - y), min(1 - x, y))"},
    {Operator::subtract, "subtract", "colour c1 - c2, opacity a1 - a2"},
    {Operator::max, "max", "colour max(c1, c2), opacity max(a1, a2)"},
    {Operator::multiply, "multiply", "colour c1 c2, opacity a1 a2"},
};
static_assert(std::size(kOperators) == static_cast<std::size_t>(Operator::multiply) + 1,
              "one row per Operator");
constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < std::size(kOperators); ++i)
    if (static_cast<std::size_t>(kOperators[i].id) != i) return false;
  return true;
}
static_assert(in_enum_order(), "operator_name indexes kOperators by enumerator");

float clamp01(float x) { return std::clamp(x, 0.0f, 1.0f); }

// Fuzzy exclusive or with a∧b = min, a∨b = max, ¬a = 1 − a (METHODS.md §7 decision).
float fuzzy_xor(float x, float y) { return std::max(std::min(x, 1 - y), std::min(1 - x, y)); }

Rgba raw(Operator op, const Rgba& p, const Rgba& q) {
  switch (op) {
    case Operator::add:
      return {p.r + q.r, p.g + q.g, p.b + q.b, p.a + q.a};
    case Operator::and_:  // colour max, opacity min
      return {std::max(p.r, q.r), std::max(p.g, q.g), std::max(p.b, q.b), std::min(p.a, q.a)};
    case Operator::xor_:
      return {fuzzy_xor(p.r, q.r), fuzzy_xor(p.g, q.g), fuzzy_xor(p.b, q.b), fuzzy_xor(p.a, q.a)};
    case Operator::subtract:
      return {p.r - q.r, p.g - q.g, p.b - q.b, p.a - q.a};
    case Operator::max:
      return {std::max(p.r, q.r), std::max(p.g, q.g), std::max(p.b, q.b), std::max(p.a, q.a)};
    case Operator::multiply:
      return {p.r * q.r, p.g * q.g, p.b * q.b, p.a * q.a};
  }
  return p;
}

}  // namespace

std::span<const OperatorInfo> operator_registry() { return kOperators; }

const char* operator_name(Operator op) { return kOperators[static_cast<int>(op)].name; }

std::optional<Operator> parse_operator(std::string_view name) {
  for (const OperatorInfo& o : kOperators)
    if (name == o.name) return o.id;
  return std::nullopt;
}

Rgba combine(Operator op, Rgba a, Rgba b) {
  const Rgba c = raw(op, a, b);
  return {clamp01(c.r), clamp01(c.g), clamp01(c.b), clamp01(c.a)};
}

Rgba weighted(Rgba c, double w) {
  const auto f = static_cast<float>(w);
  return {c.r * f, c.g * f, c.b * f, c.a * f};
}

}  // namespace volsig::tf
