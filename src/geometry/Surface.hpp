// The two geometric queries of Section 4.1, per surface patch and per curve.
// The remesher sees geometry only through these interfaces, so the same code runs
// on an analytic surface in a unit test and on a CAD patch through Gmsh.
#pragma once

#include "geometry/Vec.hpp"

namespace remesh6d {

// A point on a patch: position, unit normal (oriented consistently over the patch;
// outward for closed surfaces) and the parameters that locate it, kept as the
// starting guess of the next projection near it.
struct SurfacePoint {
  Vec3 x = Vec3::Zero();
  Vec3 n = Vec3::UnitZ();
  Vec2 uv = Vec2::Zero();
  // The closest point lay off a trimmed patch (past a trim curve, in a hole):
  // x is the last point of the patch on the way from the hint. A vertex put
  // there would sit on the patch boundary, on top of its curve nodes.
  bool trimmed = false;
};

class Surface {
 public:
  virtual ~Surface() = default;

  // Closest point of the patch to p (query (2) of Section 4.1), with its normal
  // (query (1)). `hint`, when given, is the parameter of a surface point near the
  // answer: implementations start their local search there and fall back to a
  // global search only when it fails.
  virtual SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const = 0;

  // Parameter at fraction w of the way from a to b. Periodic patches override it
  // so that a blend across a seam stays on the short side.
  virtual Vec2 blendParameters(const Vec2& a, const Vec2& b, double w) const {
    return a + w * (b - a);
  }

  virtual BoundingBox boundingBox() const = 0;
};

// A point on a curve: position, unit tangent and the curve parameter.
struct CurvePoint {
  Vec3 x = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
  double t = 0.0;
};

class Curve {
 public:
  virtual ~Curve() = default;

  // Closest point of the curve to p; `hint` as for Surface::closestPoint.
  virtual CurvePoint closestPoint(const Vec3& p, const double* hint) const = 0;
  virtual CurvePoint evaluate(double t) const = 0;
  virtual double firstParameter() const = 0;
  virtual double lastParameter() const = 0;
};

}  // namespace remesh6d
