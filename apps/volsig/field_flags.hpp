// SPDX-License-Identifier: MIT
#pragma once
// Library errors name fields ("estimator/gradient"); the CLI's users know flags
// ("--gradient"). The one table between the two, applied where main() prints errors.
#include <string_view>

#include "volsig/error.hpp"

namespace volsig::cli {

// The flag of a library field path, or the field itself when it has no flag (file
// fields such as "sizes", document paths such as "spaces[0].axes").
std::string_view flag_of(std::string_view field);
// The same error with its field replaced by the flag (file and message unchanged).
Error with_flag(const Error& e);

}  // namespace volsig::cli
