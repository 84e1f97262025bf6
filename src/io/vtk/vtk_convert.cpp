// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
}  // namespace volsig::io::detail
