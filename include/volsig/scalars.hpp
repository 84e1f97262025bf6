// SPDX-License-Identifier: MIT
#pragma once
// Scalar arrays: volsig computes in float (METHODS.md §1); the type and range the data
// had on disk are kept as metadata, and NaN/Inf samples are counted, not rejected.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/float_buffer.hpp"

namespace volsig {

// Scalar types a file may store. All are converted to float on load.
enum class ScalarType : std::uint8_t { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };

std::string_view scalar_type_name(ScalarType t);  // "uint8", "int16", "float32", ...
std::size_t scalar_type_size(ScalarType t);
// Accepts volsig's names and the usual aliases (uchar, short, float, double, uint16_t...).
std::optional<ScalarType> parse_scalar_type(std::string_view name);

// Where the scalars live in the file they came from. Cell data is averaged to points.
enum class Association : std::uint8_t { point, cell_averaged };

// Finite range and counts of a float array. min/max are NaN when no value is finite.
struct ScalarStats {
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double mean = std::numeric_limits<double>::quiet_NaN();
  std::size_t finite = 0;
  std::size_t nonfinite = 0;  // NaN or ±Inf: excluded from min/max/mean
};

// One pass, multi-threaded, deterministic (fixed-size blocks reduced in order).
ScalarStats compute_stats(std::span<const float> values);

// A scalar field over the samples of a geometry (grid nodes or mesh points).
struct ScalarField {
  std::string name;                      // array name in the file, or a generated name
  FloatBuffer values;                    // one per sample; owned, or borrowed (NumPy)
  ScalarType original_type = ScalarType::f32;
  Association association = Association::point;
  ScalarStats original;                  // range in the file's own values, before conversion
  ScalarStats stats;                     // of `values` (what every later stage sees)
  double time = 0.0;                     // time value of this step (0 for static data)
};

// Sets field.stats (and field.original when the caller did not convert: same values).
void update_stats(ScalarField& field);

}  // namespace volsig
