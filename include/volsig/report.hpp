// SPDX-License-Identifier: MIT
#pragma once
// The study report: `DIR/index.html` (self-contained: opens from disk, images beside it
// in DIR/images/), `DIR/summary.json` (every number of the report), and the PNGs.
#include <filesystem>

#include "volsig/study.hpp"

namespace volsig::study {

// Writes the report folder (created if missing). Files are written atomically.
void write_report(const StudyResult& result, const std::filesystem::path& dir);

// summary.json as text (the same document write_report writes).
std::string summary_json(const StudyResult& result);

}  // namespace volsig::study
