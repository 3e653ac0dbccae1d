// The plane z = 0 over the unit square, for tests of the core on flat meshes.
#pragma once

#include "geometry/Surface.hpp"

namespace remesh6d::testing {

// Closest point drops z, normal +z, uv = (x, y).
class PlaneSurface final : public Surface {
 public:
  SurfacePoint closestPoint(const Vec3& p, const Vec2*) const override {
    SurfacePoint q;
    q.x = Vec3(p.x(), p.y(), 0.0);
    q.n = Vec3::UnitZ();
    q.uv = Vec2(p.x(), p.y());
    return q;
  }
  BoundingBox boundingBox() const override {
    BoundingBox b;
    b.extend(Vec3(0, 0, 0));
    b.extend(Vec3(1, 1, 0));
    return b;
  }
};

}  // namespace remesh6d::testing
