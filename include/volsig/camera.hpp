// SPDX-License-Identifier: MIT
#pragma once
// The orbit camera of `volsig render`: azimuth and elevation about a look-at
// point, zoom, perspective or orthographic, framed on the data's bounds by default.
// Conventions (as Slicer's default 3D view): +z is up; azimuth 0, elevation 0 looks along
// +y from the −y side; azimuth turns the camera counter-clockwise seen from above (+z);
// elevation raises it towards +z.
#include <array>
#include <optional>

#include "volsig/geometry.hpp"

namespace volsig::render {

struct Camera {
  double azimuth = 30;    // degrees
  double elevation = 20;  // degrees, in (−90, 90)
  double zoom = 1;        // > 1 moves closer; 1 frames the bounding sphere of the bounds
  std::optional<Vec3> look_at;  // default: the centre of the bounds
  bool orthographic = false;
  double fov_y = 30;      // vertical field of view in degrees (perspective)
  int width = 512, height = 512;
};

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
};

// A camera placed for given bounds [xmin,xmax, ymin,ymax, zmin,zmax]. Perspective: the eye
// sits at distance r / sin(fov_y/2) / zoom from the look-at point (r: the bounding
// sphere's radius), so at zoom 1 the sphere just fits the view's height; orthographic: the
// view's half-height is r / zoom. Throws volsig::Error on sizes < 1 or > 16384, zoom ≤ 0,
// |elevation| ≥ 90 or fov_y outside (0, 180).
class View {
 public:
  View(const Camera& camera, const std::array<double, 6>& bounds);
  // The ray through image point (px, py): pixel (i, j) covers [i, i+1) × [j, j+1), rows
  // top to bottom, so its centre is (i + ½, j + ½).
  Ray ray(double px, double py) const;
  // Image position (px, py) and depth (distance along the view direction from the eye) of
  // a point; nullopt when it lies behind the eye (perspective).
  std::optional<std::array<double, 3>> project(const Vec3& p) const;

  const Camera& camera() const { return camera_; }
  const Vec3& eye() const { return eye_; }
  const Vec3& look_at() const { return look_at_; }
  const Vec3& forward() const { return forward_; }  // unit, eye → look-at
  const Vec3& up() const { return up_; }            // unit, the image's upward direction
  const Vec3& right() const { return right_; }      // unit
  double half_height() const { return half_height_; }  // orthographic half-height (world)

 private:
  Camera camera_;
  Vec3 eye_{}, look_at_{}, forward_{}, up_{}, right_{};
  double half_height_ = 1, tan_half_fov_ = 0;
};

}  // namespace volsig::render
