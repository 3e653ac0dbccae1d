#include "cad/GmshCurve.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cad/GmshSession.hpp"
#include "cad/GmshSurface.hpp"
#include "cad/PatchClearance.hpp"

namespace remesh6d {

namespace {

struct Buffers {
  std::vector<double> t = std::vector<double>(1);
  std::vector<double> x, d1, d2, uv, n, xyz = std::vector<double>(3), closest, param;
};
Buffers& buffers() {
  thread_local Buffers b;
  return b;
}

Vec3 vec(const std::vector<double>& a) {
  return Vec3(a[0], a[1], a[2]);
}

}  // namespace

GmshCurve::GmshCurve(const CadCurve& curve) : tag_(curve.tag), chainT_(curve.t), chainX_(curve.x) {
  std::vector<double> tmin, tmax;
  gmsh::model::getParametrizationBounds(1, tag_, tmin, tmax);
  t0_ = tmin[0];
  t1_ = tmax[0];
}

CurvePoint GmshCurve::evaluate(double t) const {
  Buffers& b = buffers();
  b.t[0] = t;
  gmsh::model::getValue(1, tag_, b.t, b.x);
  gmsh::model::getDerivative(1, tag_, b.t, b.d1);
  CurvePoint c;
  c.x = vec(b.x);
  c.t = t;
  const Vec3 d = vec(b.d1);
  c.tangent = d.norm() > 0 ? Vec3(d.normalized()) : Vec3::UnitX();
  return c;
}

Vec3 GmshCurve::pointAt(int tag, double t) {
  Buffers& b = buffers();
  b.t[0] = t;
  gmsh::model::getValue(1, tag, b.t, b.x);
  return vec(b.x);
}

// Newton on |C(t) - p|^2 with a halving line search, t clamped to the bounds
// (chains run from t0 to t1, closed curves included, so no wrap is needed).
bool GmshCurve::newton(const Vec3& p, double& t) const {
  Buffers& b = buffers();
  const double span = std::max(t1_ - t0_, 1e-300);
  // C(t): evaluated here once, then taken from the accepted trial of the line
  // search, which has just evaluated the same t.
  b.t[0] = t;
  gmsh::model::getValue(1, tag_, b.t, b.x);
  Vec3 x = vec(b.x);
  for (int it = 0; it < 40; ++it) {
    b.t[0] = t;
    gmsh::model::getDerivative(1, tag_, b.t, b.d1);
    gmsh::model::getSecondDerivative(1, tag_, b.t, b.d2);
    const Vec3 r = x - p, d = vec(b.d1), dd = vec(b.d2);
    const double g = d.dot(r);
    double h = d.dot(d) + dd.dot(r);
    if (!(h > 1e-3 * d.dot(d))) h = d.dot(d);
    if (!(h > 0)) return false;
    double step = -g / h;
    const double r2 = r.squaredNorm();
    bool improved = false;
    for (int attempt = 0; attempt < 20 && !improved; ++attempt, step *= 0.5) {
      const double next = std::min(std::max(t + step, t0_), t1_);
      b.t[0] = next;
      gmsh::model::getValue(1, tag_, b.t, b.x);
      if (const Vec3 trial = vec(b.x); (trial - p).squaredNorm() <= r2 * (1 + 1e-12)) {
        const bool done = std::abs(next - t) <= 1e-14 * span;
        t = next;
        x = trial;
        improved = true;
        if (done) return true;
      }
    }
    if (!improved) return std::abs(g) <= 1e-9 * std::sqrt(d.dot(d)) * std::max(r.norm(), 1e-12);
  }
  return false;
}

CurvePoint GmshCurve::closestPoint(const Vec3& p, const double* hint) const {
  double t;
  if (hint) {
    t = *hint;
  } else {
    // Nearest node of the initial chain: a start on the right branch of the curve.
    std::size_t best = 0;
    double bestD = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < chainX_.size(); ++i)
      if (const double d = (chainX_[i] - p).squaredNorm(); d < bestD) {
        bestD = d;
        best = i;
      }
    t = chainT_.empty() ? 0.5 * (t0_ + t1_) : chainT_[best];
  }
  const double start = t;
  if (!newton(p, t)) {
    Buffers& b = buffers();
    b.xyz[0] = p.x();
    b.xyz[1] = p.y();
    b.xyz[2] = p.z();
    try {
      {
        const std::lock_guard<std::mutex> lock(gmshFailingCallMutex());
        gmsh::model::getClosestPoint(1, tag_, b.xyz, b.closest, b.param);
      }
      double global = std::min(std::max(b.param[0], t0_), t1_);
      newton(p, global);
      // Positions suffice to choose (the tangent is only needed for the answer).
      if ((pointAt(tag_, global) - p).norm() < (pointAt(tag_, t) - p).norm()) t = global;
    } catch (const std::string&) {
      t = start;
    }
  }
  return evaluate(t);
}

GmshCurveSide::GmshCurveSide(int curveTag, int surfaceTag, int normalSign,
                             const PatchClearance* clearance, const GradedSizes* graded)
    : curve_(curveTag),
      surface_(surfaceTag),
      sign_(normalSign),
      clearance_(clearance),
      graded_(graded) {
  std::vector<double> tmin, tmax;
  gmsh::model::getParametrizationBounds(1, curve_, tmin, tmax);
  middle_ = 0.5 * (tmin[0] + tmax[0]);
}

double GmshCurveSide::clearance(const Vec3& x, const Vec3& n) const {
  return clearance_ ? clearance_->distance(curve_, x, n) : CurveSide::clearance(x, n);
}

double GmshCurveSide::gradedSize(const Vec3& x, const Vec3& n, double upper) const {
  return graded_ ? graded_->sizeAt(x, n, upper) : upper;
}

Vec3 GmshCurveSide::normalAt(const CurvePoint& p) const {
  Buffers& b = buffers();
  auto normalAtT = [&](double t, Vec3& n) {
    b.t[0] = t;
    try {
      {
        const std::lock_guard<std::mutex> lock(gmshFailingCallMutex());
        gmsh::model::reparametrizeOnSurface(1, curve_, b.t, surface_, b.uv, 0);
      }
      gmsh::model::getNormal(surface_, b.uv, b.n);
      gmsh::model::getDerivative(2, surface_, b.uv, b.d1);
    } catch (const std::string&) {
      return false;
    }
    n = Vec3(b.n[0], b.n[1], b.n[2]);
    return n.allFinite() && n.norm() > 0.5 && !isSingular(b.d1);
  };
  Vec3 n;
  if (normalAtT(p.t, n)) return sign_ * n.normalized();
  // A singular point of the surface on the curve (a sphere's pole at the end of
  // a meridian, a cone's apex): the limit of the normal along the curve. A wrong
  // constant here would make the edge at the pole 6D-long however short it is,
  // and the curve stage would split it forever.
  for (double eps : {1e-7, 1e-5, 1e-3, 1e-1})
    if (normalAtT(p.t + eps * (middle_ - p.t), n)) return sign_ * n.normalized();
  // No normal near p either: a conical point (Metric6D lifts it along each edge
  // with the other end's normal).
  return Vec3::Zero();
}

}  // namespace remesh6d
