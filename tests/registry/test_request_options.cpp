// SPDX-License-Identifier: MIT
// The request options: one entry per name, the named-choice parsers accept exactly the
// registry's names and refuse anything else with the caller's field and the choices, and
// the defaults shown are the ones the library's request structs start from.
#include <set>
#include <string>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/request_options.hpp"
#include "volsig/session.hpp"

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

TEST(RequestOptions, DefaultsAreTheRequestStructs) {
  const stats::EstimatorOptions e;
  EXPECT_EQ(registry::request_option("k").default_text, std::to_string(e.k));
  EXPECT_EQ(registry::request_option("second").default_text, deriv::second_derivative_name(e.second));
  EXPECT_EQ(registry::request_option("neighbourhood").default_text, deriv::neighbourhood_name(e.neighbourhood));
  const stats::HistogramRequest h;
  EXPECT_EQ(registry::request_option("bins").default_text,
            std::to_string(h.bins_x) + "x" + std::to_string(h.bins_y));
  const RenderRequest r;
  EXPECT_EQ(std::stod(registry::request_option("azimuth").default_text), r.camera.azimuth);
  EXPECT_EQ(std::stod(registry::request_option("step_length").default_text), r.step_length);
}

TEST(RequestOptions, KeywordDocsAreOneLinePerOption) {
  const std::string docs = registry::keyword_docs({"k", "smooth"});
  EXPECT_EQ(docs, "k: " + registry::summary("k") + "\nsmooth: " + registry::summary("smooth"));
}

}  // namespace
}  // namespace volsig
