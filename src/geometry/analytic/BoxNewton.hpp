// Safeguarded Newton minimisation on a box (2D) or an interval (1D), used by the
// graph patches and their border curves. Header-only so the objective inlines on
// the hot path; no allocation.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "geometry/Vec.hpp"

namespace remesh6d::detail {

struct Jet2 {
  double value = 0.0;
  Vec2 grad = Vec2::Zero();
  Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
};

constexpr double kConvergedStep = 1e-15;

template <class T>
struct NonDeduced {
  using type = T;
};

struct Jet1 {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
};

// Descent direction -M^{-1} g where M is H with its eigenvalues replaced by their
// absolute values (floored): the plain Newton step where H is positive definite,
// still a descent step across the saddles and ridges met far from the surface.
inline Vec2 modifiedNewtonStep(const Eigen::Matrix2d& h, const Vec2& g, bool* convex) {
  const double a = h(0, 0), b = 0.5 * (h(0, 1) + h(1, 0)), c = h(1, 1);
  // Cramer keeps full accuracy, which the final iterations need. Positive
  // definiteness by trace and determinant: the eigenvalues (a hypot, slow in libm)
  // are only needed off the convex case, which is rare near the surface.
  const double det = a * c - b * b;
  if (a + c > 0.0 && det > 0.0) {
    *convex = true;
    return Vec2(-(c * g[0] - b * g[1]) / det, -(a * g[1] - b * g[0]) / det);
  }
  const double mean = 0.5 * (a + c);
  const double radius = std::hypot(0.5 * (a - c), b);
  const double lo = mean - radius, hi = mean + radius;
  *convex = lo > 0.0;
  Vec2 v1;  // eigenvector of lo
  if (radius == 0.0) {
    v1 = Vec2::UnitX();
  } else {
    const Vec2 r1(b, lo - a), r2(lo - c, b);
    v1 = (r1.squaredNorm() >= r2.squaredNorm() ? r1 : r2).normalized();
  }
  const Vec2 v2(-v1[1], v1[0]);
  const double floor = 1e-12 * std::max({std::abs(lo), std::abs(hi), 1.0});
  return -(v1 * (v1.dot(g) / std::max(std::abs(lo), floor)) +
           v2 * (v2.dot(g) / std::max(std::abs(hi), floor)));
}

// Minimises f (returning a Jet2) over the box [lo, hi] from x. Projected Newton:
// coordinates held at a bound by the gradient are frozen, the others take a
// modified Newton step, limited to maxStep and backtracked (Armijo) along the
// projected path. Tiny convex steps are taken without a line search: there the
// quadratic convergence is guaranteed and the objective can no longer resolve the
// decrease. Returns the final point; *out receives its jet.
//
// f may return a type derived from Jet2 carrying more of its evaluation (the
// surface point, say), so the caller need not evaluate the final point again.
template <class F, class J = std::invoke_result_t<const F&, const Vec2&>>
Vec2 minimizeInBox(const F& f, Vec2 x, const Vec2& lo, const Vec2& hi, double maxStep,
                   typename NonDeduced<J>::type* out, int maxIter = 100) {
  x = x.cwiseMax(lo).cwiseMin(hi);
  J j = f(x);
  const double tinyStep = 1e-7 * (hi - lo).maxCoeff();
  double lastStep = 1e300;
  for (int it = 0; it < maxIter; ++it) {
    bool freeCoord[2];
    for (int i = 0; i < 2; ++i)
      freeCoord[i] = !((x[i] <= lo[i] && j.grad[i] > 0.0) || (x[i] >= hi[i] && j.grad[i] < 0.0));
    Vec2 d = Vec2::Zero();
    bool convex = false;
    if (freeCoord[0] && freeCoord[1]) {
      d = modifiedNewtonStep(j.hess, j.grad, &convex);
    } else if (freeCoord[0] || freeCoord[1]) {
      const int i = freeCoord[0] ? 0 : 1;
      const double h = j.hess(i, i);
      convex = h > 0.0;
      d[i] = -j.grad[i] / std::max(std::abs(h), 1e-12);
    } else {
      break;  // KKT point at a corner
    }
    // Squared lengths compared: the square root is on the critical path of every
    // iteration and only a clamped step needs it.
    const double norm2 = d.squaredNorm();
    if (!(norm2 > 0.0)) break;
    // Near a convex minimum the Newton step is x's error to first order: this one
    // is at the rounding level, and taking it would cost one more evaluation.
    const double converged = kConvergedStep * (1.0 + x.lpNorm<Eigen::Infinity>());
    if (convex && norm2 <= converged * converged) break;
    if (norm2 > maxStep * maxStep) d *= maxStep / std::sqrt(norm2);

    bool accepted = false;
    Vec2 xt = x;
    J jt;
    if (convex && norm2 <= tinyStep * tinyStep) {
      xt = (x + d).cwiseMax(lo).cwiseMin(hi);
      jt = f(xt);
      accepted = true;
    } else {
      double alpha = 1.0;
      for (int ls = 0; ls < 60; ++ls, alpha *= 0.5) {
        xt = (x + alpha * d).cwiseMax(lo).cwiseMin(hi);
        if (xt == x) break;
        jt = f(xt);
        if (jt.value <= j.value + 1e-4 * j.grad.dot(xt - x)) {
          accepted = true;
          break;
        }
      }
    }
    if (!accepted) break;
    const double step = (xt - x).lpNorm<Eigen::Infinity>();
    x = xt;
    j = jt;
    // Converged, or stalled at the rounding level of the objective.
    if (step <= 1e-15 * (1.0 + x.lpNorm<Eigen::Infinity>())) break;
    if (step <= 1e-13 && step > 0.5 * lastStep) break;
    lastStep = step;
  }
  if (out) *out = j;
  return x;
}

// The 1D counterpart of minimizeInBox over [lo, hi].
template <class F>
double minimizeInInterval(const F& f, double t, double lo, double hi, double maxStep, Jet1* out,
                          int maxIter = 100) {
  t = std::clamp(t, lo, hi);
  Jet1 j = f(t);
  const double tinyStep = 1e-7 * (hi - lo);
  double lastStep = 1e300;
  for (int it = 0; it < maxIter; ++it) {
    if ((t <= lo && j.d1 > 0.0) || (t >= hi && j.d1 < 0.0)) break;
    const bool convex = j.d2 > 0.0;
    double d = -j.d1 / std::max(std::abs(j.d2), 1e-12);
    if (!(std::abs(d) > 0.0)) break;
    d = std::clamp(d, -maxStep, maxStep);

    bool accepted = false;
    double tt = t;
    Jet1 jt;
    if (convex && std::abs(d) <= tinyStep) {
      tt = std::clamp(t + d, lo, hi);
      jt = f(tt);
      accepted = true;
    } else {
      double alpha = 1.0;
      for (int ls = 0; ls < 60; ++ls, alpha *= 0.5) {
        tt = std::clamp(t + alpha * d, lo, hi);
        if (tt == t) break;
        jt = f(tt);
        if (jt.value <= j.value + 1e-4 * j.d1 * (tt - t)) {
          accepted = true;
          break;
        }
      }
    }
    if (!accepted) break;
    const double step = std::abs(tt - t);
    t = tt;
    j = jt;
    if (step <= 1e-15 * (1.0 + std::abs(t))) break;
    if (step <= 1e-13 && step > 0.5 * lastStep) break;
    lastStep = step;
  }
  if (out) *out = j;
  return t;
}

}  // namespace remesh6d::detail
