// SPDX-License-Identifier: MIT
// docs/METHODS_REGISTRY.md is the registry's Markdown (`volsig methods --markdown`),
// committed: this fails when a table changed and the page was not regenerated.
#include <string>

#include "support/test_support.hpp"
#include "volsig/registry.hpp"

namespace volsig {
namespace {

TEST(MethodsPage, DocsPageIsTheRegistrysMarkdown) {
  const test::fs::path page = test::source_dir() / "docs" / "METHODS_REGISTRY.md";
  const std::string regenerate =
      "; regenerate it from the repository root with\n"
      "  build/apps/volsig/volsig methods --markdown > docs/METHODS_REGISTRY.md";
  ASSERT_TRUE(test::fs::exists(page)) << page.string() << " is missing" << regenerate;
  EXPECT_TRUE(test::read_text(page) == registry::to_markdown())
      << page.string() << " differs from the registry" << regenerate;
}

TEST(MethodsPage, HasASectionPerCategoryAndARowPerEntry) {
  const std::string md = registry::to_markdown();
  for (const registry::Category& c : registry::categories()) {
    EXPECT_NE(md.find("\n## " + std::string(c.id) + "\n"), std::string::npos) << c.id;
    for (const registry::Entry& e : c.entries)
      EXPECT_NE(md.find("| `" + std::string(e.name) + "` |"), std::string::npos) << e.name;
  }
  // A '|' inside a summary is escaped, or the table would gain columns.
  EXPECT_NE(md.find("grad\\|grad f\\|"), std::string::npos);
}

}  // namespace
}  // namespace volsig
