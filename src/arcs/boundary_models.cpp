// SPDX-License-Identifier: MIT
// The three boundary models' curves in value × |∇f| and their least-squares fit to a
// ridge (docs/ARCS.md, "Boundary models").
#include <Eigen/Core>
#include <boost/math/special_functions/erf.hpp>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "volsig/arcs.hpp"

namespace volsig::arcs {

std::string_view model_name(BoundaryModel m) {
  switch (m) {
    case BoundaryModel::blurred_step: return "blurred_step";
    case BoundaryModel::ramp: return "ramp";
    case BoundaryModel::one_sided: return "one_sided";
  }
  return "blurred_step";
}

namespace {

double normal_cdf(double t) { return 0.5 * std::erfc(-t / std::numbers::sqrt2); }

bool blurred(const BoundaryCurve& c) {
  return c.model != BoundaryModel::blurred_step && c.blur > 1e-6 * c.width();
}

// A blurred ramp or one-sided edge across its boundary, x the distance along the normal
// (world units), as a derivative estimator sees it: the values are the samples' own,
// F(x) = (f − v₁)/(v₂ − v₁) of the unblurred profile, while |∇f| is estimated over a
// neighbourhood, g(x) = the profile's g convolved with a Gaussian of standard deviation
// s = blur. Ramp of width w: F = clamp(x/w + ½, 0, 1), g = (Δv/w)(Φ((x + w/2)/s) −
// Φ((x − w/2)/s)). One-sided edge of decay length λ, sharp at x = 0: F = 1 − e^{−x/λ}
// (0 before), g = (Δv/λ) e^{−x/λ + s²/(2λ²)} Φ(x/s − s/λ) (the exponentially modified
// Gaussian). Where F is 0 or 1 but g is not, the curve stands vertical at v₁ or v₂: the
// sides of a ramp's flat top and a one-sided edge's sharp side in a histogram.
struct Profile {
  std::vector<double> v, g, integral;  // value, |∇f| and ∫g dv from v₁, by rising value
};

Profile profile_of(const BoundaryCurve& c) {
  const double dv = c.v2 - c.v1, w = c.width(), sb = c.blur;
  const bool ramp = c.model == BoundaryModel::ramp;
  // Where to evaluate: evenly in x across a ramp (its value is linear in x there); for a
  // one-sided edge, evenly in the unblurred value (x = −λ ln(1 − F)), whose steps near
  // the sharp side are short in x, plus evenly across the blurred corner.
  std::vector<double> xs;
  if (ramp) {
    for (int i = 0; i < 300; ++i) xs.push_back(-0.5 * w - 6 * sb + (w + 12 * sb) * i / 299.0);
  } else {
    for (int i = 0; i < 100; ++i) xs.push_back(-6 * sb + 12 * sb * i / 99.0);
    for (int i = 1; i < 250; ++i) xs.push_back(-w * std::log1p(-(1 - 1e-6) * i / 249.0));
    std::sort(xs.begin(), xs.end());
  }
  Profile p;
  p.v.reserve(xs.size());
  double previous_g = 0, previous_v = c.v1, total = 0;
  for (const double x : xs) {
    double F, g;
    if (ramp) {
      F = std::clamp(x / w + 0.5, 0.0, 1.0);
      g = c.height * (normal_cdf((x + 0.5 * w) / sb) - normal_cdf((x - 0.5 * w) / sb));
    } else {
      F = x <= 0 ? 0.0 : -std::expm1(-x / w);
      const double cdf = normal_cdf(x / sb - sb / w);
      g = cdf > 0 ? c.height * std::exp(-x / w + 0.5 * sb * sb / (w * w) + std::log(cdf)) : 0.0;
    }
    const double v = c.v1 + dv * std::clamp(F, 0.0, 1.0);
    // ∫g dv by trapezoids in value (dv = g dx).
    total += 0.5 * (g + previous_g) * std::max(0.0, v - previous_v);
    previous_g = g;
    previous_v = v;
    p.v.push_back(v);
    p.g.push_back(g);
    p.integral.push_back(total);
  }
  if (c.sharp_high) {  // mirrored: v ↦ v₁ + v₂ − v, read in rising order
    std::reverse(p.v.begin(), p.v.end());
    std::reverse(p.g.begin(), p.g.end());
    std::reverse(p.integral.begin(), p.integral.end());
    for (double& v : p.v) v = c.v1 + c.v2 - v;
    for (double& q : p.integral) q = total - q;
  }
  return p;
}

// Linear interpolation of ys at value v over the rising values vs.
double interpolate(const std::vector<double>& vs, const std::vector<double>& ys, double v) {
  if (vs.empty()) return 0.0;
  if (v <= vs.front()) return ys.front();
  if (v >= vs.back()) return ys.back();
  const auto it = std::upper_bound(vs.begin(), vs.end(), v);
  const std::size_t i = static_cast<std::size_t>(it - vs.begin());
  const double t = vs[i] > vs[i - 1] ? (v - vs[i - 1]) / (vs[i] - vs[i - 1]) : 0.0;
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

}  // namespace

double BoundaryCurve::gradient_at(double v) const {
  if (!(v > v1 && v < v2)) return 0.0;
  if (blurred(*this)) {
    const Profile p = profile_of(*this);
    return interpolate(p.v, p.g, v);
  }
  const double u = (v - v1) / (v2 - v1);
  switch (model) {
    case BoundaryModel::blurred_step: {
      // x/(σ√2) = erfinv(2u − 1) and g = (v₂ − v₁)/(σ√(2π)) · exp(−x²/(2σ²)).
      const double t = boost::math::erf_inv(std::clamp(2.0 * u - 1.0, -1.0 + 1e-15, 1.0 - 1e-15));
      return height * std::exp(-t * t);
    }
    case BoundaryModel::ramp: return height;
    case BoundaryModel::one_sided: return height * (sharp_high ? u : 1.0 - u);
  }
  return 0.0;
}

double BoundaryCurve::width() const {
  const double dv = v2 - v1;
  switch (model) {
    case BoundaryModel::blurred_step: return dv / (height * std::sqrt(2.0 * std::numbers::pi));
    case BoundaryModel::ramp:
    case BoundaryModel::one_sided: return dv / height;
  }
  return 0.0;
}

double BoundaryCurve::sigma() const {
  // The standard deviation of f' as a distribution over x: a Gaussian's σ, a uniform's
  // w/√12 and an exponential's λ.
  return model == BoundaryModel::ramp ? width() / std::sqrt(12.0) : width();
}

std::vector<std::pair<double, double>> curve_points(const BoundaryCurve& c, int n) {
  std::vector<std::pair<double, double>> out;
  n = std::max(n, 2);
  if (blurred(c)) {
    const Profile p = profile_of(c);
    const std::size_t step = std::max<std::size_t>(1, p.v.size() / static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < p.v.size(); i += step) out.emplace_back(p.v[i], p.g[i]);
    out.emplace_back(p.v.back(), p.g.back());
    return out;
  }
  const double eps = (c.v2 - c.v1) * 1e-6;
  for (int i = 0; i < n; ++i) {
    const double v = c.v1 + eps + (c.v2 - c.v1 - 2 * eps) * i / (n - 1);
    out.emplace_back(v, c.gradient_at(v));
  }
  // A ramp drops to 0 at its ends; the others reach 0 (or nearly) by themselves.
  if (c.model != BoundaryModel::blurred_step) {
    out.insert(out.begin(), {c.v1, 0.0});
    out.emplace_back(c.v2, 0.0);
  }
  return out;
}

namespace {

// ∫ g from v₁ to v (clamped to the curve), in closed form. For the blurred step, with
// v = v₁ + Δ(1 + erf t)/2: dv = Δ e^{−t²}/√π dt, so ∫ g dv = hΔ/√π ∫ e^{−2t²} dt
// = hΔ/(2√2) (erf(√2 t) + 1).
double integral_to(const BoundaryCurve& c, double v) {
  const double dv = c.v2 - c.v1;
  const double u = std::clamp((v - c.v1) / dv, 0.0, 1.0);
  switch (c.model) {
    case BoundaryModel::blurred_step: {
      if (u <= 0) return 0.0;
      if (u >= 1) return c.height * dv / std::numbers::sqrt2;
      const double t = boost::math::erf_inv(std::clamp(2.0 * u - 1.0, -1.0 + 1e-15, 1.0 - 1e-15));
      return c.height * dv / (2 * std::numbers::sqrt2) * (std::erf(std::numbers::sqrt2 * t) + 1.0);
    }
    case BoundaryModel::ramp: return c.height * dv * u;
    case BoundaryModel::one_sided: return c.height * dv * (c.sharp_high ? 0.5 * u * u : u - 0.5 * u * u);
  }
  return 0.0;
}

// The prediction for a column: the curve's mean over the column's width, so that moving
// an end across a column changes it continuously (the fit's derivatives are numerical).
// `profile`: the blurred curve's table, when it is blurred.
double column_mean(const BoundaryCurve& c, const RidgePoint& p, const Profile* profile = nullptr) {
  const double a = p.v - 0.5 * p.column_width, b = p.v + 0.5 * p.column_width;
  if (profile)
    return (interpolate(profile->v, profile->integral, b) - interpolate(profile->v, profile->integral, a)) / (b - a);
  return (integral_to(c, b) - integral_to(c, a)) / (b - a);
}

// Parameters (centre, log half-width, log height[, log blur]): v₁ < v₂ and a positive
// height and blur whatever the optimiser tries.
double max_blur(const BoundaryCurve& c) { return c.model == BoundaryModel::ramp ? c.width() / 8 : c.width(); }

BoundaryCurve curve_of(const Eigen::VectorXd& x, BoundaryModel model, bool sharp_high) {
  BoundaryCurve c;
  c.model = model;
  c.sharp_high = sharp_high;
  const double half = std::exp(std::clamp(x[1], -40.0, 40.0));
  c.v1 = x[0] - half;
  c.v2 = x[0] + half;
  c.height = std::exp(std::clamp(x[2], -300.0, 300.0));
  // The blur stays below an eighth of a ramp's width and a one-sided edge's decay length:
  // more, and a blurred ramp is a blurred step by another name (the models could no longer
  // be told apart); a one-sided edge blurred by its own λ is still clearly skewed.
  if (x.size() > 3) c.blur = max_blur(c) / (1.0 + std::exp(-std::clamp(x[3], -300.0, 300.0)));
  return c;
}

double residual_at(const BoundaryCurve& c, const Profile* profile, const RidgePoint& p) {
  const double pred = column_mean(c, p, profile);
  return p.empty ? std::min(0.0, p.floor - pred) : p.g - pred;
}

struct RidgeResiduals {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  std::span<const RidgePoint> ridge;
  BoundaryModel model;
  bool sharp_high;
  int parameters;

  int inputs() const { return parameters; }
  // MINPACK's lmdif needs at least as many residuals as parameters.
  int values() const { return std::max<int>(parameters, static_cast<int>(ridge.size())); }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    const BoundaryCurve c = curve_of(x, model, sharp_high);
    std::optional<Profile> profile;
    if (blurred(c)) profile = profile_of(c);
    r.setZero(values());
    for (std::size_t i = 0; i < ridge.size(); ++i)
      r[static_cast<Eigen::Index>(i)] =
          std::sqrt(ridge[i].weight) * residual_at(c, profile ? &*profile : nullptr, ridge[i]);
    return 0;
  }
};

// The weighted RMS about the curve, relative to the ridge's own largest |∇f| (not the
// curve's height, which a diverging fit could make arbitrarily large).
double relative_rms(std::span<const RidgePoint> ridge, const BoundaryCurve& c) {
  std::optional<Profile> profile;
  if (blurred(c)) profile = profile_of(c);
  double s = 0, w = 0, top = 0;
  for (const RidgePoint& p : ridge) {
    const double d = residual_at(c, profile ? &*profile : nullptr, p);
    s += p.weight * d * d;
    w += p.weight;
    top = std::max(top, p.g);
  }
  return w > 0 && top > 0 ? std::sqrt(s / w) / top : 0.0;
}

}  // namespace

std::pair<BoundaryCurve, double> fit_boundary(std::span<const RidgePoint> ridge, BoundaryModel model,
                                              const BoundaryCurve& start, bool from_start_only) {
  BoundaryCurve best = start;
  best.model = model;
  if (ridge.size() < 3 || !(start.v2 > start.v1) || !(start.height > 0)) return {best, relative_rms(ridge, best)};
  double best_rms = -1;
  // A one-sided edge may be sharp at either end, and the blur of the two blurred models is
  // started low and high: every start is fitted, the best kept.
  const int parameters = model == BoundaryModel::blurred_step ? 3 : 4;
  const bool keep = from_start_only && start.model == model;
  std::vector<bool> sides{false};
  if (model == BoundaryModel::one_sided) sides = keep ? std::vector<bool>{start.sharp_high} : std::vector<bool>{false, true};
  std::vector<double> blurs{0};
  if (parameters == 4) {
    BoundaryCurve s0 = start;
    s0.model = model;
    blurs = keep && start.blur > 0 ? std::vector<double>{std::clamp(start.blur / max_blur(s0), 1e-6, 1 - 1e-6)}
                                   : std::vector<double>{0.05, 0.5};
  }
  for (const bool sharp_high : sides)
    for (const double blur_fraction : blurs) {
      Eigen::VectorXd x(parameters);
      x.head(3) << 0.5 * (start.v1 + start.v2), std::log(0.5 * (start.v2 - start.v1)), std::log(start.height);
      if (parameters == 4) x[3] = std::log(blur_fraction / (1 - blur_fraction));  // logit of blur / max_blur
      RidgeResiduals f{ridge, model, sharp_high, parameters};
      Eigen::NumericalDiff<RidgeResiduals> diff(f);
      Eigen::LevenbergMarquardt<Eigen::NumericalDiff<RidgeResiduals>, double> lm(diff);
      lm.parameters.maxfev = 200;
      lm.minimize(x);
      const BoundaryCurve c = curve_of(x, model, sharp_high);
      const double rms = relative_rms(ridge, c);
      if (std::isfinite(rms) && (best_rms < 0 || rms < best_rms)) {
        best = c;
        best_rms = rms;
      }
    }
  return {best, best_rms < 0 ? relative_rms(ridge, best) : best_rms};
}

}  // namespace volsig::arcs
