// SPDX-License-Identifier: MIT
#pragma once
// Internal: a walk of a netCDF classic header (CDF-1, CDF-2 "64-bit offset", CDF-5
// "64-bit data") before the Exodus library opens the file. netCDF trusts the counts of
// its header: a file of 1.6 kB whose damaged dimension claimed 570,425,344 made it
// allocate and clear 1.3 GB in nc_open (docs/FORMATS.md, "Exodus II headers"). The walk bounds every
// count by the bytes left in the file, every dimension by the file's size and every
// variable's data by where the file ends, and throws Error(file, "dimension 'n'" /
// "attribute 'a'" / "variable 'v'" / "header", ...) at the first that does not fit.
// Plain parsing: no netCDF or VTK headers.
#include <cstdint>
#include <string>

namespace volsig::io::detail {

struct NetcdfHeaderSummary {
  int version = 0;  // 1, 2 or 5
  std::uint64_t dimensions = 0, attributes = 0, variables = 0;
  std::uint64_t header_bytes = 0;
};

// `file` starts with "CDF" and a version byte (check the magic first); throws Error on a
// header that does not fit the file or uses what netCDF cannot have (an unknown type, a
// dimension index past the list, a second record dimension, a name over 256 bytes).
NetcdfHeaderSummary check_netcdf_classic_header(const std::string& file);

}  // namespace volsig::io::detail
