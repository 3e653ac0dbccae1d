// Ellipsoid of revolution about z: (x/a)^2 + (y/a)^2 + (z/c)^2 = 1 (the paper's f1).
#pragma once

#include "geometry/Surface.hpp"

namespace remesh6d {

// Closest point of the ellipse (x/e0)^2 + (y/e1)^2 = 1 to (y0, y1), y0, y1 >= 0; the
// answer lies in the same quadrant. Exact to rounding for any position of the point.
Vec2 closestPointOnEllipse(double e0, double e1, double y0, double y1);

// uv = (azimuth phi, polar angle theta from +z), x = (a sin t cos p, a sin t sin p, c cos t).
// The projection is exact, so the hint only fixes the azimuth of a point on the axis.
class Ellipsoid : public Surface {
 public:
  Ellipsoid(double a, double c) : a_(a), c_(c) {}

  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  Vec2 blendParameters(const Vec2& a, const Vec2& b, double w) const override;
  BoundingBox boundingBox() const override;

  // Negative inside, zero on the surface.
  double implicit(const Vec3& p) const;
  SurfacePoint evaluate(const Vec2& uv) const;

 private:
  double a_, c_;
};

}  // namespace remesh6d
