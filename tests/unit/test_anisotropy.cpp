// Anisotropy where the paper says it is (issue 2, item 7). A triangle's stretch is
// sqrt(lambda_max / lambda_min) of its in-plane second-moment tensor
// (triangleStretch(a, b, c).ratio) and its direction the tensor's main axis (.axis).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "AnalyticRunCache.hpp"
#include "metric/Metric6D.hpp"
#include "report/MeshQuality.hpp"

using namespace remesh6d;
using remesh6d::testing::cachedRun;
using remesh6d::testing::CachedRun;
using Index = TriMesh::Index;

namespace {

struct RegionStats {
  long count = 0;
  double meanStretch = 0.0;
  double meanAngleDeg = 0.0;    // mean angle between the main axis and the direction
  double fractionWithin = 0.0;  // fraction of them with that angle <= 20 degrees
};

// Triangles whose centroid satisfies `inside`; `direction(centroid)` (unit, may be
// null) is the expected main axis, compared up to sign.
RegionStats region(const CachedRun& run, const std::function<bool(const Vec3&)>& inside,
                   const std::function<Vec3(const Vec3&)>& direction = nullptr) {
  const TriMesh& m = run.result.mesh;
  RegionStats r;
  long within = 0;
  for (Index f = 0; f < m.faceSlots(); ++f) {
    if (!m.faceAlive(f)) continue;
    const Vec3 c = m.centroid(f);
    if (!inside(c)) continue;
    const auto t = m.faceVertices(f);
    const Stretch s = triangleStretch(m.position(t[0]), m.position(t[1]), m.position(t[2]));
    ++r.count;
    r.meanStretch += s.ratio;
    if (direction) {
      const double cosine = std::min(1.0, std::abs(s.axis.dot(direction(c))));
      const double angle = std::acos(cosine) / kDegree;
      r.meanAngleDeg += angle;
      if (angle <= 20.0) ++within;
    }
  }
  if (r.count > 0) {
    r.meanStretch /= double(r.count);
    r.meanAngleDeg /= double(r.count);
    r.fractionWithin = double(within) / double(r.count);
  }
  return r;
}

bool rim(const Vec3& c) {
  return std::abs(c.z()) < 0.1;
}
bool top(const Vec3& c) {
  return c.z() > 0.35;
}
Vec3 rimDirection(const Vec3& c) {
  return Vec3(-c.y(), c.x(), 0.0).normalized();
}
// f3's front x = 0, away from its other front x - y = 0.5.
bool f3Front(const Vec3& c) {
  return std::abs(c.x()) < 0.02 && c.y() > 0.2;
}

// Along y, seen in the tangent plane at the centroid's surface point.
std::function<Vec3(const Vec3&)> yInTangentPlane(const Surface& surface) {
  return [&surface](const Vec3& c) {
    const Vec3 n = surface.closestPoint(c, nullptr).n;
    const Vec3 y = Vec3::UnitY();
    return Vec3(y - y.dot(n) * n).normalized();
  };
}

}  // namespace

TEST_CASE("anisotropy: f1 at s = 1 is stretched along the rim, isotropic on the top") {
  const CachedRun& run = cachedRun("f1", 1.0, 8000);
  const RegionStats r = region(run, rim, rimDirection);
  const RegionStats t = region(run, top);
  MESSAGE("f1 s=1 (" << run.result.mesh.numFaces() << " triangles): rim |z| < 0.1: " << r.count
                     << " triangles, mean stretch " << r.meanStretch
                     << ", mean axis angle to the rim " << r.meanAngleDeg << " deg, "
                     << 100.0 * r.fractionWithin << "% within 20 deg; top z > 0.35: " << t.count
                     << " triangles, mean stretch " << t.meanStretch);
  REQUIRE(r.count > 0);
  REQUIRE(t.count > 0);
  CHECK(r.meanStretch >= 2.5);
  CHECK(r.meanAngleDeg <= 20.0);
  CHECK(t.meanStretch <= 1.6);
}

// The middle of the front's wall, |x| < 0.02. There tanh(20 x) has its inflection
// (f'' = 0 at x = 0, curvature < 0.06 for |x| < 0.02): the wall is nearly a steep
// plane, the 6D metric is isotropic there, and so must the triangles be (the same
// bound as for s = 0 below). The stretch along y sits on the front's two bends
// (curvature up to ~14.5 near |x| = 0.12), tested next. (Until session 3 this case
// asserted an axis along y here too, marked may_fail: the metric does not ask it.)
TEST_CASE("anisotropy: f3 at s = 1 is isotropic at the inflection of the front x = 0") {
  const CachedRun& run = cachedRun("f3", 1.0, 5000);
  const RegionStats r = region(run, f3Front, yInTangentPlane(*run.model.surface));
  MESSAGE("f3 s=1 (" << run.result.mesh.numFaces() << " triangles): front |x| < 0.02, y > 0.2: "
                     << r.count << " triangles, mean stretch " << r.meanStretch
                     << ", mean axis angle to y (in the tangent plane) " << r.meanAngleDeg
                     << " deg, " << 100.0 * r.fractionWithin << "% within 20 deg");
  // Where across the front the stretch is (information only).
  const double bands[] = {0.0, 0.02, 0.05, 0.08, 0.11, 0.14, 0.2, 0.3};
  for (int k = 0; k + 1 < 8; ++k) {
    const double lo = bands[k], hi = bands[k + 1];
    const RegionStats b = region(
        run,
        [lo, hi](const Vec3& c) {
          return std::abs(c.x()) >= lo && std::abs(c.x()) < hi && c.y() > 0.2;
        },
        yInTangentPlane(*run.model.surface));
    MESSAGE("f3 s=1, " << lo << " <= |x| < " << hi << ", y > 0.2: " << b.count
                       << " triangles, mean stretch " << b.meanStretch << ", mean angle to y "
                       << b.meanAngleDeg << " deg, " << 100.0 * b.fractionWithin
                       << "% within 20 deg");
  }
  REQUIRE(r.count > 0);
  CHECK(r.meanStretch <= 1.6);
}

// The front x = 0 of f3 across its whole transition, where its curvature is: its two
// bends 0.05 <= |x| < 0.2 (away from the other front, y > 0.2).
bool f3FrontBends(const Vec3& c) {
  return std::abs(c.x()) >= 0.05 && std::abs(c.x()) < 0.2 && c.y() > 0.2;
}

TEST_CASE("anisotropy: f3 at s = 1 is stretched along y on the bends of the front x = 0") {
  const CachedRun& run = cachedRun("f3", 1.0, 5000);
  const RegionStats r = region(run, f3FrontBends, yInTangentPlane(*run.model.surface));
  MESSAGE("f3 s=1: front bends 0.05 <= |x| < 0.2, y > 0.2: "
          << r.count << " triangles, mean stretch " << r.meanStretch
          << ", mean axis angle to y (in the tangent plane) " << r.meanAngleDeg << " deg, "
          << 100.0 * r.fractionWithin << "% within 20 deg");
  REQUIRE(r.count > 0);
  CHECK(r.meanAngleDeg < 20.0);
  CHECK(r.meanStretch >= 2.5);  // the f1 rim's bound; not from the issue
}

TEST_CASE("anisotropy: s = 0 is isotropic everywhere") {
  const CachedRun& f1 = cachedRun("f1", 0.0, 8000);
  const CachedRun& f3 = cachedRun("f3", 0.0, 5000);
  const RegionStats r = region(f1, rim), t = region(f1, top), front = region(f3, f3Front),
                    bends = region(f3, f3FrontBends);
  MESSAGE("s=0: f1 (" << f1.result.mesh.numFaces() << " triangles) rim " << r.count
                      << " triangles mean stretch " << r.meanStretch << ", top " << t.count
                      << " triangles mean stretch " << t.meanStretch << "; f3 ("
                      << f3.result.mesh.numFaces() << " triangles) front " << front.count
                      << " triangles mean stretch " << front.meanStretch << ", front bends "
                      << bends.count << " triangles mean stretch " << bends.meanStretch);
  REQUIRE(r.count > 0);
  REQUIRE(t.count > 0);
  REQUIRE(front.count > 0);
  CHECK(r.meanStretch <= 1.6);
  CHECK(t.meanStretch <= 1.6);
  REQUIRE(bends.count > 0);
  CHECK(front.meanStretch <= 1.6);
  CHECK(bends.meanStretch <= 1.6);
}

namespace {

double area3(const TriMesh& m, Index f) {
  const auto t = m.faceVertices(f);
  return 0.5 *
         (m.position(t[1]) - m.position(t[0])).cross(m.position(t[2]) - m.position(t[0])).norm();
}

bool containsXY(const TriMesh& m, Index f, const Vec2& p) {
  const auto t = m.faceVertices(f);
  const Vec2 a = m.position(t[0]).head<2>(), b = m.position(t[1]).head<2>(),
             c = m.position(t[2]).head<2>();
  auto side = [](const Vec2& u, const Vec2& v, const Vec2& w) {
    return (v - u).x() * (w - u).y() - (v - u).y() * (w - u).x();
  };
  return side(a, b, p) >= 0 && side(b, c, p) >= 0 && side(c, a, p) >= 0;
}

// Size of the triangles in the flat region [-0.6, -0.4] x [0.4, 0.6] of f4: the mean
// 3D area of the distinct triangles that hold one of 5 x 5 sample points of the
// region (f4 is a graph, so the xy projection locates them), robust also when the
// mesh is so coarse that a single triangle covers the region.
struct FlatRegion {
  long sampled = 0;
  double meanArea = 0.0;
  long centroids = 0;  // triangles whose centroid is in the region, and their mean area
  double centroidMeanArea = 0.0;
};

FlatRegion flatRegion(const TriMesh& m) {
  FlatRegion r;
  std::set<Index> hit;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const Vec2 p(-0.6 + 0.05 * i, 0.4 + 0.05 * j);
      for (Index f = 0; f < m.faceSlots(); ++f)
        if (m.faceAlive(f) && containsXY(m, f, p)) {
          hit.insert(f);
          break;
        }
    }
  for (Index f : hit) r.meanArea += area3(m, f);
  r.sampled = static_cast<long>(hit.size());
  if (r.sampled > 0) r.meanArea /= double(r.sampled);
  for (Index f = 0; f < m.faceSlots(); ++f) {
    if (!m.faceAlive(f)) continue;
    const Vec3 c = m.centroid(f);
    if (c.x() >= -0.6 && c.x() <= -0.4 && c.y() >= 0.4 && c.y() <= 0.6) {
      ++r.centroids;
      r.centroidMeanArea += area3(m, f);
    }
  }
  if (r.centroids > 0) r.centroidMeanArea /= double(r.centroids);
  return r;
}

}  // namespace

TEST_CASE("anisotropy: f4 at one L: more triangles with s, same size in the flat region") {
  // f4 = tanh(20 y) - tanh(20 (x - y) - 10) is flat around (-0.5, 0.5): there
  // 20 y >= 8 and 20 (x - y) - 10 <= -26, so |grad f4| <= 40 sech^2(8) < 2e-5.
  const AnalyticModel f4 = makeAnalyticModel("f4");
  double steepest = 0.0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double x = -0.6 + 0.01 * i, y = 0.4 + 0.01 * j;
      const Vec3 n = f4.surface->closestPoint(Vec3(x, y, f4.height(x, y)), nullptr).n;
      steepest = std::max(steepest, std::acos(std::min(1.0, std::abs(n.z()))));
    }
  MESSAGE("f4 flat region: largest normal tilt " << steepest / kDegree << " deg");
  CHECK(steepest < 1e-4);

  const double s[4] = {0.1, 1.0, 5.0, 25.0};
  long count[4];
  FlatRegion flat[4];
  for (int k = 0; k < 4; ++k) {
    const CachedRun& run = cachedRun("f4", s[k], 0, 0.5);
    count[k] = run.result.mesh.numFaces();
    flat[k] = flatRegion(run.result.mesh);
    MESSAGE("f4 L=0.5 s=" << s[k] << ": " << count[k] << " triangles; flat region: "
                          << flat[k].sampled << " triangles hold the samples, mean area "
                          << flat[k].meanArea << "; " << flat[k].centroids
                          << " centroids inside, mean area " << flat[k].centroidMeanArea);
  }
  for (int k = 0; k + 1 < 4; ++k) CHECK(count[k] < count[k + 1]);
  REQUIRE(flat[0].sampled > 0);
  REQUIRE(flat[3].sampled > 0);
  const double ratio = flat[3].meanArea / flat[0].meanArea;
  MESSAGE("flat-region mean area s=25 / s=0.1: " << ratio);
  CHECK(ratio <= 1.5);
  CHECK(ratio >= 1.0 / 1.5);
}
