#include "geometry/analytic/Ellipsoid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/analytic/Angles.hpp"

namespace remesh6d {

Vec2 closestPointOnEllipse(double e0, double e1, double y0, double y1) {
  if (e0 < e1) {
    const Vec2 s = closestPointOnEllipse(e1, e0, y1, y0);
    return Vec2(s[1], s[0]);
  }
  // Now e0 >= e1. The closest point is (e0^2 y0 / (t + e0^2), e1^2 y1 / (t + e1^2)) for
  // the largest root t of the secular function; with u = t + e1^2 it reads
  // F(u) = (e0 y0 / (u + delta))^2 + (e1 y1 / u)^2 - 1, convex and decreasing on
  // u > 0, so Newton from a point left of the root increases monotonically to it
  // without overshoot, and stops exactly when rounding stops the progress.
  const double delta = (e0 - e1) * (e0 + e1);
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double a = e0 * y0, b = e1 * y1;
      // Each term alone reaches 1 there, so F >= 0: a lower bound of the root
      // within a bounded ratio of it, also for far points.
      double u = std::max(b, a - delta);
      for (int it = 0; it < 200; ++it) {
        const double s = a / (u + delta), q = b / u;
        const double f = s * s + q * q - 1.0;
        if (!(f > 0.0)) break;
        const double df = -2.0 * (s * s / (u + delta) + q * q / u);
        const double next = u - f / df;
        if (!(next > u)) break;
        u = next;
      }
      return Vec2(e0 * e0 * y0 / (u + delta), e1 * e1 * y1 / u);
    }
    return Vec2(0.0, e1);  // on the minor axis: the co-vertex
  }
  // On the major axis: inside the evolute's cusp the closest point leaves the axis.
  if (e0 * y0 < delta) {
    const double x0 = e0 * e0 * y0 / delta;
    const double r = x0 / e0;
    return Vec2(x0, e1 * std::sqrt(std::max(0.0, (1.0 - r) * (1.0 + r))));
  }
  return Vec2(e0, 0.0);
}

SurfacePoint Ellipsoid::closestPoint(const Vec3& p, const Vec2* hint) const {
  const double r = std::hypot(p.x(), p.y());
  const Vec2 m = closestPointOnEllipse(a_, c_, r, std::abs(p.z()));
  SurfacePoint s;
  double phi;
  if (r > 0.0) {
    phi = std::atan2(p.y(), p.x());
    s.x.head<2>() = p.head<2>() * (m[0] / r);
  } else {
    phi = hint ? (*hint)[0] : 0.0;
    s.x.head<2>() = m[0] * Vec2(std::cos(phi), std::sin(phi));
  }
  s.x.z() = std::signbit(p.z()) ? -m[1] : m[1];
  s.n = Vec3(s.x.x() / (a_ * a_), s.x.y() / (a_ * a_), s.x.z() / (c_ * c_)).normalized();
  s.uv = Vec2(phi, std::atan2(m[0] / a_, s.x.z() / c_));
  return s;
}

SurfacePoint Ellipsoid::evaluate(const Vec2& uv) const {
  const double st = std::sin(uv[1]);
  SurfacePoint s;
  s.x = Vec3(a_ * st * std::cos(uv[0]), a_ * st * std::sin(uv[0]), c_ * std::cos(uv[1]));
  s.n = Vec3(s.x.x() / (a_ * a_), s.x.y() / (a_ * a_), s.x.z() / (c_ * c_)).normalized();
  s.uv = uv;
  return s;
}

Vec2 Ellipsoid::blendParameters(const Vec2& a, const Vec2& b, double w) const {
  return Vec2(blendAngle(a[0], b[0], w), a[1] + w * (b[1] - a[1]));
}

BoundingBox Ellipsoid::boundingBox() const {
  BoundingBox box;
  box.min = Vec3(-a_, -a_, -c_);
  box.max = Vec3(a_, a_, c_);
  return box;
}

double Ellipsoid::implicit(const Vec3& p) const {
  const double x = p.x() / a_, y = p.y() / a_, z = p.z() / c_;
  return x * x + y * y + z * z - 1.0;
}

}  // namespace remesh6d
