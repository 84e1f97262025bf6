// SPDX-License-Identifier: MIT
#pragma once
// What a histogram axis, a TF space axis or a render channel measures (METHODS.md §5–§7):
// one name table shared by the statistics pipeline, the histograms, the TF documents and
// the CLI.
#include <optional>
#include <string_view>

namespace volsig {

// value: f; gradmag: |∇f|; d2: f'' (METHODS.md §2); cov: the coefficient of variation over
// time (§6); time: the time step (the rows of the time histogram).
enum class Quantity { value, gradmag, d2, cov, time };
const char* quantity_name(Quantity q);  // "value", "gradmag", "d2", "cov", "time"
std::optional<Quantity> parse_quantity(std::string_view name);

}  // namespace volsig
