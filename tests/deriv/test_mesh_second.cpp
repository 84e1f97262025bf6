// SPDX-License-Identifier: MIT
// PENDING: placeholder until written
#include "support/test_support.hpp"
