// Sphere of radius `radius` centred at the origin.
#pragma once

#include "geometry/Surface.hpp"

namespace remesh6d {

// uv = (azimuth, polar angle from +z). The projection is exact; the hint only gives
// the answer for the centre (where every point is closest) and the azimuth on the axis.
class Sphere : public Surface {
 public:
  explicit Sphere(double radius) : radius_(radius) {}

  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  Vec2 blendParameters(const Vec2& a, const Vec2& b, double w) const override;
  BoundingBox boundingBox() const override;

  double implicit(const Vec3& p) const { return p.squaredNorm() - radius_ * radius_; }
  SurfacePoint evaluate(const Vec2& uv) const;

 private:
  double radius_;
};

}  // namespace remesh6d
