// Exactness of the analytic patches and curves: every projection is checked against
// its optimality condition and against a dense brute-force sample of the geometry.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/analytic/AnalyticModel.hpp"
#include "geometry/analytic/Ellipsoid.hpp"
#include "geometry/analytic/GraphSurface.hpp"
#include "geometry/analytic/Sphere.hpp"
#include "geometry/analytic/Torus.hpp"

using namespace remesh6d;

namespace {

// Surface point from parameters, through the concrete class of a closed model.
SurfacePoint evaluateClosed(const Surface& s, const Vec2& uv) {
  if (auto* e = dynamic_cast<const Ellipsoid*>(&s)) return e->evaluate(uv);
  if (auto* e = dynamic_cast<const Sphere*>(&s)) return e->evaluate(uv);
  return dynamic_cast<const Torus&>(s).evaluate(uv);
}

// Dense sample of a closed surface over its (u, v) parameters.
std::vector<Vec3> sampleClosed(const Surface& s, int nu, int nv, bool vPeriodic) {
  std::vector<Vec3> pts;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double v = vPeriodic ? 2.0 * kPi * j / nv : kPi * j / nv;
      pts.push_back(evaluateClosed(s, Vec2(2.0 * kPi * i / nu, v)).x);
    }
  return pts;
}

std::vector<Vec3> sampleGraph(const AnalyticModel& m, int n) {
  std::vector<Vec3> pts;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * j / (n - 1);
      pts.emplace_back(x, y, m.height(x, y));
    }
  return pts;
}

double bruteDistance(const std::vector<Vec3>& pts, const Vec3& p) {
  double best = 1e300;
  for (const Vec3& s : pts) best = std::min(best, (s - p).squaredNorm());
  return std::sqrt(best);
}

Vec3 implicitGradient(const AnalyticModel& m, const Vec3& q) {
  const double h = 1e-6;
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 a = q, b = q;
    a[i] += h;
    b[i] -= h;
    g[i] = (m.implicit(a) - m.implicit(b)) / (2 * h);
  }
  return g;
}

// Offsets along the normal, relative to the model size: near and far, both sides.
const double kOffsets[] = {1e-3, -1e-3, 1e-2, -1e-2, 0.1, -0.1, 0.3, -0.3, 1.0, -1.0};

// Same distance always; same point too unless p is a symmetry point with several
// closest points.
void checkSameAnswer(const SurfacePoint& a, const SurfacePoint& b, const Vec3& p,
                     bool unique = true) {
  CHECK(std::abs((a.x - p).norm() - (b.x - p).norm()) <= 1e-12);
  if (unique) CHECK((a.x - b.x).norm() <= 1e-9);
}

// Closed surfaces: p = point + t normal, plus points anywhere in a larger box.
void checkClosedModel(const std::string& name, int nu, int nv, bool vPeriodic) {
  CAPTURE(name);
  const AnalyticModel m = makeAnalyticModel(name);
  REQUIRE(m.closed);
  REQUIRE(m.implicit);
  const Surface& s = *m.surface;
  const double size = s.boundingBox().diagonal();
  const std::vector<Vec3> samples = sampleClosed(s, nu, nv, vPeriodic);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  std::vector<Vec3> points;
  for (int k = 0; k < 15; ++k) {
    const Vec2 uv(2 * kPi * unit(rng), (vPeriodic ? 2 * kPi : kPi) * unit(rng));
    const SurfacePoint base = evaluateClosed(s, uv);
    for (const double t : kOffsets) points.push_back(base.x + t * size * base.n);
  }
  for (int k = 0; k < 40; ++k)
    points.emplace_back(Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 3 * size);
  points.emplace_back(100.0, -37.0, 55.0);

  for (const Vec3& p : points) {
    CAPTURE(p.transpose());
    const SurfacePoint q = s.closestPoint(p, nullptr);
    const double d = (q.x - p).norm();
    CHECK(std::abs(m.implicit(q.x)) <= 1e-12);
    CHECK(std::abs(q.n.norm() - 1.0) <= 1e-14);
    CHECK((q.n - implicitGradient(m, q.x).normalized()).norm() <= 1e-7);
    const Vec3 r = p - q.x;
    CHECK((r - r.dot(q.n) * q.n).norm() <= 1e-12 * std::max(1.0, p.norm()));
    CHECK((evaluateClosed(s, q.uv).x - q.x).norm() <= 1e-12);
    CHECK(bruteDistance(samples, p) >= d - 1e-12);
    checkSameAnswer(s.closestPoint(p, &q.uv), q, p);
    const Vec2 off = q.uv + Vec2(0.05, -0.05);
    checkSameAnswer(s.closestPoint(p, &off), q, p);
  }
}

// Graph surfaces: optimality in (x, y) on the box, with the border as constraint.
void checkGraphPoint(const AnalyticModel& m, const std::vector<Vec3>& samples, const Vec3& p,
                     bool unique = true) {
  CAPTURE(p.transpose());
  const Surface& s = *m.surface;
  const SurfacePoint q = s.closestPoint(p, nullptr);
  const double d = (q.x - p).norm();
  CHECK(std::abs(q.x.x()) <= 1.0);
  CHECK(std::abs(q.x.y()) <= 1.0);
  CHECK(std::abs(q.x.z() - m.height(q.x.x(), q.x.y())) <= 1e-12);
  CHECK(q.uv[0] == q.x.x());
  CHECK(q.uv[1] == q.x.y());
  CHECK(std::abs(q.n.norm() - 1.0) <= 1e-14);
  CHECK(q.n.z() > 0.0);
  // Normal against finite differences of the height (inside the square only).
  const double h = 1e-6;
  const double x = std::clamp(q.x.x(), -1 + h, 1 - h), y = std::clamp(q.x.y(), -1 + h, 1 - h);
  const double fx = (m.height(x + h, y) - m.height(x - h, y)) / (2 * h);
  const double fy = (m.height(x, y + h) - m.height(x, y - h)) / (2 * h);
  if (x == q.x.x() && y == q.x.y()) CHECK((q.n - Vec3(-fx, -fy, 1).normalized()).norm() <= 1e-6);
  // KKT: gradient of |q(x, y) - p|^2 / 2 zero on free coordinates, pointing out of
  // the square on active ones.
  const double gfx = -q.n.x() / q.n.z(), gfy = -q.n.y() / q.n.z();
  const Vec3 r = q.x - p;
  const double g[2] = {r.x() + r.z() * gfx, r.y() + r.z() * gfy};
  const double tol = 1e-12 * (1.0 + std::hypot(gfx, gfy)) * std::max(1.0, p.norm());
  for (int i = 0; i < 2; ++i) {
    const double c = q.x[i];
    if (c == 1.0)
      CHECK(g[i] <= tol);
    else if (c == -1.0)
      CHECK(g[i] >= -tol);
    else
      CHECK(std::abs(g[i]) <= tol);
  }
  if (std::abs(q.x.x()) < 1 && std::abs(q.x.y()) < 1)
    CHECK((r - r.dot(q.n) * q.n).norm() <= 1e-12 * std::max(1.0, p.norm()));
  CHECK(bruteDistance(samples, p) >= d - 1e-12);
  checkSameAnswer(s.closestPoint(p, &q.uv), q, p);
  const Vec2 off = q.uv + Vec2(0.03, -0.02);
  checkSameAnswer(s.closestPoint(p, &off), q, p, unique);
  const Vec2 far(-q.uv[0], -q.uv[1]);
  checkSameAnswer(s.closestPoint(p, &far), q, p, unique);
}

// `symmetric`: base points on a symmetry axis of the height (no unique answer below).
void checkGraphModel(const std::string& name, const std::vector<Vec2>& frontPoints,
                     const std::vector<Vec2>& symmetric = {}) {
  CAPTURE(name);
  const AnalyticModel m = makeAnalyticModel(name);
  REQUIRE_FALSE(m.closed);
  REQUIRE(m.height);
  const auto* g = dynamic_cast<const GraphSurface*>(m.surface.get());
  REQUIRE(g);
  const std::vector<Vec3> samples = sampleGraph(m, 801);
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);

  std::vector<Vec2> bases = frontPoints;
  for (int k = 0; k < 10; ++k) bases.emplace_back(sym(rng), sym(rng));
  const double size = 2.0;
  for (const Vec2& b : bases) {
    const SurfacePoint base = g->evaluate(b);
    for (const double t : kOffsets) checkGraphPoint(m, samples, base.x + t * size * base.n);
    // Just above, a typical remesher query: the exact answer is the base itself.
    checkGraphPoint(m, samples, base.x + 1e-6 * base.n);
  }
  for (const Vec2& b : symmetric) {
    const SurfacePoint base = g->evaluate(b);
    for (const double t : kOffsets) checkGraphPoint(m, samples, base.x + t * size * base.n, false);
  }
  // Far above and below, beside the square, and near its corners.
  for (int k = 0; k < 20; ++k) {
    const double x = sym(rng), y = sym(rng);
    checkGraphPoint(m, samples, Vec3(x, y, m.height(x, y) + 1.0));
    checkGraphPoint(m, samples, Vec3(x, y, m.height(x, y) - 1.0));
    checkGraphPoint(m, samples, Vec3(2 * x, 2 * y, 3 * sym(rng)));
  }
  for (const Vec3& p :
       {Vec3(1.2, 1.1, 0.5), Vec3(-1.5, 1.2, -2.0), Vec3(-1.01, -1.01, 0.0), Vec3(0.1, 0.2, 50.0)})
    checkGraphPoint(m, samples, p);
}

}  // namespace

TEST_CASE("analytic: names and errors") {
  CHECK(analyticModelNames() ==
        std::vector<std::string>{"f1", "f2", "f3", "f4", "sphere", "torus"});
  for (const std::string& n : analyticModelNames()) {
    const AnalyticModel m = makeAnalyticModel(n);
    CHECK(m.name == n);
    CHECK(m.surface);
    CHECK(m.closed == bool(m.implicit));
    CHECK(m.closed != bool(m.height));
    CHECK(m.curves.size() == (m.closed ? 0u : 4u));
    CHECK(m.corners.size() == (m.closed ? 0u : 4u));
  }
  try {
    makeAnalyticModel("f5");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) ==
          "unknown surface 'f5' (expected one of f1, f2, f3, f4, sphere, torus)");
  }
}

TEST_CASE("analytic: bounding boxes") {
  const auto box = [](const char* n) { return makeAnalyticModel(n).surface->boundingBox(); };
  CHECK(box("f1").min == Vec3(-0.8, -0.8, -0.4));
  CHECK(box("f1").max == Vec3(0.8, 0.8, 0.4));
  CHECK(box("sphere").max == Vec3(1, 1, 1));
  CHECK(box("torus").max == Vec3(1.3, 1.3, 0.3));
  CHECK(box("torus").min == Vec3(-1.3, -1.3, -0.3));
  CHECK(box("f2").min.z() == doctest::Approx(-1.0).epsilon(1e-14));
  CHECK(box("f2").max.z() == doctest::Approx(1.0).epsilon(1e-14));
  // f3's extremes, by hand: max 2 tanh(15) at (0.75, 1), min -2 tanh(5) at (-0.25, -1).
  CHECK(std::abs(box("f3").max.z() - 2 * std::tanh(15.0)) <= 1e-14);
  CHECK(std::abs(box("f3").min.z() + 2 * std::tanh(5.0)) <= 1e-14);
  // f4: max tanh(20) + tanh(30) at (-1, 1) and min the opposite at (1, -1).
  CHECK(std::abs(box("f4").max.z() - (std::tanh(20.0) + std::tanh(30.0))) <= 1e-14);
  CHECK(std::abs(box("f4").min.z() + (std::tanh(20.0) + std::tanh(30.0))) <= 1e-14);
  for (const char* n : {"f2", "f3", "f4"}) {
    const AnalyticModel m = makeAnalyticModel(n);
    const BoundingBox b = m.surface->boundingBox();
    CHECK(b.min.head<2>() == Vec2(-1, -1));
    CHECK(b.max.head<2>() == Vec2(1, 1));
    for (const Vec3& s : sampleGraph(m, 401)) {
      CHECK(s.z() >= b.min.z() - 1e-15);
      CHECK(s.z() <= b.max.z() + 1e-15);
    }
  }
}

TEST_CASE("analytic: closed surfaces project exactly") {
  checkClosedModel("f1", 600, 300, false);
  checkClosedModel("sphere", 600, 300, false);
  checkClosedModel("torus", 600, 200, true);
}

TEST_CASE("analytic: ellipsoid edge cases") {
  const AnalyticModel m = makeAnalyticModel("f1");
  const Surface& s = *m.surface;
  const auto at = [&](const Vec3& p) { return s.closestPoint(p, nullptr); };
  // Poles, from outside, on the surface and inside.
  for (const double z : {5.0, 0.4, 0.3, 1e-9}) {
    CAPTURE(z);
    for (const double sign : {1.0, -1.0}) {
      const SurfacePoint q = at(Vec3(0, 0, sign * z));
      CHECK((q.x - Vec3(0, 0, sign * 0.4)).norm() <= 1e-15);
      CHECK((q.n - Vec3(0, 0, sign)).norm() <= 1e-15);
    }
  }
  // The centre: both poles are closest, at distance c.
  CHECK(std::abs(at(Vec3::Zero()).x.norm() - 0.4) <= 1e-15);
  CHECK(std::abs(std::abs(at(Vec3::Zero()).x.z()) - 0.4) <= 1e-15);
  // Equatorial plane: beyond the evolute cusp (r >= (a^2 - c^2)/a = 0.6) the equator,
  // inside it the closest point leaves the plane.
  CHECK((at(Vec3(1, 0, 0)).x - Vec3(0.8, 0, 0)).norm() <= 1e-15);
  CHECK((at(Vec3(0, -0.7, 0)).x - Vec3(0, -0.8, 0)).norm() <= 1e-15);
  const SurfacePoint q = at(Vec3(0.5, 0, 0));
  CHECK(q.x.x() == doctest::Approx(0.64 * 0.5 / 0.48).epsilon(1e-14));
  CHECK(std::abs(m.implicit(q.x)) <= 1e-15);
  // Just off the plane gives the continuous limit.
  CHECK((at(Vec3(0.5, 0, 1e-12)).x - q.x).norm() <= 1e-10);
  // On the equator and on the surface: fixed points.
  for (const Vec3& p :
       {Vec3(0.8, 0, 0), Vec3(0, 0.8, 0), Vec3(0.3, 0.4, 0.4 * std::sqrt(0.609375))})
    CHECK((at(p).x - p).norm() <= 1e-15);
  // The axis keeps the hint's azimuth.
  const Vec2 hint(1.0, 0.5);
  CHECK(s.closestPoint(Vec3(0, 0, 2), &hint).uv[0] == 1.0);
  // 2D solver, prolate order (major axis along y, point inside the cusp) and far points.
  const Vec2 e = closestPointOnEllipse(0.4, 0.8, 0.0, 0.5);
  const double ey = 0.64 * 0.5 / 0.48;
  CHECK(std::abs(e[1] - ey) <= 1e-15);
  CHECK(std::abs(e[0] - 0.4 * std::sqrt(1 - (ey / 0.8) * (ey / 0.8))) <= 1e-15);
  const Vec2 far = closestPointOnEllipse(0.8, 0.4, 1e8, 1e8);
  CHECK(std::abs((far[0] / 0.8) * (far[0] / 0.8) + (far[1] / 0.4) * (far[1] / 0.4) - 1) <= 1e-15);
  // Far along the diagonal the normal at the answer points back at the point.
  const Vec2 nrm = Vec2(far[0] / 0.64, far[1] / 0.16).normalized();
  const Vec2 r = (Vec2(1e8, 1e8) - far).normalized();
  CHECK(std::abs(nrm[0] * r[1] - nrm[1] * r[0]) <= 1e-15);
}

TEST_CASE("analytic: torus and sphere edge cases") {
  const AnalyticModel t = makeAnalyticModel("torus");
  for (const double z : {0.0, 0.5, -3.0}) {
    CAPTURE(z);
    const SurfacePoint q = t.surface->closestPoint(Vec3(0, 0, z), nullptr);
    CHECK(std::abs(t.implicit(q.x)) <= 1e-15);
    CHECK(std::abs((q.x - Vec3(0, 0, z)).norm() - (std::hypot(1.0, z) - 0.3)) <= 1e-15);
    const Vec2 hint(2.0, 0.0);
    const SurfacePoint h = t.surface->closestPoint(Vec3(0, 0, z), &hint);
    CHECK(h.uv[0] == 2.0);
    CHECK(std::abs((h.x - Vec3(0, 0, z)).norm() - (std::hypot(1.0, z) - 0.3)) <= 1e-15);
  }
  // On the centre circle every tube point is closest.
  const SurfacePoint c = t.surface->closestPoint(Vec3(0, 1, 0), nullptr);
  CHECK(std::abs((c.x - Vec3(0, 1, 0)).norm() - 0.3) <= 1e-15);
  const AnalyticModel s = makeAnalyticModel("sphere");
  const Vec2 hint(0.3, 1.0);
  const SurfacePoint o = s.surface->closestPoint(Vec3::Zero(), &hint);
  CHECK(std::abs(o.x.norm() - 1.0) <= 1e-15);
  CHECK((o.uv - hint).norm() == 0.0);
}

TEST_CASE("analytic: periodic blends stay on the short side") {
  for (const char* n : {"f1", "sphere", "torus"}) {
    const AnalyticModel m = makeAnalyticModel(n);
    const Vec2 a(kPi - 0.1, 1.0), b(-kPi + 0.1, 1.2);
    const Vec2 mid = m.surface->blendParameters(a, b, 0.5);
    CHECK(std::abs(std::remainder(mid[0] - kPi, 2 * kPi)) <= 1e-14);
    CHECK(mid[1] == doctest::Approx(1.1));
  }
  const AnalyticModel t = makeAnalyticModel("torus");
  const Vec2 mid = t.surface->blendParameters(Vec2(0, 0.2), Vec2(0, 2 * kPi - 0.2), 0.5);
  CHECK(std::abs(std::remainder(mid[1], 2 * kPi)) <= 1e-14);
  const AnalyticModel f = makeAnalyticModel("f2");
  CHECK(f.surface->blendParameters(Vec2(-1, 0), Vec2(1, 1), 0.25).isApprox(Vec2(-0.5, 0.25)));
}

TEST_CASE("analytic: f2 projects exactly") {
  checkGraphModel("f2", {Vec2(0.45, 0.52), Vec2(-0.5, 0.61)}, {Vec2(0.5, 0.5), Vec2(-0.5, 0.5)});
}

TEST_CASE("analytic: an interior optimum next to a border optimum") {
  // p beyond y = 1 with a border KKT point at distance 0.3000009 and the true,
  // interior answer at 0.3 only 0.005 away: inside one sampling cell.
  const AnalyticModel m = makeAnalyticModel("f2");
  const Vec3 p(0.12803472304502625, 1.2329481548521286, 0.18903895406297069);
  const Vec2 onBorder(0.0, 1.0);
  for (const Vec2* hint : {static_cast<const Vec2*>(nullptr), &onBorder}) {
    const SurfacePoint q = m.surface->closestPoint(p, hint);
    CHECK((q.x - p).norm() <= 0.3 + 1e-15);
    CHECK(q.x.y() < 1.0);
  }
}

TEST_CASE("analytic: f3 projects exactly, also on the fronts") {
  std::vector<Vec2> fronts;
  // Front x = 0 and front x - y = 0.5, their knees, and where they cross.
  for (const double u : {-0.9, -0.5, 0.2, 0.8})
    for (const double w : {-0.06, -0.02, 0.0, 0.013, 0.04}) {
      fronts.emplace_back(w, u);
      fronts.emplace_back(0.5 + u + w, u);
    }
  fronts.emplace_back(0.0, -0.5);
  fronts.emplace_back(0.01, -0.49);
  checkGraphModel("f3", fronts);
}

TEST_CASE("analytic: f4 projects exactly, also on the fronts") {
  std::vector<Vec2> fronts;
  for (const double u : {-0.9, -0.3, 0.4, 0.8})
    for (const double w : {-0.06, -0.02, 0.0, 0.013, 0.04}) {
      fronts.emplace_back(u, w);
      fronts.emplace_back(u, u - 0.5 + w);
    }
  fronts.emplace_back(0.5, 0.0);
  checkGraphModel("f4", fronts);
}

TEST_CASE("analytic: hinted projections near the surface agree with the global search") {
  // Many remesher-like queries: midpoints of short chords, hint = mean parameter.
  for (const char* n : {"f2", "f3", "f4"}) {
    CAPTURE(n);
    const AnalyticModel m = makeAnalyticModel(n);
    const auto& g = dynamic_cast<const GraphSurface&>(*m.surface);
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    int mismatches = 0;
    for (int k = 0; k < 3000; ++k) {
      // Bias half of the chords towards the fronts.
      Vec2 a(sym(rng), sym(rng));
      if (k % 2 && n != std::string("f2")) a[n == std::string("f3") ? 0 : 1] *= 0.05;
      const Vec2 b = (a + 0.05 * Vec2(sym(rng), sym(rng))).cwiseMax(-1.0).cwiseMin(1.0);
      const Vec3 p =
          0.5 * (g.evaluate(a).x + g.evaluate(b).x) + 1e-3 * Vec3(sym(rng), sym(rng), sym(rng));
      const Vec2 hint = 0.5 * (a + b);
      const SurfacePoint h = g.closestPoint(p, &hint), q = g.closestPoint(p, nullptr);
      if (std::abs((h.x - p).norm() - (q.x - p).norm()) > 1e-12 || (h.x - q.x).norm() > 1e-9)
        ++mismatches;
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("analytic: border curves and corners") {
  for (const char* n : {"f2", "f3", "f4"}) {
    CAPTURE(n);
    const AnalyticModel m = makeAnalyticModel(n);
    const Vec2 corner[4] = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};
    for (int k = 0; k < 4; ++k) {
      CAPTURE(k);
      const Curve& c = *m.curves[k];
      CHECK(m.corners[k] == Vec3(corner[k][0], corner[k][1], m.height(corner[k][0], corner[k][1])));
      CHECK((c.evaluate(c.firstParameter()).x - m.corners[k]).norm() <= 1e-15);
      CHECK((c.evaluate(c.lastParameter()).x - m.corners[(k + 1) % 4]).norm() <= 1e-15);
      // Counter-clockwise seen from +z: the interior is on the left of the tangent.
      const CurvePoint mid = c.evaluate(0.3);
      const Vec2 left(-mid.tangent.y(), mid.tangent.x());
      CHECK((mid.x.head<2>() + 0.1 * left.normalized()).cwiseAbs().maxCoeff() < 1.0);
    }
  }
}

TEST_CASE("analytic: border curves project exactly") {
  for (const char* n : {"f2", "f3", "f4"}) {
    CAPTURE(n);
    const AnalyticModel m = makeAnalyticModel(n);
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    for (int k = 0; k < 4; ++k) {
      CAPTURE(k);
      const Curve& c = *m.curves[k];
      std::vector<Vec3> samples;
      for (int i = 0; i <= 20000; ++i) samples.push_back(c.evaluate(-1.0 + i / 10000.0).x);
      std::vector<Vec3> points;
      // Includes the fronts crossing the borders (t near 0 and near +-0.5).
      std::vector<double> ts = {-0.5, -0.02, 0.0, 0.01, 0.5, 0.98, -1.0, 1.0};
      for (int i = 0; i < 8; ++i) ts.push_back(sym(rng));
      for (const double t : ts) {
        const CurvePoint b = c.evaluate(t);
        Vec3 perp = b.tangent.unitOrthogonal();
        const Vec3 other = b.tangent.cross(perp);
        const double ang = kPi * sym(rng);
        perp = std::cos(ang) * perp + std::sin(ang) * other;
        for (const double o : kOffsets) points.push_back(b.x + 2.0 * o * perp);
      }
      for (int i = 0; i < 20; ++i) points.emplace_back(2 * sym(rng), 2 * sym(rng), 3 * sym(rng));
      for (const Vec3& p : points) {
        CAPTURE(p.transpose());
        const CurvePoint q = c.closestPoint(p, nullptr);
        CHECK(q.t >= -1.0);
        CHECK(q.t <= 1.0);
        CHECK((c.evaluate(q.t).x - q.x).norm() <= 1e-15);
        CHECK(std::abs(q.tangent.norm() - 1.0) <= 1e-14);
        const double h = 1e-6, tt = std::clamp(q.t, -1 + h, 1 - h);
        const Vec3 fd = (c.evaluate(tt + h).x - c.evaluate(tt - h).x).normalized();
        if (tt == q.t) CHECK((fd - q.tangent).norm() <= 1e-6);
        const double g = (q.x - p).dot(q.tangent);
        const double tol = 1e-12 * std::max(1.0, p.norm());
        if (q.t == 1.0)
          CHECK(g <= tol);
        else if (q.t == -1.0)
          CHECK(g >= -tol);
        else
          CHECK(std::abs(g) <= tol);
        const double d = (q.x - p).norm();
        CHECK(bruteDistance(samples, p) >= d - 1e-12);
        for (const double hint : {q.t, q.t + 0.02, -q.t}) {
          const CurvePoint r = c.closestPoint(p, &hint);
          CHECK(std::abs((r.x - p).norm() - d) <= 1e-12);
          CHECK((r.x - q.x).norm() <= 1e-9);
        }
      }
    }
  }
}
