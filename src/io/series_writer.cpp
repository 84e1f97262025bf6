// SPDX-License-Identifier: MIT
// Writing time series: one file per step through io::write, plus a ParaView .pvd index.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::io {

namespace {

// Formats a pattern with exactly one integer conversion (%d, %0Nd, %Nd).
std::string format_step(const std::string& pattern, std::size_t index) {
  const std::size_t pos = pattern.find('%');
  if (pos == std::string::npos || pattern.find('%', pos + 1) != std::string::npos)
    throw Error(pattern, "", "expected one integer conversion such as %03d in the name");
  std::size_t end = pos + 1;
  while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
  if (end >= pattern.size() || pattern[end] != 'd')
    throw Error(pattern, "", "expected one integer conversion such as %03d in the name");
  const std::string spec = pattern.substr(pos + 1, end - pos - 1);
  const int width = spec.empty() ? 0 : std::stoi(spec);
  if (width > 12) throw Error(pattern, "", "field width too large");
  std::ostringstream num;
  if (!spec.empty() && spec[0] == '0') num << std::setfill('0');
  num << std::setw(width) << index;
  return pattern.substr(0, pos) + num.str() + pattern.substr(end + 1);
}

void write_pvd(const Dataset& data, const std::filesystem::path& pvd,
               const std::vector<std::string>& files) {
  AtomicFile out(pvd);
  {
    std::ofstream f(out.temporary());
    f << std::setprecision(17);
    f << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    for (std::size_t s = 0; s < files.size(); ++s)
      f << "    <DataSet timestep=\"" << data.steps[s].time << "\" part=\"0\" file=\""
        << files[s] << "\"/>\n";
    f << "  </Collection>\n</VTKFile>\n";
    if (!f) throw Error(pvd.string(), "", "cannot write");
  }
  out.commit();
}

}  // namespace

void write_series(const Dataset& data, const std::string& target, const WriteOptions& options) {
  const std::filesystem::path path(target);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  WriteOptions step_options = options;
  if (ext == ".pvd") {
    const std::string step_ext = data.structured() ? ".vti" : ".vtu";
    const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::vector<std::string> names;
    for (std::size_t s = 0; s < data.steps.size(); ++s) {
      names.push_back(format_step(path.stem().string() + "_%03d" + step_ext, s));
      step_options.step = s;
      write(data, dir / names.back(), step_options);
    }
    write_pvd(data, path, names);
    return;
  }
  for (std::size_t s = 0; s < data.steps.size(); ++s) {
    step_options.step = s;
    write(data, format_step(target, s), step_options);
  }
}

}  // namespace volsig::io
