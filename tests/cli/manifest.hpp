// SPDX-License-Identifier: MIT
#pragma once
// The datasets of ../shared/data with the counts and ranges MANIFEST.md states (measured
// there by verify_datasets.py, an independent stdlib-only parser).
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace volsig::test {

struct Expected {
  const char* name;
  std::vector<std::string> files;  // relative to shared/data
  std::vector<std::string> extra;  // extra CLI arguments (paths relative to shared/data after --q)
  const char* kind;
  std::vector<std::int64_t> dims;  // empty for meshes
  std::size_t points;
  std::size_t cells;
  double min, max;
  double mean = NAN;         // where MANIFEST.md states one
  double mean_tol = 0;       // half a unit of the last printed digit
  std::size_t steps = 1;
  std::vector<double> spacing = {};
  const char* array = nullptr;
};

inline std::vector<std::string> numbered(const std::string& fmt, std::vector<int> ids) {
  std::vector<std::string> out;
  for (int i : ids) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt.c_str(), i, i);
    out.push_back(buf);
  }
  return out;
}

inline std::vector<Expected> manifest() {
  std::vector<int> fingers;
  for (int i = 1; i <= 20; ++i) fingers.push_back(i);
  return {
      {"ironprot", {"ironprot/ironProt.vtk"}, {}, "structured", {68, 68, 68}, 314432, 67 * 67 * 67, 0, 255},
      {"neghip", {"neghip/neghip.slc"}, {}, "structured", {66, 66, 66}, 287496, 65 * 65 * 65, 0, 255},
      {"hydrogen", {"hydrogen/hydrogen.vti"}, {}, "structured", {64, 64, 64}, 262144, 63 * 63 * 63, 0, 1,
       NAN, 0, 1, {1, 1, 1}, "probability_density"},
      {"headsq", {"headsq/quarter.nhdr"}, {}, "structured", {64, 64, 93}, 64 * 64 * 93, 63 * 63 * 92, 0, 3926,
       507.7, 0.05, 1, {3.2, 3.2, 1.5}},
      {"headmr", {"headmr/HeadMRVolume.mhd"}, {}, "structured", {48, 62, 42}, 48 * 62 * 42, 47 * 61 * 41, 0,
       255, 24.5, 0.05, 1, {4, 4, 4}},
      {"carotid", {"carotid/carotid.vtk"}, {}, "structured", {76, 49, 45}, 167580, 75 * 48 * 44, 0, 580},
      {"embryo", {"embryo/embryo.slc"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256, 255 * 255 * 255,
       0, 197},
      {"aneurism", {"aneurism/aneurism.vti"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256,
       255 * 255 * 255, 0, 255, NAN, 0, 1, {1, 1, 1}, "ImageFile"},
      {"bonsai", {"bonsai/bonsai.vti"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256, 255 * 255 * 255,
       0, 255},
      {"engine", {"engine/engine.vti"}, {}, "structured", {256, 256, 128}, 256 * 256 * 128, 255 * 255 * 127,
       0, 255},
      {"tooth", {"tooth/tooth.nrrd"}, {}, "structured", {103, 94, 161}, 103 * 94 * 161, 102 * 93 * 160, 0,
       255, 103.2, 0.05},
      {"lidc2", {"lidc2/LIDC2.mha"}, {}, "structured", {256, 256, 133}, 256 * 256 * 133, 255 * 255 * 132, 0,
       255, 7.05, 0.005, 1, {1.40625, 1.40625, 2.5}},
      {"aneurysm_mra", {"aneurysm_mra/aneurysm_mra.vti"}, {}, "structured", {64, 64, 64}, 262144,
       63 * 63 * 63, 0, 181, 30.3, 0.05, 1, {12.1746, 10.6349, 3.80952}, "mra"},
      {"bluntfin", {"bluntfin/bluntfinxyz.bin"}, {"--q", "bluntfin/bluntfinq.bin"}, "unstructured", {}, 40960,
       187395, 0.1926, 4.9775},
      {"comb", {"comb/combxyz.bin"}, {"--q", "comb/combq.bin"}, "unstructured", {}, 47025, 215040, 0.197813,
       0.710419},
      {"loxpost", {"loxpost/postxyz.bin"}, {"--q", "loxpost/postq.bin"}, "unstructured", {}, 109744, 513375,
       1, 1},
      {"loxpost energy", {"loxpost/postxyz.bin"}, {"--q", "loxpost/postq.bin", "--array", "Energy"},
       "unstructured", {}, 109744, 513375, -0.541506, 4.39584},
      {"loxpost_tets", {"loxpost_tets/post.vtk"}, {}, "unstructured", {}, 2288, 8750, 0.355368, 1.64124,
       NAN, 0, 1, {}, "Pressure"},
      {"cylinder_tets", {"cylinder_tets/CylinderLinear.vtk"}, {}, "unstructured", {}, 465, 1522, 0, 1.0044,
       NAN, 0, 1, {}, "vel_norm"},
      {"tetramesh_small", {"tetramesh_small/tetraMesh.vtk"}, {}, "unstructured", {}, 55, 160, 0, 4},
      {"utah_torso", {"utah_torso/utah_torso.vtu"}, {}, "unstructured", {}, 8278, 51419, -5058.86, 1780.35,
       NAN, 0, 1, {}, "voltage"},
      {"isabel", numbered("isabel/data/isabel_%02d.vti", {2, 3, 4, 5, 30, 31, 32, 33, 45, 46, 47, 48}), {},
       "structured", {125, 125, 25}, 390625, 124 * 124 * 24, 0, 78.6594, NAN, 0, 12,
       {4.0080321286, 4.0080321286, 4.0408163266}, "velocityMag"},
      {"viscous_fingers", numbered("viscous_fingers/run01/%03d_density_%03d_064_2.0.vti", fingers), {},
       "structured", {64, 64, 64}, 262144, 63 * 63 * 63, 0, 100.289, NAN, 0, 20},
  };
}

inline void PrintTo(const Expected& e, std::ostream* os) { *os << e.name; }

// The arguments of `volsig` that read dataset e (paths under `data`).
template <typename Path>
std::vector<std::string> input_args(const Expected& e, const Path& data) {
  std::vector<std::string> args;
  for (const auto& f : e.files) args.push_back((data / f).string());
  for (std::size_t i = 0; i < e.extra.size(); ++i) {
    args.push_back(e.extra[i]);
    if (e.extra[i] == "--q") args.push_back((data / e.extra[++i]).string());
  }
  return args;
}

}  // namespace volsig::test
