// SPDX-License-Identifier: MIT
// volsig methods [--json | --markdown]: every named method the library knows, from the one
// registry (volsig/registry.hpp). --markdown prints docs/METHODS_REGISTRY.md.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "volsig/registry.hpp"

namespace volsig::cli {

namespace {

struct MethodsState {
  bool json = false, markdown = false;
};

std::string padded(std::string_view text, std::size_t width) {
  std::string out(text);
  out.resize(std::max(out.size() + 2, width), ' ');
  return out;
}

void print_text(std::ostream& out) {
  for (const registry::Category& c : registry::categories()) {
    out << c.id << ": " << c.summary << "\n";
    for (const registry::Entry& e : c.entries) {
      out << "  " << padded(e.name, 16) << padded(e.applies_to, 15) << e.summary << "\n";
      for (const registry::Parameter& p : e.parameters) {
        out << "    " << p.name << " (" << registry::type_text(p);
        if (p.required)
          out << ", required";
        else
          out << ", default " << registry::default_text(p);
        if (const std::string range = registry::range_text(p); !range.empty()) out << ", in " << range;
        out << "): " << p.summary << "\n";
      }
    }
    out << "\n";
  }
}

}  // namespace

void register_methods(CLI::App& app, const GlobalOptions&) {
  auto st = std::make_shared<MethodsState>();
  CLI::App* cmd = app.add_subcommand("methods", "List every named method (estimators, filters, TF operators, presets) with its parameters");
  auto* json = cmd->add_flag("--json", st->json, "As JSON (what the server's /api/methods returns)");
  cmd->add_flag("--markdown", st->markdown, "As Markdown (docs/METHODS_REGISTRY.md)")->excludes(json);
  cmd->callback([st] {
    if (st->json)
      std::cout << registry::to_json();
    else if (st->markdown)
      std::cout << registry::to_markdown();
    else
      print_text(std::cout);
  });
}

}  // namespace volsig::cli
