// SPDX-License-Identifier: MIT
// `volsig methods` and the help texts that list choices: both read the one registry.
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"
#include "volsig/registry.hpp"

namespace volsig {
namespace {

using test::run_cli;

// Every name of `category` appears in `text`.
void expect_all_names(const std::string& text, std::string_view category, const std::string& where) {
  for (const registry::Entry& e : registry::category(category).entries)
    EXPECT_NE(text.find(std::string(e.name)), std::string::npos)
        << where << " does not mention " << category << " '" << e.name << "'";
}

TEST(MethodsCmd, MarkdownAndJsonAreTheRegistrys) {
  auto r = run_cli({"methods", "--markdown"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out == registry::to_markdown());
  r = run_cli({"methods", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), nlohmann::json::parse(registry::to_json()));
  r = run_cli({"methods", "--json", "--markdown"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(MethodsCmd, TextListsEveryCategoryEntryAndParameter) {
  const auto r = run_cli({"methods"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const registry::Category& c : registry::categories()) {
    EXPECT_NE(r.out.find(std::string(c.id) + ": "), std::string::npos) << c.id;
    expect_all_names(r.out, c.id, "volsig methods");
  }
  EXPECT_NE(r.out.find("k (integer, default 32, in [3, 1024])"), std::string::npos) << r.out;
}

TEST(MethodsCmd, HelpTextsListTheRegistrysChoices) {
  auto r = run_cli({"hist", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_all_names(r.out, "gradient", "hist --help");
  expect_all_names(r.out, "second-derivative", "hist --help");
  expect_all_names(r.out, "neighbourhood", "hist --help");
  r = run_cli({"tf", "combine", "--help"});
  expect_all_names(r.out, "ensemble-operator", "tf combine --help");
  r = run_cli({"tf", "keyframe", "--help"});
  expect_all_names(r.out, "transition-curve", "tf keyframe --help");
  r = run_cli({"tf", "new", "--help"});
  expect_all_names(r.out, "colour-map", "tf new --help");
  expect_all_names(r.out, "preset", "tf new --help");
  r = run_cli({"tf", "auto", "--help"});
  expect_all_names(r.out, "colour-map", "tf auto --help");
  expect_all_names(r.out, "boundary-emphasis", "tf auto --help");
}

TEST(MethodsCmd, UnknownNeighbourhoodListsTheRegistrysNames) {
  test::TempDir dir;
  const std::string mesh = (dir / "mesh.vtu").string();
  auto r = run_cli({"synth", "sphere", "--points", "300", "-o", mesh, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli({"hist", mesh, "--neighbourhood", "ring3", "-o", (dir / "h.png").string(), "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--neighbourhood"), std::string::npos) << r.err;
  expect_all_names(r.err, "neighbourhood", "the --neighbourhood error");
  // And each registry name is accepted.
  for (const registry::Entry& e : registry::category("neighbourhood").entries) {
    r = run_cli({"hist", mesh, "--neighbourhood", std::string(e.name), "--bins", "16x16", "-o",
                 (dir / "h.png").string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << e.name << ": " << r.err;
  }
}

}  // namespace
}  // namespace volsig
