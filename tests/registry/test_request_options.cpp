// SPDX-License-Identifier: MIT
// The request options: one entry per name, and the named-choice parsers accept exactly the
// registry's names and refuse anything else with the caller's field and the choices. That
// the CLI and the module show the same sentences and defaults is checked end to end, on
// their own output, by tests/python/test_help.py.
#include <set>
#include <string>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/request_options.hpp"

namespace volsig {
namespace {

TEST(RequestOptions, EachNameOnceWithAFlagAndASentence) {
  std::set<std::string_view> names;
  for (const registry::RequestOption& o : registry::request_options()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name << " twice";
    EXPECT_EQ(o.flag.substr(0, 2), "--") << o.name;
    EXPECT_FALSE(o.summary.empty()) << o.name;
    EXPECT_NE(o.summary.back(), '.') << o.name << ": help lines carry no full stop";
  }
  EXPECT_THROW(registry::request_option("nonsense"), Error);
}

TEST(RequestOptions, EveryRegistryNameParsesAndNothingElse) {
  for (const registry::Entry& e : registry::category("gradient").entries)
    EXPECT_EQ(deriv::gradient_name(registry::gradient_named(e.name, "gradient")), e.name);
  for (const registry::Entry& e : registry::category("second-derivative").entries)
    EXPECT_EQ(deriv::second_derivative_name(registry::second_derivative_named(e.name, "second")), e.name);
  for (const registry::Entry& e : registry::category("neighbourhood").entries)
    EXPECT_EQ(deriv::neighbourhood_name(registry::neighbourhood_named(e.name, "neighbourhood")), e.name);
  for (const char* q : {"value", "gradmag", "d2", "cov", "time"})
    EXPECT_STREQ(quantity_name(registry::quantity_named(q, "x")), q);
}

TEST(RequestOptions, AnUnknownNameNamesTheCallersFieldAndTheChoices) {
  try {
    registry::second_derivative_named("hessain", "--d2");
    FAIL() << "accepted 'hessain'";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "--d2");
    EXPECT_NE(e.detail().find("got 'hessain'"), std::string::npos) << e.what();
    for (const registry::Entry& entry : registry::category("second-derivative").entries)
      EXPECT_NE(e.detail().find(std::string(entry.name)), std::string::npos) << e.what();
  }
  EXPECT_THROW(registry::gradient_named("", "gradient"), Error);
  EXPECT_THROW(registry::neighbourhood_named("ring3", "neighbourhood"), Error);
  EXPECT_THROW(registry::quantity_named("grad", "x"), Error);
}

}  // namespace
}  // namespace volsig
