// SPDX-License-Identifier: MIT
// TF documents (the .tf.json the CLI and the designer save) and ParaView colour-map
// presets: parsing either must give a Document or a volsig::Error.
#include <cstdint>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool preset : {false, true}) {
    try {
      const volsig::tf::Document doc =
          preset ? volsig::tf::import_paraview_preset(text) : volsig::tf::parse_document(text);
      (void)doc;
    } catch (const volsig::Error&) {
    }
  }
  return 0;
}
