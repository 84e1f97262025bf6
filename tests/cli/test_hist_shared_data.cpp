// SPDX-License-Identifier: MIT
// Every dataset in ../shared/data gets a value × |∇f| and a value × f''
// histogram without error; meshes report degenerate neighbourhoods instead of NaN; an
// automatic axis that cuts a tail cuts at most the budget of METHODS.md §5, into the edge
// rows, and the exact range then holds every sample.
#include <nlohmann/json.hpp>

#include "cli/manifest.hpp"
#include "support/test_support.hpp"
#include "volsig/histogram.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::Expected;

class SharedDataHist : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedDataHist, ValueGradientAndValueD2Pictures) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Expected& e = GetParam();
  test::TempDir dir;
  const auto hist = [&](const char* y, bool exact) {
    std::vector<std::string> args{"hist", "--y", y, "--bins", "256x256", "-o", (dir / "h.png").string(), "--json",
                                  "-q"};
    if (exact) args.insert(args.end(), {"--range-y", "exact"});
    for (const auto& a : test::input_args(e, test::shared_data())) args.push_back(a);
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << y << ": " << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  };
  for (const char* y : {"gradmag", "d2"}) {
    const json j = hist(y, false);
    ASSERT_FALSE(j.empty()) << y;
    // Every sample of the (first) step lands in a bin or in the y axis's edge rows.
    const auto out = j["out_of_range"].get<std::size_t>();
    EXPECT_EQ(j["samples"].get<std::size_t>() + j["nonfinite"].get<std::size_t>() + out, e.points) << y;
    EXPECT_EQ(out, j["overflow"].get<std::size_t>() + j["underflow"].get<std::size_t>()) << y;
    const auto budget = static_cast<std::size_t>(hist::kTailFraction / 2 * double(e.points));
    EXPECT_LE(out, 2 * budget) << y;
    EXPECT_TRUE(std::filesystem::exists(dir / "h.png"));
    if (std::string(e.kind) == "unstructured") {
      EXPECT_TRUE(j["degenerate"].is_number());
    }
    if (j["clipped"].empty()) {
      EXPECT_EQ(out, 0u) << y;
      continue;
    }
    EXPECT_EQ(j["clipped"], json::array({"y"})) << y;
    const json x = hist(y, true);
    ASSERT_FALSE(x.empty()) << y;
    EXPECT_EQ(x["out_of_range"], 0) << y << " exact";
    EXPECT_EQ(x["range_y"], j["exact_range_y"]) << y << " exact";
  }
}

INSTANTIATE_TEST_SUITE_P(Manifest, SharedDataHist, ::testing::ValuesIn(test::manifest()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace volsig
