// SPDX-License-Identifier: MIT
#pragma once
// Internal: a check of the binary data headers in a VTK XML file (.vti, .vtu, .vts)
// before VTK reads it. vtkXMLDataParser allocates from those headers unchecked: a
// compressed array's block count (ReadCompressionHeader) and each block's compressed and
// uncompressed size (ReadBlock), so a few damaged bytes ask for gigabytes
// (docs/FORMATS.md, "VTK XML data headers"). Each DataArray in the appended section, and
// each inline binary one, must describe data that is in the file, in sizes its
// compressor can produce from it. No VTK headers: it is plain parsing.
#include <cstdint>
#include <filesystem>
#include <string>

namespace volsig::io::detail {

// Throws Error(file, "DataArray", ...) naming the array at the first header VTK would
// trust to allocate more than the file can hold; `max_bytes` bounds any one array's
// uncompressed size.
void check_xml_data_headers(const std::filesystem::path& path, const std::string& file,
                            std::uint64_t max_bytes);

}  // namespace volsig::io::detail
