// SPDX-License-Identifier: MIT
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace volsig {
namespace {

TEST(DemoCommand, WritesTheSphereAndItsInfo) {
  test::TempDir dir;
  const auto out = (dir / "demo").string();
  const auto r = test::run_cli({"demo", "-o", out, "--grid", "32", "--points", "3000", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("output in"), std::string::npos);
  for (const char* f : {"sphere.nrrd", "sphere.info.json", "sphere_mesh.vtu", "sphere_mesh.info.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "demo" / f)) << f;
  const auto j = nlohmann::json::parse(test::read_text(dir / "demo" / "sphere.info.json"));
  EXPECT_EQ(j["points"], 32 * 32 * 32);
  EXPECT_EQ(j["kind"], "structured");
  const auto m = nlohmann::json::parse(test::read_text(dir / "demo" / "sphere_mesh.info.json"));
  EXPECT_EQ(m["kind"], "unstructured");
  EXPECT_EQ(m["points"], 3008);
}

}  // namespace
}  // namespace volsig
