// SPDX-License-Identifier: MIT
// The CLI's one table from library field paths to flags (apps/volsig/field_flags.cpp):
// every field the statistics and render layers name maps to the flag that sets it, other
// fields pass through, and the volsig command prints the flag.
#include <string>

#include "field_flags.hpp"
#include "support/test_support.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::cli {
namespace {

TEST(FieldFlags, EveryLibraryFieldHasItsFlag) {
  const std::pair<const char*, const char*> table[] = {
      {"estimator/gradient", "--gradient"},   {"estimator/second", "--d2"},
      {"estimator/k", "--k"},                 {"estimator/neighbourhood", "--neighbourhood"},
      {"estimator/smooth_levels", "--smooth"}, {"estimator/outlier_sigmas", "--outlier"},
      {"histogram/x", "--x"},                 {"histogram/y", "--y"},
      {"histogram/z", "--z"},                 {"histogram/bins", "--bins"},
      {"histogram/time_step", "--time"},      {"histogram/all_steps", "--all-steps"},
      {"derive/time_step", "--time"},         {"smooth/time_step", "--time"},
      {"smooth/levels", "--levels"},          {"render/time_step", "--time"},
      {"render/table", "--tf"},               {"render/step", "--data-step"},
      {"render/step_length", "--step"},       {"render/highlight", "--highlight"},
      {"study/only", "--only"},               {"study/data", "--data"},
      {"tf/auto/min_gradient", "--min-gradient"}, {"tf/new/space", "--space"},
      {"tf/new/presets", "--preset"},         {"tf/combine/space", "--space"},
      {"tf/combine/ops", "--op"},             {"tf/combine/weights", "--weights"},
      {"tf/keyframe/keys", "--key"},          {"tf/keyframe/curves", "--curve"}};
  for (const auto& [field, flag] : table) EXPECT_EQ(flag_of(field), flag) << field;
  // Fields that are no option pass through: file fields, document paths, flags.
  for (const char* other : {"sizes", "spaces[0].axes", "--tf", "", "estimator/"})
    EXPECT_EQ(flag_of(other), other);
}

TEST(FieldFlags, KeepsFileAndMessage) {
  const Dataset grid = synth::sphere_grid({}, 4);
  try {
    stats::EstimatorOptions{.gradient = deriv::Gradient::knn_wls}.validate(grid);
    ADD_FAILURE() << "a mesh estimator was accepted on a grid";
  } catch (const Error& e) {
    const Error mapped = with_flag(e);
    EXPECT_EQ(mapped.field(), "--gradient");
    EXPECT_EQ(mapped.detail(), e.detail());
    EXPECT_EQ(mapped.file(), e.file());
  }
  const Error series(grid.source, "histogram/y", "cov needs a time series (more than one step)");
  EXPECT_EQ(std::string(with_flag(series).what()),
            grid.source + ": --y: cov needs a time series (more than one step)");
}

TEST(FieldFlags, TheCommandPrintsTheFlag) {
  test::TempDir dir;
  const auto s = (dir / "s.nrrd").string();
  ASSERT_EQ(test::run_cli({"synth", "sphere", "--grid", "8", "-o", s, "-q"}).exit_code, 0);
  const auto r = test::run_cli({"hist", s, "-o", (dir / "h.png").string(), "--gradient", "knn-wls"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gradient: knn-wls is for meshes"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("estimator/"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace volsig::cli
