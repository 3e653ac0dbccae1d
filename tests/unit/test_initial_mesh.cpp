#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include "initial/InitialMesh.hpp"

using namespace remesh6d;

namespace {

using Implicit = std::function<double(const Vec3&)>;

struct Topology {
  bool closedOriented = true;  // every edge used exactly once in each direction
  bool vertexManifold = true;  // the star of every used vertex is one disk
  bool noRepeatedIndex = true;
  int vertices = 0;  // vertices referenced by at least one triangle
  int edges = 0;
  int faces = 0;
  int boundaryEdges = 0;  // undirected edges with one triangle only
  int euler() const { return vertices - edges + faces; }
};

Topology analyse(const TriangleSoup& soup) {
  Topology t;
  std::map<std::pair<int, int>, int> directed;
  std::map<int, std::map<int, int>> linkNext;  // per vertex: next link vertex
  std::set<int> used;
  for (const auto& tri : soup.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) t.noRepeatedIndex = false;
    for (int e = 0; e < 3; ++e) {
      const int a = tri[e], b = tri[(e + 1) % 3], c = tri[(e + 2) % 3];
      ++directed[{a, b}];
      used.insert(a);
      if (!linkNext[a].emplace(b, c).second) t.vertexManifold = false;
    }
  }
  std::set<std::pair<int, int>> undirected;
  for (const auto& [e, count] : directed) {
    undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    if (count != 1) t.closedOriented = false;
    const auto opposite = directed.find({e.second, e.first});
    if (opposite == directed.end()) {
      t.closedOriented = false;
      ++t.boundaryEdges;
    } else if (opposite->second != 1) {
      t.closedOriented = false;
    }
  }
  // A closed vertex star is one cycle of its link: following `next` from any
  // link vertex must come back after visiting all of them.
  for (const auto& [v, next] : linkNext) {
    int start = next.begin()->first, current = start, steps = 0;
    do {
      const auto it = next.find(current);
      if (it == next.end()) break;
      current = it->second;
      ++steps;
    } while (current != start && steps <= static_cast<int>(next.size()));
    if (current != start || steps != static_cast<int>(next.size())) t.vertexManifold = false;
  }
  t.vertices = static_cast<int>(used.size());
  t.edges = static_cast<int>(undirected.size());
  t.faces = static_cast<int>(soup.triangles.size());
  return t;
}

Vec3 triangleNormal(const TriangleSoup& soup, const std::array<int, 3>& tri) {
  const Vec3& a = soup.points[tri[0]];
  return (soup.points[tri[1]] - a).cross(soup.points[tri[2]] - a);
}

double signedVolume(const TriangleSoup& soup) {
  double v = 0.0;
  for (const auto& tri : soup.triangles)
    v += soup.points[tri[0]].dot(soup.points[tri[1]].cross(soup.points[tri[2]]));
  return v / 6.0;
}

Vec3 gradient(const Implicit& f, const Vec3& p) {
  const double h = 1e-6;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 e = Vec3::Zero();
    e[a] = h;
    g[a] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g;
}

int inwardTriangles(const TriangleSoup& soup, const Implicit& f) {
  int bad = 0;
  for (const auto& tri : soup.triangles) {
    const Vec3 centroid = (soup.points[tri[0]] + soup.points[tri[1]] + soup.points[tri[2]]) / 3.0;
    if (!(triangleNormal(soup, tri).dot(gradient(f, centroid)) > 0.0)) ++bad;
  }
  return bad;
}

int zeroAreaTriangles(const TriangleSoup& soup) {
  int bad = 0;
  for (const auto& tri : soup.triangles)
    if (!(triangleNormal(soup, tri).norm() > 0.0)) ++bad;
  return bad;
}

// Upper bound of the grid step: the generator enlarges the box by a small margin.
double maxCellSize(const BoundingBox& box, int cells) {
  return 1.2 * box.size().maxCoeff() / cells;
}

struct Case {
  const char* name;
  Implicit f;
  std::function<double(const Vec3&)> distance;  // to the exact surface
  BoundingBox box;
  double volume;
  int euler;
};

BoundingBox makeBox(const Vec3& lo, const Vec3& hi) {
  BoundingBox b;
  b.min = lo;
  b.max = hi;
  return b;
}

Case ellipsoidCase() {
  const Vec3 r(0.8, 0.8, 0.4);
  Implicit f = [r](const Vec3& p) { return p.cwiseQuotient(r).squaredNorm() - 1.0; };
  // First-order distance |f| / |grad f|: accurate enough for a one-cell bound.
  auto d = [f](const Vec3& p) { return std::abs(f(p)) / gradient(f, p).norm(); };
  return {"ellipsoid", f, d, makeBox(-r, r), 4.0 / 3.0 * M_PI * r.prod(), 2};
}

Case sphereCase() {
  Implicit f = [](const Vec3& p) { return p.squaredNorm() - 1.0; };
  auto d = [](const Vec3& p) { return std::abs(p.norm() - 1.0); };
  return {"sphere", f, d, makeBox(Vec3::Constant(-1), Vec3::Constant(1)), 4.0 / 3.0 * M_PI, 2};
}

Case torusCase() {
  const double R = 1.0, r = 0.3;
  Implicit f = [=](const Vec3& p) {
    const double rho = std::hypot(p.x(), p.y()) - R;
    return rho * rho + p.z() * p.z() - r * r;
  };
  auto d = [=](const Vec3& p) {
    return std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r);
  };
  return {"torus",
          f,
          d,
          makeBox(Vec3(-R - r, -R - r, -r), Vec3(R + r, R + r, r)),
          2.0 * M_PI * M_PI * R * r * r,
          0};
}

void checkMarching(const Case& c, int cells, double volumeTolerance) {
  CAPTURE(c.name);
  CAPTURE(cells);
  const TriangleSoup soup = marchingTetrahedra(c.f, c.box, cells);
  REQUIRE(!soup.triangles.empty());
  const Topology t = analyse(soup);
  CHECK(t.noRepeatedIndex);
  CHECK(t.closedOriented);
  CHECK(t.vertexManifold);
  CHECK(t.vertices == static_cast<int>(soup.points.size()));  // no unused points
  CHECK(t.euler() == c.euler);
  CHECK(inwardTriangles(soup, c.f) == 0);
  CHECK(zeroAreaTriangles(soup) == 0);
  const double volume = signedVolume(soup);
  CHECK(volume > 0.0);
  CHECK(std::abs(volume - c.volume) <= volumeTolerance * c.volume);
  double worst = 0.0;
  for (const Vec3& p : soup.points) worst = std::max(worst, c.distance(p));
  CHECK(worst <= maxCellSize(c.box, cells));
}

}  // namespace

TEST_CASE("initial mesh: marching tetrahedra on an ellipsoid") {
  const Case c = ellipsoidCase();
  checkMarching(c, 8, 0.25);
  checkMarching(c, 12, 0.15);
  checkMarching(c, 20, 0.06);
  checkMarching(c, 60, 0.02);
}

TEST_CASE("initial mesh: marching tetrahedra on the unit sphere") {
  const Case c = sphereCase();
  checkMarching(c, 8, 0.2);
  checkMarching(c, 16, 0.06);
  checkMarching(c, 50, 0.02);
}

TEST_CASE("initial mesh: marching tetrahedra on a torus") {
  const Case c = torusCase();
  checkMarching(c, 24, 0.15);
  checkMarching(c, 64, 0.03);
}

TEST_CASE("initial mesh: marching tetrahedra with exact zeros on grid nodes") {
  // A thick band of exactly-zero values around a cube: the tie-break must still
  // give a closed manifold with no zero-area triangle.
  Implicit f = [](const Vec3& p) {
    const double m = p.cwiseAbs().maxCoeff();
    return m < 0.35 ? -1.0 : (m < 0.7 ? 0.0 : 1.0);
  };
  for (int cells : {5, 10, 17}) {
    CAPTURE(cells);
    const TriangleSoup soup =
        marchingTetrahedra(f, makeBox(Vec3::Constant(-1), Vec3::Constant(1)), cells);
    REQUIRE(!soup.triangles.empty());
    const Topology t = analyse(soup);
    CHECK(t.noRepeatedIndex);
    CHECK(t.closedOriented);
    CHECK(t.vertexManifold);
    CHECK(t.euler() == 2);
    CHECK(zeroAreaTriangles(soup) == 0);
    CHECK(signedVolume(soup) > 0.0);
  }
}

TEST_CASE("initial mesh: marching tetrahedra on a surface touching the box") {
  // The box is the surface's exact bounding box; the margin must keep it closed.
  Implicit f = [](const Vec3& p) { return p.cwiseAbs().maxCoeff() - 0.5; };
  const TriangleSoup soup =
      marchingTetrahedra(f, makeBox(Vec3::Constant(-0.5), Vec3::Constant(0.5)), 7);
  const Topology t = analyse(soup);
  CHECK(t.closedOriented);
  CHECK(t.euler() == 2);
  CHECK(signedVolume(soup) > 0.0);
}

TEST_CASE("initial mesh: grid over the square") {
  auto height = [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y) + x * x; };
  for (int n : {1, 2, 5, 16}) {
    CAPTURE(n);
    const TriangleSoup soup = gridOverSquare(height, n);
    CHECK(soup.points.size() == static_cast<size_t>((n + 1) * (n + 1)));
    CHECK(soup.triangles.size() == static_cast<size_t>(2 * n * n));
    const Topology t = analyse(soup);
    CHECK(t.noRepeatedIndex);
    CHECK(t.boundaryEdges == 4 * n);
    CHECK(t.euler() == 1);  // a disk
    for (const auto& tri : soup.triangles) CHECK(triangleNormal(soup, tri).z() > 0.0);
    // Vertex (i, j) has index j * (n + 1) + i and lies on the height field.
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const Vec3& p = soup.points[j * (n + 1) + i];
        CHECK(p.x() == doctest::Approx(-1.0 + 2.0 * i / n));
        CHECK(p.y() == doctest::Approx(-1.0 + 2.0 * j / n));
        CHECK(p.z() == doctest::Approx(height(p.x(), p.y())));
      }
  }
}

TEST_CASE("initial mesh: octahedron") {
  const Vec3 radii(2.0, 1.0, 0.5);
  const TriangleSoup soup = octahedron(radii);
  CHECK(soup.points.size() == 6);
  CHECK(soup.triangles.size() == 8);
  const Topology t = analyse(soup);
  CHECK(t.closedOriented);
  CHECK(t.vertexManifold);
  CHECK(t.euler() == 2);
  // Outward: every face normal points away from the centre, and the volume is
  // that of the scaled octahedron, 4/3 * rx * ry * rz.
  for (const auto& tri : soup.triangles) {
    const Vec3 centroid = (soup.points[tri[0]] + soup.points[tri[1]] + soup.points[tri[2]]) / 3.0;
    CHECK(triangleNormal(soup, tri).dot(centroid) > 0.0);
  }
  CHECK(signedVolume(soup) == doctest::Approx(4.0 / 3.0 * radii.prod()));
  for (int a = 0; a < 3; ++a) {
    CHECK(soup.points[2 * a][a] == radii[a]);
    CHECK(soup.points[2 * a + 1][a] == -radii[a]);
  }
}
