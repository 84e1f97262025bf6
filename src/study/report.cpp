// SPDX-License-Identifier: MIT
// The study report: summary.json (every number, docs/STUDY.md has the schema),
// one PNG per figure in images/, and index.html — self-contained (inline CSS, no scripts,
// fonts or external URLs; images referenced relatively), so it opens from disk. Nothing in
// it depends on the date or the machine except the timings, which the study measured.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/report.hpp"

namespace volsig::study {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// NaN/Inf become null (JSON has no such numbers).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json summary_to_json(const Summary& s) {
  return {{"min", number(s.min)},       {"max", number(s.max)}, {"mean", number(s.mean)},
          {"median", number(s.median)}, {"p99", number(s.p99)}, {"count", s.count},
          {"excluded", s.excluded}};
}

// The picture font is ASCII only: titles go onto the PNGs transliterated ("10⁵ × f'" →
// "10^5 x f'"); the HTML keeps the UTF-8 text.
std::string ascii_title(const std::string& text) {
  std::string out;
  bool in_superscript = false;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    char32_t cp = byte;
    std::size_t len = 1;
    if (byte >= 0xF0) len = 4, cp = byte & 0x07u;
    else if (byte >= 0xE0) len = 3, cp = byte & 0x0Fu;
    else if (byte >= 0xC0) len = 2, cp = byte & 0x1Fu;
    for (std::size_t k = 1; k < len && i + k < text.size(); ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3Fu);
    i += len;
    int sup = -1;
    if (cp == 0x2070) sup = 0;
    else if (cp == 0xB9) sup = 1;
    else if (cp == 0xB2) sup = 2;
    else if (cp == 0xB3) sup = 3;
    else if (cp >= 0x2074 && cp <= 0x2079) sup = static_cast<int>(cp - 0x2070);
    if (sup >= 0) {
      if (!in_superscript) out += '^';
      out += static_cast<char>('0' + sup);
      in_superscript = true;
      continue;
    }
    in_superscript = false;
    if (cp >= 32 && cp <= 126) out += static_cast<char>(cp);
    else if (cp == 0xD7) out += 'x';
    else if (cp == 0xB7 || cp == 0x22C5) out += '*';
    else if (cp == 0x2212 || cp == 0x2013 || cp == 0x2014) out += '-';
    else if (cp == 0x2032) out += '\'';
    else if (cp == 0x2248) out += '~';
    else if (cp == 0x2264) out += "<=";
    else if (cp == 0x2265) out += ">=";
    else if (cp == 0x2026) out += "...";
    else if (cp == 0x03C3) out += "sigma";
    else if (cp == 0x03BC) out += "mu";
    else if (cp == 0x00B1) out += "+-";
    else if (cp == 0x221A) out += "sqrt";
    else if (cp == 0x2207) out += "grad ";
    else out += '?';
  }
  return out;
}

std::string figure_file(const Figure& f) { return "images/" + f.id + ".png"; }

// Figure ids become file names: keep them to [A-Za-z0-9_.-], not starting with '.'.
void check_figure_ids(const StudyResult& result) {
  std::set<std::string> seen;
  for (const auto& s : result.sections)
    for (const auto& f : s.figures) {
      bool ok = !f.id.empty() && f.id.front() != '.';
      for (char c : f.id)
        ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.');
      if (!ok) throw Error("", "figure", "id '" + f.id + "' is not a safe file name");
      if (!seen.insert(f.id).second) throw Error("", "figure", "id '" + f.id + "' is used twice");
    }
}

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// Six significant digits; integers below 10¹² in full; "n/a" for NaN/Inf.
std::string fmt(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  if (v == std::floor(v) && std::fabs(v) < 1e12)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string fmt_seconds(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#1d2330;background:#f6f7f9;line-height:1.45}
header{background:#1d2330;color:#fff;padding:1.2em 2em}
header h1{margin:0 0 .3em;font-size:1.6em}
header p{margin:0;color:#c9d1e0}
main,nav{max-width:1200px;margin:0 auto;padding:0 2em}
nav{margin-top:1.2em}
nav ol{columns:2;padding-left:1.4em}
nav .secs{color:#6b7385;font-size:.85em}
section{background:#fff;border:1px solid #dde1e8;border-radius:6px;padding:1em 1.5em;margin:1.2em 0}
section h2{margin-top:.2em;font-size:1.3em}
section h3{font-size:1.05em;margin:1.2em 0 .4em}
a{color:#2457b5}
table{border-collapse:collapse;font-size:.88em;margin:.4em 0 1em}
th,td{border:1px solid #dde1e8;padding:.25em .6em;text-align:right;vertical-align:top}
th{background:#eef1f5}
td.l,th.l{text-align:left}
code{font-size:.85em;color:#5a6273}
.scroll{overflow-x:auto}
.figures{display:grid;grid-template-columns:repeat(auto-fill,minmax(300px,1fr));gap:1em}
figure{margin:0;border:1px solid #dde1e8;border-radius:4px;padding:.5em;background:#fafbfc}
figure img{width:100%;height:auto;image-rendering:pixelated;display:block}
figcaption{font-size:.85em;margin-top:.4em}
figcaption .counts{color:#6b7385;display:block;font-size:.9em}
ul.conclusions li{margin:.4em 0}
footer{max-width:1200px;margin:1em auto 2em;padding:0 2em;color:#6b7385;font-size:.85em}
)";

void values_table(std::ostringstream& o, const Section& s) {
  if (s.values.empty()) return;
  o << "<h3>Values</h3>\n<table class=\"values\"><thead><tr><th class=\"l\">Quantity</th>"
       "<th>Value</th><th class=\"l\">Key in summary.json</th></tr></thead><tbody>\n";
  for (const auto& v : s.values)
    o << "<tr><td class=\"l\">" << escape(v.label) << "</td><td>" << fmt(v.value)
      << "</td><td class=\"l\"><code>" << escape(v.key) << "</code></td></tr>\n";
  o << "</tbody></table>\n";
}

void summary_cells(std::ostringstream& o, const Summary& m) {
  o << "<td>" << fmt(m.min) << "</td><td>" << fmt(m.max) << "</td><td>" << fmt(m.mean)
    << "</td><td>" << fmt(m.median) << "</td><td>" << fmt(m.p99) << "</td><td>"
    << m.count << "</td><td>" << m.excluded << "</td>";
}

void metrics_tables(std::ostringstream& o, const Section& s) {
  if (s.metrics.empty()) return;
  static const char* kHead =
      "<th>min</th><th>max</th><th>mean</th><th>median</th><th>p99</th><th>count</th>"
      "<th>excluded</th>";
  o << "<h3>Gradient metrics</h3>\n<div class=\"scroll\"><table class=\"metrics\"><thead><tr>"
       "<th class=\"l\">Method</th><th class=\"l\">Kind</th><th>Samples</th>"
       "<th class=\"l\">Metric</th>"
    << kHead << "</tr></thead><tbody>\n";
  for (const auto& m : s.metrics) {
    const std::pair<const char*, const Summary*> rows[] = {
        {"DM", &m.dm}, {"RM", &m.rm}, {"LDV", &m.ldv}, {"DP", &m.dp}};
    bool first = true;
    for (const auto& [name, sum] : rows) {
      o << "<tr>";
      if (first)
        o << "<td class=\"l\" rowspan=\"4\">" << escape(m.method) << "</td><td class=\"l\" rowspan=\"4\">"
          << escape(m.data_kind) << "</td><td rowspan=\"4\">" << m.samples << "</td>";
      first = false;
      o << "<td class=\"l\">" << name << "</td>";
      summary_cells(o, *sum);
      o << "</tr>\n";
    }
  }
  o << "</tbody></table></div>\n";
  bool any_d2 = false;
  for (const auto& m : s.metrics) any_d2 = any_d2 || !m.d2_error.empty();
  if (!any_d2) return;
  o << "<h3>Second-derivative error |f''<sub>r</sub> &minus; f''<sub>a</sub>|</h3>\n"
       "<div class=\"scroll\"><table class=\"d2\"><thead><tr><th class=\"l\">Gradient method</th>"
       "<th class=\"l\">Kind</th><th class=\"l\">f'' method</th>"
    << kHead << "</tr></thead><tbody>\n";
  for (const auto& m : s.metrics)
    for (const auto& [name, sum] : m.d2_error) {
      o << "<tr><td class=\"l\">" << escape(m.method) << "</td><td class=\"l\">" << escape(m.data_kind)
        << "</td><td class=\"l\">" << escape(name) << "</td>";
      summary_cells(o, sum);
      o << "</tr>\n";
    }
  o << "</tbody></table></div>\n";
}

void figures_grid(std::ostringstream& o, const Section& s) {
  if (s.figures.empty()) return;
  o << "<h3>Histograms</h3>\n<div class=\"figures\">\n";
  for (const auto& f : s.figures) {
    const auto& h = f.histogram;
    o << "<figure id=\"" << escape(f.id) << "\"><a href=\"" << escape(figure_file(f)) << "\"><img src=\""
      << escape(figure_file(f)) << "\" alt=\"" << escape(f.title) << "\"></a><figcaption><strong>"
      << escape(f.title) << "</strong>";
    if (!f.caption.empty()) o << "<br>" << escape(f.caption);
    o << "<span class=\"counts\">" << h.samples << " samples";
    if (h.out_of_range) o << ", " << h.out_of_range << " out of range";
    if (h.nonfinite) o << ", " << h.nonfinite << " not finite";
    if (h.excluded) o << ", " << h.excluded << " excluded";
    o << "</span></figcaption></figure>\n";
  }
  o << "</div>\n";
}

void conclusions_list(std::ostringstream& o, const std::vector<std::string>& conclusions) {
  if (conclusions.empty()) return;
  o << "<ul class=\"conclusions\">\n";
  for (const auto& c : conclusions) o << "<li>" << escape(c) << "</li>\n";
  o << "</ul>\n";
}

std::string index_html(const StudyResult& r) {
  std::ostringstream o;
  const bool has_conclusions_section = [&] {
    for (const auto& s : r.sections)
      if (s.id == "conclusions") return true;
    return false;
  }();
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>volsig study: "
    << escape(r.subject) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << "<header><h1>volsig study: " << escape(r.subject) << "</h1>\n<p>Seed " << r.options.seed
    << " &middot; " << (r.options.quick ? "quick run (smaller sizes)" : "full run") << " &middot; "
    << r.options.bins << " bins per axis &middot; " << r.sections.size() << " section"
    << (r.sections.size() == 1 ? "" : "s") << " &middot; total " << fmt_seconds(r.seconds)
    << "</p>\n<p>";
  const auto& opt = r.options;
  if (!opt.data_file.empty()) o << "Sections 5&ndash;9 on " << escape(opt.data_file) << ". ";
  if (opt.real_data.empty() && opt.real_mesh.empty())
    o << "No real dataset was given: sections 8&ndash;9 use the sphere only.";
  else
    o << "Real dataset: " << (opt.real_data.empty() ? std::string("none") : escape(opt.real_data))
      << " (sections 8&ndash;9); real mesh: "
      << (opt.real_mesh.empty() ? std::string("none") : escape(opt.real_mesh)) << " (section 9).";
  if (!opt.reference_case.empty())
    o << " Solver gradients: " << escape(opt.reference_case) << " (section 11).";
  o << "</p></header>\n";
  o << "<nav><h2>Contents</h2><ol>\n";
  for (const auto& s : r.sections)
    o << "<li value=\"" << s.number << "\"><a href=\"#s" << s.number << "\">" << escape(s.title)
      << "</a> <span class=\"secs\">" << fmt_seconds(s.seconds) << "</span></li>\n";
  if (!has_conclusions_section && !r.conclusions.empty())
    o << "<li class=\"extra\"><a href=\"#conclusions\">Conclusions</a></li>\n";
  o << "</ol></nav>\n<main>\n";
  for (const auto& s : r.sections) {
    o << "<section id=\"s" << s.number << "\" class=\"" << escape(s.id) << "\">\n<h2>" << s.number
      << ". " << escape(s.title) << "</h2>\n";
    // The conclusions section's text may just repeat its conclusions: then the list alone.
    const bool is_conclusions = s.id == "conclusions" && !r.conclusions.empty();
    const bool text_repeats_list =
        is_conclusions && std::all_of(r.conclusions.begin(), r.conclusions.end(), [&](const std::string& c) {
          return s.text.find(c) != std::string::npos;
        });
    if (!s.text.empty() && !text_repeats_list) o << "<p>" << escape(s.text) << "</p>\n";
    if (is_conclusions) conclusions_list(o, r.conclusions);
    values_table(o, s);
    metrics_tables(o, s);
    figures_grid(o, s);
    o << "</section>\n";
  }
  if (!has_conclusions_section && !r.conclusions.empty()) {
    o << "<section id=\"conclusions\">\n<h2>Conclusions</h2>\n";
    conclusions_list(o, r.conclusions);
    o << "</section>\n";
  }
  o << "</main>\n<footer>Every number on this page is in <a href=\"summary.json\">summary.json</a>"
       " (schema: docs/STUDY.md). Histograms show log(1 + count); black bins are empty.</footer>\n"
       "</body>\n</html>\n";
  return o.str();
}

}  // namespace

std::string summary_json(const StudyResult& r) {
  json doc;
  doc["subject"] = r.subject;
  doc["seed"] = r.options.seed;
  doc["quick"] = r.options.quick;
  doc["bins"] = r.options.bins;
  doc["data_file"] = r.options.data_file;  // "" = the sphere
  doc["real_data"] = r.options.real_data;  // "" = none given
  doc["real_mesh"] = r.options.real_mesh;
  doc["reference_case"] = r.options.reference_case;
  doc["seconds"] = number(r.seconds);
  doc["sections"] = json::array();
  for (const auto& s : r.sections) {
    json js{{"number", s.number}, {"id", s.id}, {"title", s.title}, {"text", s.text},
            {"seconds", number(s.seconds)}};
    js["values"] = json::object();
    for (const auto& v : s.values) js["values"][v.key] = number(v.value);
    js["figures"] = json::array();
    for (const auto& f : s.figures) {
      const auto& h = f.histogram;
      json jf{{"id", f.id},
              {"title", f.title},
              {"caption", f.caption},
              {"file", figure_file(f)},
              {"samples", h.samples},
              {"out_of_range", h.out_of_range},
              {"nonfinite", h.nonfinite},
              {"excluded", h.excluded}};
      jf["axes"] = json::array();
      jf["bins"] = json::array();
      jf["ranges"] = json::array();
      for (const auto& a : h.axes) {
        jf["axes"].push_back(quantity_name(a.quantity));
        jf["bins"].push_back(a.bins);
        jf["ranges"].push_back({number(a.min), number(a.max)});
      }
      js["figures"].push_back(std::move(jf));
    }
    js["metrics"] = json::array();
    for (const auto& m : s.metrics) {
      json jm{{"method", m.method},
              {"data_kind", m.data_kind},
              {"samples", m.samples},
              {"dm", summary_to_json(m.dm)},
              {"rm", summary_to_json(m.rm)},
              {"ldv", summary_to_json(m.ldv)},
              {"dp", summary_to_json(m.dp)}};
      jm["d2_error"] = json::object();
      for (const auto& [name, sum] : m.d2_error) jm["d2_error"][name] = summary_to_json(sum);
      js["metrics"].push_back(std::move(jm));
    }
    doc["sections"].push_back(std::move(js));
  }
  doc["conclusions"] = r.conclusions;
  return doc.dump(2) + "\n";
}

void write_report(const StudyResult& result, const fs::path& dir) {
  check_figure_ids(result);
  std::error_code ec;
  fs::create_directories(dir / "images", ec);
  if (ec) throw Error(dir.string(), "", "cannot create the report folder: " + ec.message());
  for (const auto& s : result.sections)
    for (const auto& f : s.figures)
      picture::write_png(picture::render_histogram(f.histogram, {.title = ascii_title(f.title)}),
                         dir / figure_file(f));
  write_file_atomically(dir / "summary.json", summary_json(result));
  write_file_atomically(dir / "index.html", index_html(result));  // last: the report is whole
}

}  // namespace volsig::study
