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
  for (const char* f : {"sphere.nrrd", "sphere.info.json", "sphere_mesh.vtu", "sphere_mesh.info.json",
                        "sphere.tf.json", "sphere_render.png", "marschner_lobb.nrrd",
                        "marschner_lobb.tf.json", "marschner_lobb_render.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "demo" / f)) << f;
  const auto j = nlohmann::json::parse(test::read_text(dir / "demo" / "sphere.info.json"));
  EXPECT_EQ(j["points"], 32 * 32 * 32);
  EXPECT_EQ(j["kind"], "structured");
  const auto m = nlohmann::json::parse(test::read_text(dir / "demo" / "sphere_mesh.info.json"));
  EXPECT_EQ(m["kind"], "unstructured");
  EXPECT_EQ(m["points"], 3008);
  // The automatic TFs are ordinary documents volsig reads back.
  for (const char* f : {"sphere.tf.json", "marschner_lobb.tf.json"}) {
    const auto c = test::run_cli({"tf", "check", (dir / "demo" / f).string()});
    EXPECT_EQ(c.exit_code, 0) << f << ": " << c.err;
  }
}

}  // namespace
}  // namespace volsig
