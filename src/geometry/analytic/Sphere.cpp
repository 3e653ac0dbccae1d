#include "geometry/analytic/Sphere.hpp"

#include <cmath>

#include "geometry/analytic/Angles.hpp"

namespace remesh6d {

SurfacePoint Sphere::evaluate(const Vec2& uv) const {
  const double st = std::sin(uv[1]);
  SurfacePoint s;
  s.n = Vec3(st * std::cos(uv[0]), st * std::sin(uv[0]), std::cos(uv[1]));
  s.x = radius_ * s.n;
  s.uv = uv;
  return s;
}

SurfacePoint Sphere::closestPoint(const Vec3& p, const Vec2* hint) const {
  const double norm = p.norm();
  if (!(norm > 0.0)) return evaluate(hint ? *hint : Vec2::Zero());
  SurfacePoint s;
  s.n = p / norm;
  s.x = radius_ * s.n;
  const double r = std::hypot(p.x(), p.y());
  const double phi = r > 0.0 ? std::atan2(p.y(), p.x()) : (hint ? (*hint)[0] : 0.0);
  s.uv = Vec2(phi, std::atan2(r, p.z()));
  return s;
}

Vec2 Sphere::blendParameters(const Vec2& a, const Vec2& b, double w) const {
  return Vec2(blendAngle(a[0], b[0], w), a[1] + w * (b[1] - a[1]));
}

BoundingBox Sphere::boundingBox() const {
  BoundingBox box;
  box.min = Vec3::Constant(-radius_);
  box.max = Vec3::Constant(radius_);
  return box;
}

}  // namespace remesh6d
