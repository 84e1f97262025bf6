// SPDX-License-Identifier: MIT
#pragma once
// Internal to src/simplify: a tet mesh under half-edge collapses (vertex a moves onto its
// neighbour b; the tets holding both vanish, the others of a's star take b instead), the
// test of one collapse (valid? at what cost?) and its application. docs/SIMPLIFY.md
// gives the rules and the cost.
#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "volsig/simplify.hpp"

namespace volsig::simplify::detail {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
inline constexpr double kInvalid = std::numeric_limits<double>::infinity();

struct Candidate {
  std::uint32_t to = kNone;
  double cost = kInvalid;
};

// Per-thread buffers of an evaluation (no allocation per candidate once warm).
struct Scratch {
  std::vector<std::uint32_t> ring_a, link, common, ring_v, bring_a, bring_b;
  std::vector<std::array<std::uint32_t, 4>> moved;  // a's tets with a replaced by b
  std::vector<std::array<std::uint32_t, 3>> faces_a, faces_b, fan;
  std::vector<const std::vector<std::uint32_t>*> rings;  // the 1-rings of ring_a's vertices
  double worst_before = 1;                        // the mean ratio of a's worst tet
  std::vector<std::uint32_t> mark;                // per point: the stamp of the last ring()
  std::uint32_t stamp = 0;
};

class CollapseMesh {
 public:
  CollapseMesh(const TetMesh& mesh, std::span<const float> values, const FeatureZone& zone,
               const SimplifyOptions& options);

  // The cheapest valid collapse of a onto one of its neighbours, or none (to == kNone).
  Candidate best(std::uint32_t a, Scratch& s) const;
  // The cost of a → b, or kInvalid where it would break a rule.
  double evaluate(std::uint32_t a, std::uint32_t b, Scratch& s) const;
  // Collapses a onto b (evaluate said valid) and refits the gradients it changed; `touched`
  // receives the vertices whose candidates may have changed.
  void apply(std::uint32_t a, std::uint32_t b, std::vector<std::uint32_t>& touched);

  std::size_t points() const { return p_.size(); }
  std::size_t alive_tets() const { return alive_tets_; }
  bool alive(std::uint32_t v) const { return !star_[v].empty(); }
  // The mesh that is left, renumbered; fills kept/removed of r.
  void extract(SimplifyResult& r) const;
  double min_quality() const;
  const std::vector<std::uint8_t>& in_zone() const { return in_zone_; }

 private:
  // evaluate() once prepare(a, s) has filled s.
  double evaluate_prepared(std::uint32_t a, std::uint32_t b, Scratch& s) const;
  void prepare(std::uint32_t a, Scratch& s) const;
  void ring(std::uint32_t v, std::vector<std::uint32_t>& out, Scratch& s) const;
  void boundary_faces(std::uint32_t v, std::vector<std::array<std::uint32_t, 3>>& out) const;
  std::uint32_t bin_of(std::uint32_t v, double gradmag) const;
  double fit_magnitude(std::uint32_t v, const std::vector<std::uint32_t>& ring) const;
  double tet_quality(const std::array<std::uint32_t, 4>& t) const;
  double signed_volume(const std::array<std::uint32_t, 4>& t) const;

  std::vector<Vec3> p_;
  std::vector<float> f_;
  std::vector<std::array<std::uint32_t, 4>> tets_;
  std::vector<std::int8_t> orient_;  // the original tet's orientation (+1, −1; 0 if flat)
  std::vector<std::uint8_t> tet_alive_;
  std::vector<std::vector<std::uint32_t>> star_;   // alive tets per vertex
  std::vector<std::vector<std::uint32_t>> rings_;  // each vertex's 1-ring (sorted), kept up to date
  std::vector<std::vector<std::uint32_t>> inside_;  // removed vertices each tet holds
  struct FaceHash {
    std::size_t operator()(const std::array<std::uint32_t, 3>& f) const {
      return (std::size_t{f[0]} * 0x9E3779B97F4A7C15ull) ^ (std::size_t{f[1]} * 0xC2B2AE3D27D4EB4Full) ^ f[2];
    }
  };
  // Removed boundary vertices by the surface face (sorted) they stay within the tolerance of.
  std::unordered_map<std::array<std::uint32_t, 3>, std::vector<std::uint32_t>, FaceHash> on_surface_;
  std::vector<std::uint8_t> boundary_;             // on the boundary surface (from the start)
  std::vector<float> g0_, gcur_;                   // |∇f|: original, current
  std::vector<std::uint8_t> in_zone_;              // (f, g0) in the feature zone
  Scratch scratch_;  // apply()'s
  const FeatureZone& zone_;
  SimplifyOptions o_;
  std::vector<std::uint32_t> bin_;                 // each vertex's coarse bin now
  std::vector<std::int64_t> counts_;               // coarse histogram now
  std::vector<double> share0_;                     // coarse histogram at the start, normalised
  std::int64_t samples_ = 0;                       // vertices in a tet now
  double value_min_ = 0, value_range_ = 1, gradient_range_ = 1, tolerance_ = 0;
  std::size_t alive_tets_ = 0;
};

}  // namespace volsig::simplify::detail
