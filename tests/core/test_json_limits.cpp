// SPDX-License-Identifier: MIT
// The JSON limits (include/volsig/json_limits.hpp): nesting counted on the text as a JSON
// parser would see it (brackets in strings, escaped quotes), and the size limit.
#include <gtest/gtest.h>

#include <string>

#include "volsig/error.hpp"
#include "volsig/json_limits.hpp"

namespace volsig {
namespace {

std::string nested(int depth) { return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']'); }

std::string refusal(const std::string& text, std::size_t max_bytes = 1 << 20, int depth = 64) {
  try {
    check_json_limits(text, "doc.json", "body", max_bytes, depth);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(JsonLimits, DepthAtTheLimitPassesOneMoreIsRefused) {
  EXPECT_EQ(refusal(nested(64)), "");
  const std::string e = refusal(nested(65));
  EXPECT_NE(e.find("doc.json"), std::string::npos) << e;
  EXPECT_NE(e.find("body"), std::string::npos) << e;
  EXPECT_NE(e.find("deeper than 64"), std::string::npos) << e;
  EXPECT_NE(e.find("at byte 64"), std::string::npos) << e;  // the 65th '[' is byte 64
  // Objects count as arrays do, and siblings do not add up.
  std::string objects;
  for (int i = 0; i < 65; ++i) objects += "{\"a\":";
  objects += "1" + std::string(65, '}');
  EXPECT_NE(refusal(objects), "");
  std::string siblings = "[";
  for (int i = 0; i < 1000; ++i) siblings += nested(60) + ",";
  siblings += "1]";
  EXPECT_EQ(refusal(siblings), "");
}

TEST(JsonLimits, BracketsInStringsDoNotCount) {
  const std::string in_string = "[\"" + std::string(1000, '[') + "\"]";
  EXPECT_EQ(refusal(in_string), "");
  // An escaped quote does not end the string; an escaped backslash before a quote does.
  EXPECT_EQ(refusal("[\"\\\"" + std::string(1000, '{') + "\"]"), "");
  EXPECT_NE(refusal("[\"\\\\\"" + std::string(100, '[') + std::string(100, ']') + "]"), "");
}

TEST(JsonLimits, SizeIsCheckedFirst) {
  EXPECT_EQ(refusal(std::string(100, ' '), 100), "");
  EXPECT_NE(refusal(std::string(101, ' '), 100).find("more than the limit of 100"), std::string::npos);
}

}  // namespace
}  // namespace volsig
