// SPDX-License-Identifier: MIT
// The orbit camera (camera.hpp): the eye on a sphere about the look-at point,
// framed on the bounding sphere of the data's bounds; rays through pixel positions and the
// inverse projection (the highlight draws samples with it).
#include <cmath>
#include <numbers>
#include <string>

#include "volsig/camera.hpp"
#include "volsig/error.hpp"

namespace volsig::render {

namespace {

constexpr int kMaxImageSide = 16384;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalised(const Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}
double radians(double deg) { return deg * std::numbers::pi / 180.0; }

void check(const Camera& c, const std::array<double, 6>& b) {
  const auto bad = [](const std::string& field, const std::string& msg) {
    return Error("", field, msg);
  };
  if (c.width < 1 || c.width > kMaxImageSide || c.height < 1 || c.height > kMaxImageSide)
    throw bad("--size", std::to_string(c.width) + "x" + std::to_string(c.height) +
                            ": each side must be 1 to " + std::to_string(kMaxImageSide));
  if (!(c.zoom > 0) || !std::isfinite(c.zoom)) throw bad("--zoom", "must be > 0");
  if (!(std::abs(c.elevation) < 90)) throw bad("--elevation", "must be in (-90, 90) degrees");
  if (!std::isfinite(c.azimuth)) throw bad("--azimuth", "must be finite");
  if (!c.orthographic && !(c.fov_y > 0 && c.fov_y < 180))
    throw bad("fov_y", "must be in (0, 180) degrees");
  for (double v : b)
    if (!std::isfinite(v)) throw bad("bounds", "the data's bounds are not finite");
  if (c.look_at)
    for (double v : *c.look_at)
      if (!std::isfinite(v)) throw bad("look_at", "must be finite");
}

}  // namespace

View::View(const Camera& camera, const std::array<double, 6>& bounds) : camera_(camera) {
  check(camera, bounds);
  const Vec3 centre{(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                    (bounds[4] + bounds[5]) / 2};
  const Vec3 half{(bounds[1] - bounds[0]) / 2, (bounds[3] - bounds[2]) / 2,
                  (bounds[5] - bounds[4]) / 2};
  double r = std::sqrt(dot(half, half));
  if (!(r > 0)) r = 1;  // a single point: any scale frames it
  look_at_ = camera.look_at.value_or(centre);

  // Azimuth 0, elevation 0 puts the eye on −y looking along +y; azimuth turns it
  // counter-clockwise about +z, elevation lifts it towards +z (camera.hpp).
  const double az = radians(camera.azimuth), el = radians(camera.elevation);
  const Vec3 offset{std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};
  forward_ = {-offset[0], -offset[1], -offset[2]};
  right_ = normalised(cross(forward_, Vec3{0, 0, 1}));  // |elevation| < 90: never parallel
  up_ = cross(right_, forward_);

  double distance = 0;
  if (camera.orthographic) {
    half_height_ = r / camera.zoom;
    // The eye only sets where rays start: outside the bounding sphere, whatever the
    // look-at point, so no data lies behind it.
    const Vec3 d{look_at_[0] - centre[0], look_at_[1] - centre[1], look_at_[2] - centre[2]};
    distance = 2 * r + std::sqrt(dot(d, d));
  } else {
    const double half_fov = radians(camera.fov_y) / 2;
    tan_half_fov_ = std::tan(half_fov);
    // The cone from the eye tangent to the sphere has half-angle asin(r / distance) =
    // fov_y / 2 at zoom 1: the sphere just fits the view's height.
    distance = r / std::sin(half_fov) / camera.zoom;
    half_height_ = distance * tan_half_fov_;  // at the look-at point
  }
  for (int a = 0; a < 3; ++a) eye_[a] = look_at_[a] + distance * offset[a];
}

Ray View::ray(double px, double py) const {
  const double aspect = static_cast<double>(camera_.width) / camera_.height;
  const double x = (2 * px / camera_.width - 1) * aspect;  // [-aspect, aspect]
  const double y = 1 - 2 * py / camera_.height;            // [-1, 1], rows top to bottom
  Ray ray;
  if (camera_.orthographic) {
    for (int a = 0; a < 3; ++a)
      ray.origin[a] = eye_[a] + half_height_ * (x * right_[a] + y * up_[a]);
    ray.direction = forward_;
  } else {
    ray.origin = eye_;
    Vec3 d;
    for (int a = 0; a < 3; ++a)
      d[a] = forward_[a] + tan_half_fov_ * (x * right_[a] + y * up_[a]);
    ray.direction = normalised(d);
  }
  return ray;
}

std::optional<std::array<double, 3>> View::project(const Vec3& p) const {
  const Vec3 v{p[0] - eye_[0], p[1] - eye_[1], p[2] - eye_[2]};
  const double depth = dot(v, forward_);
  double scale = half_height_;  // world half-height of the view at this depth
  if (!camera_.orthographic) {
    if (!(depth > 0)) return std::nullopt;
    scale = depth * tan_half_fov_;
  }
  const double aspect = static_cast<double>(camera_.width) / camera_.height;
  const double x = dot(v, right_) / scale / aspect, y = dot(v, up_) / scale;
  return std::array<double, 3>{(x + 1) / 2 * camera_.width, (1 - y) / 2 * camera_.height, depth};
}

}  // namespace volsig::render
