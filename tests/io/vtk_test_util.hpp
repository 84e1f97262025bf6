// SPDX-License-Identifier: MIT
#pragma once
// Helpers shared by the VTK reader tests: running a fixture script with VTK's own Python
// bindings, parsing the numbers it prints, and tet volumes for split-cell invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "volsig/dataset.hpp"
#include "volsig/error.hpp"

namespace volsig::test {

// Runs `script` with the given arguments; fails the test with VTK's stderr on error.
inline std::string python_ok(const std::string& script, const std::vector<std::string>& args) {
  const RunResult r = run_python(script, args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

inline std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) out.push_back(std::stod(tok));
  return out;
}

// Expects `f` to throw volsig::Error whose message names `file` (and contains `part`).
template <typename F>
void expect_error_naming(F&& f, const std::string& file, const std::string& part = {}) {
  try {
    f();
    ADD_FAILURE() << "no volsig::Error for " << file;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    if (!part.empty()) {
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
    EXPECT_EQ(what.find('\n'), std::string::npos) << "multi-line message: " << what;
  }
}

}  // namespace volsig::test
