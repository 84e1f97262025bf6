// SPDX-License-Identifier: MIT
// The TF editor's operations (what the designer and `volsig tf` do to a document): the
// input is lines, each one operation on an Editor that starts from a document with a 1D
// curve and a 2D widget TF: a JSON Patch (applied, or merged into the previous edit when
// the line starts with "merge "), "undo", "redo", or "reload" (save() then load(): the
// history must survive its own file). Every line must succeed or throw volsig::Error,
// and a failed edit must leave the document as it was.
#include <cstdint>
#include <string>
#include <string_view>

#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace {

const volsig::tf::Document& start() {
  static const volsig::tf::Document doc = [] {
    using volsig::tf::SpaceAxis;
    volsig::tf::Document d = volsig::tf::new_document({"value", {SpaceAxis{volsig::Quantity::value, 0, 1, 64}}});
    const volsig::tf::Document two = volsig::tf::new_document(
        {"vg", {SpaceAxis{volsig::Quantity::value, 0, 1, 64}, SpaceAxis{volsig::Quantity::gradmag, 0, 2, 32}}});
    volsig::tf::merge(d, two);
    return d;
  }();
  return doc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  volsig::tf::Editor editor(start());
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  for (int ops = 0; !rest.empty() && ops < 64; ++ops) {
    const auto nl = rest.find('\n');
    const std::string line(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    const volsig::tf::Document before = editor.document();
    try {
      if (line == "undo") {
        editor.undo();
      } else if (line == "redo") {
        editor.redo();
      } else if (line == "reload") {
        editor = volsig::tf::Editor::load(editor.save());
      } else if (line.rfind("merge ", 0) == 0) {
        editor.apply(line.substr(6), "drag", true);
      } else {
        editor.apply(line, "edit");
      }
    } catch (const volsig::Error&) {
      if (!(editor.document() == before)) __builtin_trap();  // a failed edit changed the document
    }
  }
  return 0;
}
