// SPDX-License-Identifier: MIT
#include "tf_cli.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::cli {

void add_data_options(CLI::App* cmd, DataOptions& o) {
  add_input_options(cmd, o.in);
  add_stats_options(cmd, o.stats);
  cmd->add_option("--data-step", o.step, "Time step of a series to histogram (default 0)");
}

stats::HistogramRequest base_request(const DataOptions& o) {
  stats::HistogramRequest r;
  r.estimator = to_estimator(o.stats);
  r.time_step = o.step;
  return r;
}

std::unique_ptr<Session> open_session(const std::vector<std::string>& inputs, const DataOptions& o,
                                      bool quiet) {
  const stats::EstimatorOptions estimator = to_estimator(o.stats);  // bad options before reading
  auto session = Session::open(read_input(inputs, o.in, quiet), {.warm_up = false});
  session->set_estimator(estimator);
  return session;
}

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double number(const std::string& text, const std::string& option, const std::string& whole) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw Error("", option, "expected a number, got '" + text + "' in '" + whole + "'");
  return v;
}

}  // namespace

double parse_number(const std::string& text, const std::string& option) {
  return number(text, option, text);
}

std::vector<int> parse_sizes(const std::string& text, const std::string& option) {
  std::vector<int> out;
  for (const std::string& part : split(text, 'x')) {
    const double v = number(part, option, text);
    if (v < 1 || v > 4096 || v != std::floor(v))
      throw Error("", option, "expected sizes from 1 to 4096 like 256x256, got '" + text + "'");
    out.push_back(static_cast<int>(v));
  }
  if (out.size() > 3) throw Error("", option, "expected at most three sizes, got '" + text + "'");
  return out;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const std::string& part : split(text, ',')) out.push_back(number(part, option, text));
  return out;
}

std::vector<std::pair<double, double>> parse_pairs(const std::string& text, const std::string& option) {
  std::vector<std::pair<double, double>> out;
  for (const std::string& part : split(text, ',')) {
    const auto xy = split(part, ':');
    if (xy.size() != 2) throw Error("", option, "expected x:y pairs like 0:0,0.5:0.8,1:1, got '" + text + "'");
    out.emplace_back(number(xy[0], option, text), number(xy[1], option, text));
  }
  return out;
}

tf::TransitionCurve parse_curve(const std::string& text, const std::string& option) {
  tf::TransitionCurve c;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const auto k = tf::parse_curve_kind(kind);
  if (!k)
    throw Error("", option, "expected " + registry::choice_list("transition-curve") +
                                " (monotone:X:Y,…), got '" + text + "'");
  c.kind = *k;
  if (c.kind == tf::TransitionCurve::Kind::monotone) {
    if (colon == std::string::npos)
      throw Error("", option, "monotone needs control points, e.g. monotone:0:0,0.3:0.6,1:1");
    c.points = parse_pairs(text.substr(colon + 1), option);
  } else if (colon != std::string::npos) {
    throw Error("", option, kind + " takes no control points");
  }
  c.validate(option);
  return c;
}

tf::Document load_tf(const std::string& path) { return tf::load_document_file(path).document(); }

void report_written(const std::string& path, const std::string& what, bool quiet) {
  if (!quiet) std::cerr << "volsig: wrote " << path << " (" << what << ")\n";
}

}  // namespace volsig::cli
