// Torus about the z axis: centre circle of radius R in the xy plane, tube radius r.
#pragma once

#include "geometry/Surface.hpp"

namespace remesh6d {

// uv = (azimuth phi, tube angle theta), both periodic:
// x = ((R + r cos theta) cos phi, (R + r cos theta) sin phi, r sin theta), theta = 0
// on the outer equator. The projection is exact (onto the centre circle, then onto
// the tube circle); the hint only resolves the points with no unique answer (the
// axis, the centre circle).
class Torus : public Surface {
 public:
  Torus(double bigR, double smallR) : R_(bigR), r_(smallR) {}

  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  Vec2 blendParameters(const Vec2& a, const Vec2& b, double w) const override;
  BoundingBox boundingBox() const override;

  double implicit(const Vec3& p) const;
  SurfacePoint evaluate(const Vec2& uv) const;

 private:
  double R_, r_;
};

}  // namespace remesh6d
