// SPDX-License-Identifier: MIT
// The registry as JSON (include/volsig/registry.hpp): what the server's /api/methods
// returns and `volsig methods --json` prints.
#include <cmath>
#include <nlohmann/json.hpp>

#include "volsig/registry.hpp"

namespace volsig::registry {

namespace {

using nlohmann::json;

const char* type_name(Parameter::Type t) {
  switch (t) {
    case Parameter::Type::integer: return "integer";
    case Parameter::Type::number: return "number";
    case Parameter::Type::boolean: return "boolean";
    case Parameter::Type::choice: return "choice";
    case Parameter::Type::text: return "text";
  }
  return "text";
}

// An integer parameter's numbers as JSON integers; no limit (±∞) as null.
json number_json(const Parameter& p, double v) {
  if (!std::isfinite(v)) return nullptr;
  if (p.type == Parameter::Type::integer) return static_cast<long long>(v);
  return v;
}

json parameter_json(const Parameter& p) {
  json j{{"name", p.name}, {"summary", p.summary}, {"type", type_name(p.type)},
         {"required", p.required}};
  switch (p.type) {
    case Parameter::Type::integer:
    case Parameter::Type::number:
      j["default"] = p.required ? json(nullptr) : number_json(p, p.default_value);
      j["min"] = number_json(p, p.min);
      j["max"] = number_json(p, p.max);
      j["exclusive_min"] = p.exclusive_min;
      break;
    case Parameter::Type::boolean:
      j["default"] = p.required ? json(nullptr) : json(p.default_value != 0);
      break;
    case Parameter::Type::choice:
    case Parameter::Type::text:
      j["default"] = p.required ? json(nullptr) : json(p.default_text);
      if (p.type == Parameter::Type::choice) j["choices_of"] = p.choices_of;
      break;
  }
  return j;
}

}  // namespace

std::string to_json() {
  json cats = json::array();
  for (const Category& c : categories()) {
    json entries = json::array();
    for (const Entry& e : c.entries) {
      json params = json::array();
      for (const Parameter& p : e.parameters) params.push_back(parameter_json(p));
      entries.push_back({{"name", e.name},
                         {"summary", e.summary},
                         {"applies_to", e.applies_to},
                         {"parameters", std::move(params)}});
    }
    cats.push_back({{"id", c.id}, {"summary", c.summary}, {"entries", std::move(entries)}});
  }
  return json{{"categories", std::move(cats)}}.dump(2) + "\n";
}

}  // namespace volsig::registry
