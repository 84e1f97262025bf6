// SPDX-License-Identifier: MIT
// The registry as text: how a parameter's type, default and range read, and the docs page
// docs/METHODS_REGISTRY.md (`volsig methods --markdown`; a test compares the two).
#include <charconv>
#include <cmath>
#include <string>

#include "volsig/registry.hpp"

namespace volsig::registry {

namespace {

// The shortest text that reads back as the same double ("32", "0.5", "1e-06").
std::string shortest(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A table cell: '|' would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// Built by appending: GCC 12 reports a false -Wrestrict for "literal" + std::string at -O3.
std::string code(std::string_view text) {
  std::string out = "`";
  out += text;
  out += '`';
  return out;
}

bool numeric(const Parameter& p) {
  return p.type == Parameter::Type::integer || p.type == Parameter::Type::number;
}

}  // namespace

std::string type_text(const Parameter& p) {
  switch (p.type) {
    case Parameter::Type::integer: return "integer";
    case Parameter::Type::number: return "number";
    case Parameter::Type::boolean: return "boolean";
    case Parameter::Type::choice: return "choice of " + std::string(p.choices_of);
    case Parameter::Type::text: return "text";
  }
  return "text";
}

std::string default_text(const Parameter& p) {
  if (p.required) return "";
  if (numeric(p)) return shortest(p.default_value);
  if (p.type == Parameter::Type::boolean) return p.default_value != 0 ? "true" : "false";
  return std::string(p.default_text);
}

std::string range_text(const Parameter& p) {
  if (!numeric(p)) return "";
  const bool open_min = p.exclusive_min || std::isinf(p.min);
  std::string out = open_min ? "(" : "[";
  out += shortest(p.min);
  out += ", ";
  out += shortest(p.max);
  out += std::isinf(p.max) ? ")" : "]";
  return out;
}

std::string to_markdown() {
  std::string md =
      "# Methods registry\n"
      "\n"
      "Every named method of volsig, as the library's registry (`include/volsig/registry.hpp`)\n"
      "gathers it from the layers' own tables: the names the CLI, the server and TF documents\n"
      "accept, with their parameters, defaults and limits. The formulas are in METHODS.md.\n"
      "\n"
      "This page is the output of `volsig methods --markdown`; do not edit it by hand. After a\n"
      "change to a table, regenerate it with\n"
      "`build/apps/volsig/volsig methods --markdown > docs/METHODS_REGISTRY.md`\n"
      "(a test fails while the two differ).\n"
      "\n"
      "Categories:";
  const auto& cats = categories();
  for (std::size_t i = 0; i < cats.size(); ++i)
    md += std::string(i == 0 ? " " : ", ") + "[" + std::string(cats[i].id) + "](#" +
          std::string(cats[i].id) + ")";
  md += ".\n";
  for (const Category& c : cats) {
    md += "\n## " + std::string(c.id) + "\n\n" + cell(c.summary) + ".\n\n";
    md += "| name | applies to | what it is |\n|---|---|---|\n";
    bool any_parameter = false;
    for (const Entry& e : c.entries) {
      md += "| " + code(e.name) + " | " + (e.applies_to.empty() ? "" : cell(e.applies_to)) + " | " +
            cell(e.summary) + " |\n";
      any_parameter = any_parameter || !e.parameters.empty();
    }
    if (!any_parameter) continue;
    md += "\nParameters:\n\n| of | parameter | type | default | range | what it is |\n"
          "|---|---|---|---|---|---|\n";
    for (const Entry& e : c.entries)
      for (const Parameter& p : e.parameters) {
        const std::string def = p.required ? "(required)" : code(default_text(p));
        std::string type = type_text(p);
        if (p.type == Parameter::Type::choice)
          type = "choice of [" + std::string(p.choices_of) + "](#" + std::string(p.choices_of) + ")";
        md += "| " + code(e.name) + " | " + code(p.name) + " | " + type + " | " + def + " | " +
              range_text(p) + " | " + cell(p.summary) + " |\n";
      }
  }
  return md;
}

}  // namespace volsig::registry
