// SPDX-License-Identifier: MIT
// Every dataset in ../shared/data gets a value × |∇f| and a value × f''
// histogram without error; meshes report degenerate neighbourhoods instead of NaN.
#include <nlohmann/json.hpp>

#include "cli/manifest.hpp"
#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::Expected;

class SharedDataHist : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedDataHist, ValueGradientAndValueD2Pictures) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Expected& e = GetParam();
  test::TempDir dir;
  for (const char* y : {"gradmag", "d2"}) {
    std::vector<std::string> args{"hist", "--y", y, "--bins", "256x256", "-o", (dir / "h.png").string(), "--json",
                                  "-q"};
    for (const auto& a : test::input_args(e, test::shared_data())) args.push_back(a);
    const auto r = test::run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << y << ": " << r.err;
    const json j = json::parse(r.out);
    // Every sample of the (first) step lands somewhere: automatic ranges leave none out.
    EXPECT_EQ(j["samples"].get<std::size_t>() + j["nonfinite"].get<std::size_t>(), e.points) << y;
    EXPECT_EQ(j["out_of_range"], 0) << y;
    EXPECT_TRUE(std::filesystem::exists(dir / "h.png"));
    if (std::string(e.kind) == "unstructured") {
      EXPECT_TRUE(j["degenerate"].is_number());
    }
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
