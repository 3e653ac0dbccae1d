// The 6D embedding of Section 4.1: Phi(x) = (x, h s n(x)). Lengths and angles of
// the 3D mesh are measured on the lifted points; with h s = 0 they are the 3D ones.
//
// A zero normal marks a conical point (a cone's apex): the surface has no normal
// there, and the normals of its neighbourhood differ by up to twice the half
// angle, so no 6D edge into it could ever be short. Its lift along an edge is
// the limit along that edge, which on a cone's generator is the other end's
// normal: an edge into such a point has its 3D length. Angles and areas are
// then built from the three side lengths, so each triangle stays consistent.
#pragma once

#include <algorithm>
#include <cmath>

#include "geometry/Vec.hpp"

namespace remesh6d {

class Metric6D {
 public:
  explicit Metric6D(double normalWeight) : w2_(normalWeight * normalWeight) {}

  // |Phi(a) - Phi(b)|^2 for points a, b with unit normals na, nb (or a zero one).
  double squaredLength(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb) const {
    // |na|^2 |nb|^2 is 1 for unit normals and 0 at a conical point.
    return (a - b).squaredNorm() +
           w2_ * na.squaredNorm() * nb.squaredNorm() * (na - nb).squaredNorm();
  }
  double length(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb) const {
    return std::sqrt(squaredLength(a, na, b, nb));
  }
  // 6D dot product of Phi(b) - Phi(a) and Phi(c) - Phi(a).
  double dot(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
             const Vec3& nc) const {
    return 0.5 * (squaredLength(a, na, b, nb) + squaredLength(a, na, c, nc) -
                  squaredLength(b, nb, c, nc));
  }

  // The three 6D angles (radians) of triangle abc, at a, b and c.
  void angles(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
              const Vec3& nc, double out[3]) const {
    const double la = squaredLength(b, nb, c, nc);  // opposite a
    const double lb = squaredLength(c, nc, a, na);
    const double lc = squaredLength(a, na, b, nb);
    out[0] = angleFromSquares(la, lb, lc);
    out[1] = angleFromSquares(lb, lc, la);
    out[2] = kPi - out[0] - out[1];
  }

  // Smallest 6D angle (radians): the one opposite the shortest edge.
  double minAngle(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
                  const Vec3& nc) const {
    return std::acos(minAngleCosine(a, na, b, nb, c, nc));
  }

  // Cosine of the smallest 6D angle, without the acos, for the hot comparisons
  // ("does this flip or move raise the smallest angle?").
  double minAngleCosine(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
                        const Vec3& nc) const {
    return minAngleCosineFromSquares(squaredLength(b, nb, c, nc), squaredLength(c, nc, a, na),
                                     squaredLength(a, na, b, nb));
  }
  // The same from the squared sides opposite a, b and c, for callers that need the
  // sides anyway.
  static double minAngleCosineFromSquares(double la, double lb, double lc) {
    if (la <= lb && la <= lc) return cosineFromSquares(la, lb, lc);
    if (lb <= lc) return cosineFromSquares(lb, lc, la);
    return cosineFromSquares(lc, la, lb);
  }

  // Area of the lifted triangle in R^6 from its squared sides (Lagrange's
  // identity |u|^2 |v|^2 - (u.v)^2 with u.v by the law of cosines).
  double area(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
              const Vec3& nc) const {
    return areaFromSquares(squaredLength(a, na, b, nb), squaredLength(a, na, c, nc),
                           squaredLength(b, nb, c, nc));
  }
  // The same from |ab|^2, |ac|^2 and |bc|^2.
  static double areaFromSquares(double uu, double vv, double ww) {
    const double uv = 0.5 * (uu + vv - ww);
    return 0.5 * std::sqrt(std::max(0.0, uu * vv - uv * uv));
  }

 private:
  // Cosine of the angle opposite the side of squared length s0 (law of cosines);
  // 1 (a zero angle) for a degenerate triangle.
  static double cosineFromSquares(double s0, double s1, double s2) {
    const double denom = 2.0 * std::sqrt(s1 * s2);
    if (denom <= 0.0) return 1.0;
    return std::clamp((s1 + s2 - s0) / denom, -1.0, 1.0);
  }
  static double angleFromSquares(double s0, double s1, double s2) {
    return std::acos(cosineFromSquares(s0, s1, s2));
  }

  double w2_;
};

}  // namespace remesh6d
