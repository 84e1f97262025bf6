// SPDX-License-Identifier: MIT
#pragma once
// The options of volsig's requests (a histogram, derivatives, smoothing, a render, a read)
// as every front end offers them: the CLI's flags, the Python module's keywords and the
// server's members. Each has one summary, written here once, so that `volsig hist --help`
// and Python's help(volsig.histogram) say the same thing, and named choices are parsed by
// one function each, with one message. Defaults are read from the library's own request
// structs (stats::EstimatorOptions, stats::HistogramRequest, RenderRequest, ...).
#include <string>
#include <string_view>
#include <vector>

#include "volsig/derivatives.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/quantity.hpp"

namespace volsig::registry {

struct RequestOption {
  std::string_view name;  // the Python keyword and the server's member: "gradient", "second"
  std::string_view flag;  // the CLI's flag: "--gradient", "--d2"
  std::string summary;    // one sentence, with the choices where the option names a method
  std::string default_text;  // the library's default as text; "" where it depends on the data
};

// Every option, in the order the front ends list them.
const std::vector<RequestOption>& request_options();
// Throws volsig::Error (field "registry/options") for an unknown name.
const RequestOption& request_option(std::string_view name);
// The summary of an option, for a CLI flag's help.
std::string summary(std::string_view name);

// Named choices from what a user typed; Error(field, "expected <the registry's choices>,
// got '<text>'") for anything else. `field` is the front end's name for the option
// ("--d2", "second", "estimator/second").
deriv::Gradient gradient_named(std::string_view text, std::string_view field);
deriv::SecondDerivative second_derivative_named(std::string_view text, std::string_view field);
deriv::NeighbourhoodKind neighbourhood_named(std::string_view text, std::string_view field);
Quantity quantity_named(std::string_view text, std::string_view field);

}  // namespace volsig::registry
