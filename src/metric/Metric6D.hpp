// The 6D embedding of Section 4.1: Phi(x) = (x, h s n(x)). Lengths and angles of
// the 3D mesh are measured on the lifted points; with h s = 0 they are the 3D ones.
#pragma once

#include <algorithm>
#include <cmath>

#include "geometry/Vec.hpp"

namespace remesh6d {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

class Metric6D {
 public:
  explicit Metric6D(double normalWeight) : w2_(normalWeight * normalWeight) {}

  // |Phi(a) - Phi(b)|^2 for points a, b with unit normals na, nb.
  double squaredLength(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb) const {
    return (a - b).squaredNorm() + w2_ * (na - nb).squaredNorm();
  }
  double length(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb) const {
    return std::sqrt(squaredLength(a, na, b, nb));
  }
  // 6D dot product of Phi(b) - Phi(a) and Phi(c) - Phi(a).
  double dot(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
             const Vec3& nc) const {
    return (b - a).dot(c - a) + w2_ * (nb - na).dot(nc - na);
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
    const double la = squaredLength(b, nb, c, nc);
    const double lb = squaredLength(c, nc, a, na);
    const double lc = squaredLength(a, na, b, nb);
    if (la <= lb && la <= lc) return cosineFromSquares(la, lb, lc);
    if (lb <= lc) return cosineFromSquares(lb, lc, la);
    return cosineFromSquares(lc, la, lb);
  }

  // Area of the lifted triangle in R^6 (Lagrange identity, valid in any dimension).
  double area(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb, const Vec3& c,
              const Vec3& nc) const {
    const double uu = squaredLength(a, na, b, nb);
    const double vv = squaredLength(a, na, c, nc);
    const double uv = dot(a, na, b, nb, c, nc);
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
