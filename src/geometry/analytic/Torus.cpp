#include "geometry/analytic/Torus.hpp"

#include <cmath>

#include "geometry/analytic/Angles.hpp"

namespace remesh6d {

SurfacePoint Torus::evaluate(const Vec2& uv) const {
  const double cp = std::cos(uv[0]), sp = std::sin(uv[0]);
  const double ct = std::cos(uv[1]), st = std::sin(uv[1]);
  SurfacePoint s;
  s.x = Vec3((R_ + r_ * ct) * cp, (R_ + r_ * ct) * sp, r_ * st);
  s.n = Vec3(ct * cp, ct * sp, st);
  s.uv = uv;
  return s;
}

SurfacePoint Torus::closestPoint(const Vec3& p, const Vec2* hint) const {
  const double rho = std::hypot(p.x(), p.y());
  double phi;
  Vec2 radial;
  if (rho > 0.0) {
    phi = std::atan2(p.y(), p.x());
    radial = p.head<2>() / rho;
  } else {
    phi = hint ? (*hint)[0] : 0.0;
    radial = Vec2(std::cos(phi), std::sin(phi));
  }
  // In the meridian half plane (rho, z) the tube is the circle of radius r about (R, 0).
  const double dr = rho - R_, dz = p.z();
  const double dist = std::hypot(dr, dz);
  double theta, ct, st;
  if (dist > 0.0) {
    theta = std::atan2(dz, dr);
    ct = dr / dist;
    st = dz / dist;
  } else {
    theta = hint ? (*hint)[1] : 0.0;
    ct = std::cos(theta);
    st = std::sin(theta);
  }
  SurfacePoint s;
  s.x.head<2>() = (R_ + r_ * ct) * radial;
  s.x.z() = r_ * st;
  s.n.head<2>() = ct * radial;
  s.n.z() = st;
  s.uv = Vec2(phi, theta);
  return s;
}

Vec2 Torus::blendParameters(const Vec2& a, const Vec2& b, double w) const {
  return Vec2(blendAngle(a[0], b[0], w), blendAngle(a[1], b[1], w));
}

BoundingBox Torus::boundingBox() const {
  BoundingBox box;
  box.min = Vec3(-(R_ + r_), -(R_ + r_), -r_);
  box.max = Vec3(R_ + r_, R_ + r_, r_);
  return box;
}

double Torus::implicit(const Vec3& p) const {
  const double d = std::hypot(p.x(), p.y()) - R_;
  return d * d + p.z() * p.z() - r_ * r_;
}

}  // namespace remesh6d
