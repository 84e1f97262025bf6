// SPDX-License-Identifier: MIT
#pragma once
// Internal helpers shared by every reader: size checks before allocating, and conversion
// of native scalar arrays to volsig's float fields with both ranges recorded.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "volsig/scalars.hpp"

namespace volsig::io::detail {

// Makes a nearly orthonormal direction matrix (row-major, columns = axes) exactly so, by
// Gram–Schmidt in axis order, keeping its handedness. Headers store their directions to
// a few decimals (DICOM's ImageOrientationPatient, a NIfTI sform in float), and the grid
// derivatives need them orthonormal to 1e-6; the change is below the stored precision.
void orthonormalise(std::array<double, 9>& direction);

// A number for an error message: %.9g, enough to tell float values apart.
std::string format_number(double v);

// Throws Error(file, field, "...") unless 0 < count ≤ max_samples.
void check_sample_count(std::uint64_t count, std::uint64_t max_samples, const std::string& file,
                        const std::string& field);
// dims product with overflow check; throws when any dim < 1 or the product is absurd.
std::uint64_t checked_product(std::int64_t a, std::int64_t b, std::int64_t c,
                              std::uint64_t max_samples, const std::string& file,
                              const std::string& field);

// Converts `count` native values of `type` starting at `data` (host byte order unless
// swap_bytes) into field.values, filling original_type, original and stats.
// `field.values` must already have `count` elements or be empty (it is resized).
void convert_to_field(const void* data, ScalarType type, std::size_t count, bool swap_bytes,
                      ScalarField& field);
// Same, writing into field.values[offset, offset+count) (streaming readers); call
// finish_field() after the last chunk to compute the ranges.
void convert_chunk(const void* data, ScalarType type, std::size_t count, bool swap_bytes,
                   float* out, ScalarStats& original_accumulator);
void finish_field(ScalarField& field, const ScalarStats& original);
// For values that are the file's own floats (no conversion): both ranges from one pass.
void finish_float_field(ScalarField& field);

}  // namespace volsig::io::detail
