// SPDX-License-Identifier: MIT
#pragma once
// ParaView's Python modules for the TF interchange tests. Debian's python3-paraview
// conflicts with python3-vtk9, so scripts/install-deps unpacks its .deb into a folder of
// its own (/opt/volsig/paraview-python as root, else ~/.cache/volsig/paraview-python) and
// /usr/bin/python3 finds it through PYTHONPATH.
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace volsig::test {

// The dist-packages folder holding `paraview`: $VOLSIG_PARAVIEW_PYTHONPATH, then the /opt
// and ~/.cache folders; empty when none holds it.
std::string paraview_pythonpath();
// Runs /usr/bin/python3 on `script` with that folder on PYTHONPATH, and HOME and
// XDG_CONFIG_HOME in a fresh temporary folder: ImportPresets saves the presets to the
// user's ParaView settings, which a test must not touch.
RunResult run_paraview_python(const std::string& script, const std::vector<std::string>& args = {});

#define VOLSIG_REQUIRE_PARAVIEW()                                                          \
  do {                                                                                     \
    if (::volsig::test::paraview_pythonpath().empty())                                     \
      GTEST_SKIP() << "ParaView's Python modules are absent (scripts/install-deps unpacks " \
                      "python3-paraview; or set VOLSIG_PARAVIEW_PYTHONPATH)";              \
  } while (0)

}  // namespace volsig::test
