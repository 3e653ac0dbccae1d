// The judge against cases with known answers: the chord error of polyhedra
// inscribed in the unit sphere, a mesh judged against itself, a flipped mesh, and
// the topology of small hand-made soups.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <random>
#include <sstream>

#include "geometry/analytic/AnalyticModel.hpp"
#include "initial/InitialMesh.hpp"
#include "judge/AnalyticReference.hpp"
#include "judge/JudgeReport.hpp"
#include "judge/MeshJudge.hpp"
#include "judge/TriangleTree.hpp"
#include "metric/Metric6D.hpp"

using namespace remesh6d;

namespace {

// The regular icosahedron inscribed in the unit sphere, outward oriented.
TriangleSoup icosahedron() {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup m;
  for (const Vec3& p : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                        Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                        Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)})
    m.points.push_back(p.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  return m;
}

// Each triangle cut in four at its edge midpoints, new points projected to the
// unit sphere; shared midpoints keep the mesh closed.
TriangleSoup subdivideOnSphere(const TriangleSoup& in) {
  TriangleSoup out;
  out.points = in.points;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    out.points.push_back((out.points[a] + out.points[b]).normalized());
    return mid[key] = static_cast<int>(out.points.size()) - 1;
  };
  for (const auto& t : in.triangles) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({t[1], bc, ab});
    out.triangles.push_back({t[2], ca, bc});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

// By hand: the vertices lie on the unit sphere, so the point of an acute triangle
// nearest the centre is its circumcentre, at sqrt(1 - R^2) from it (R = abc / 4A,
// the circumradius); the chord error is 1 minus the smallest such distance.
double chordErrorByHand(const TriangleSoup& m) {
  double worst = 0.0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double r = la * lb * lc / (4.0 * area);
    // Acute: the circumcentre is inside, so the formula applies.
    REQUIRE(la * la < lb * lb + lc * lc);
    REQUIRE(lb * lb < lc * lc + la * la);
    REQUIRE(lc * lc < la * la + lb * lb);
    worst = std::max(worst, 1.0 - std::sqrt(1.0 - r * r));
  }
  return worst;
}

TriangleSoup tetrahedron() {
  TriangleSoup m;
  m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

JudgeReference selfReference(const TriangleMeshSurface& surface) {
  JudgeReference r;
  r.name = "itself";
  r.surface = &surface;
  r.box = surface.boundingBox();
  r.parameterHints = false;
  r.sample = [&surface](std::size_t n) { return sampleTriangles(surface.soup(), n); };
  return r;
}

}  // namespace

TEST_CASE("judge: closest point on a triangle matches brute force, tree matches a scan") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const TriangleSoup m = subdivideOnSphere(subdivideOnSphere(icosahedron()));
  const TriangleTree tree(m.points, m.triangles);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    double best = 1e300;
    for (const auto& t : m.triangles) {
      const TrianglePoint q =
          closestPointOnTriangle(p, m.points[t[0]], m.points[t[1]], m.points[t[2]]);
      // The barycentric coordinates reproduce the point.
      CHECK((q.barycentric[0] * m.points[t[0]] + q.barycentric[1] * m.points[t[1]] +
             q.barycentric[2] * m.points[t[2]] - q.x)
                .norm() < 1e-12);
      best = std::min(best, (q.x - p).norm());
    }
    CHECK(std::sqrt(tree.closest(p).squaredDistance) == doctest::Approx(best).epsilon(1e-12));
  }
  // Against a fine grid over one triangle: nothing closer than the exact answer.
  const Vec3 a(0, 0, 0), b(2, 0.3, 0), c(0.4, 1, 0.2);
  for (int i = 0; i < 50; ++i) {
    const Vec3 p(3 * u(rng), 3 * u(rng), 3 * u(rng));
    const double exact = (closestPointOnTriangle(p, a, b, c).x - p).norm();
    double grid = 1e300;
    for (int s = 0; s <= 100; ++s)
      for (int t = 0; s + t <= 100; ++t)
        grid = std::min(
            grid, ((1 - s / 100.0 - t / 100.0) * a + s / 100.0 * b + t / 100.0 * c - p).norm());
    CHECK(exact <= grid + 1e-12);
    CHECK(exact >= grid - 0.03);
  }
}

TEST_CASE("judge: topology of a tetrahedron, a duplicated node, two components") {
  SUBCASE("tetrahedron: closed, one component, Euler characteristic 2") {
    const TopologyFigures t = meshTopology(tetrahedron());
    CHECK(t.vertices == 4);
    CHECK(t.triangles == 4);
    CHECK(t.edges == 6);
    CHECK(t.boundaryEdges == 0);
    CHECK(t.nonManifoldEdges == 0);
    CHECK(t.misorientedEdges == 0);
    CHECK(t.duplicateNodes == 0);
    CHECK(t.components == 1);
    CHECK(t.eulerCharacteristic == 2);
  }
  SUBCASE("a node duplicated: the triangle using the copy is cut loose along two edges") {
    TriangleSoup m = tetrahedron();
    m.points.push_back(m.points[0]);
    m.triangles[3] = {4, 3, 2};  // was {0, 3, 2}
    const TopologyFigures t = meshTopology(m);
    CHECK(t.duplicateNodes == 1);
    CHECK(t.vertices == 5);
    // 0-3 and 2-0 lose a triangle, 4-3 and 2-4 have only one.
    CHECK(t.boundaryEdges == 4);
    CHECK(t.components == 1);  // still edge-connected through 2-3
  }
  SUBCASE("two disjoint tetrahedra, one unused point") {
    TriangleSoup m = tetrahedron();
    const TriangleSoup other = tetrahedron();
    for (const Vec3& p : other.points) m.points.push_back(p + Vec3(5, 0, 0));
    for (auto t : other.triangles) m.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
    m.points.push_back(Vec3(9, 9, 9));
    const TopologyFigures t = meshTopology(m);
    CHECK(t.components == 2);
    CHECK(t.unusedVertices == 1);
    CHECK(t.eulerCharacteristic == 4);
    CHECK(t.duplicateNodes == 0);
  }
  SUBCASE("a fin: three triangles on one edge, and a reversed neighbour") {
    TriangleSoup m;
    m.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1)};
    m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    const TopologyFigures t = meshTopology(m);
    CHECK(t.nonManifoldEdges == 1);
    CHECK(t.boundaryEdges == 6);
    CHECK(t.components == 1);
    TriangleSoup pair;
    pair.points = m.points;
    pair.triangles = {{0, 1, 2}, {0, 1, 3}};  // both run 0 -> 1
    CHECK(meshTopology(pair).misorientedEdges == 1);
  }
  SUBCASE("crossing triangles: a pair without a common vertex, none in a closed solid") {
    CHECK(meshTopology(tetrahedron()).selfIntersections == 0);
    TriangleSoup m;
    m.points = {Vec3(0, 0, 0),      Vec3(2, 0, 0),     Vec3(0, 2, 0),   // in z = 0
                Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), Vec3(3, 3, 0),   // through its inside
                Vec3(5, 5, -1),     Vec3(5, 5, 1),     Vec3(6, 6, 0)};  // far away
    m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
    CHECK(meshTopology(m).selfIntersections == 1);
    // Touching is not crossing: the second triangle's vertex on the first's plane.
    m.points[3] = Vec3(0.5, 0.5, 0);
    CHECK(meshTopology(m).selfIntersections == 0);
  }
  SUBCASE("crossing triangles: a pair with one common vertex") {
    TriangleSoup m;
    // Triangle 0 in z = 0; triangle 1 leaves the common vertex 0 and goes
    // through triangle 0's inside, from z = -1 to z = 1.
    m.points = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(1, 0.5, -1), Vec3(1, 0.5, 1)};
    m.triangles = {{0, 1, 2}, {0, 3, 4}};
    CHECK(meshTopology(m).selfIntersections == 1);
    // The same fan with triangle 1 outside triangle 0's wedge: they only meet at 0.
    m.points[3] = Vec3(-1, -0.5, -1);
    m.points[4] = Vec3(-1, -0.5, 1);
    CHECK(meshTopology(m).selfIntersections == 0);
    // The closed tetrahedron's faces share vertices and never cross.
    CHECK(meshTopology(tetrahedron()).selfIntersections == 0);
  }
  SUBCASE("degenerate triangles") {
    TriangleSoup m = tetrahedron();
    m.triangles.push_back({0, 0, 1});
    m.points.push_back(Vec3(0.5, 0, 0));
    m.triangles.push_back({0, 1, 4});  // collinear
    CHECK(meshTopology(m).degenerateTriangles == 2);
  }
}

TEST_CASE("judge: chord error of the icosahedron is 1 - its inradius") {
  const AnalyticModel sphere = makeAnalyticModel("sphere");
  const JudgeReference ref = makeAnalyticReference(sphere);
  const TriangleSoup m = icosahedron();
  // Inradius of the icosahedron of circumradius 1: the edge is 4 / sqrt(10 + 2 sqrt 5),
  // the face circumradius edge / sqrt 3.
  const double edge = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  const double inradius = std::sqrt(1.0 - edge * edge / 3.0);
  CHECK(inradius == doctest::Approx(0.7946544722917661).epsilon(1e-12));
  const double expected = 1.0 - inradius;
  CHECK(chordErrorByHand(m) == doctest::Approx(expected).epsilon(1e-12));

  JudgeOptions o;
  o.surfaceSamples = 400000;
  const JudgeFigures f = judgeMesh(m, ref, o);
  MESSAGE(std::setprecision(12) << "icosahedron: mesh->sphere max " << f.meshToSurface.max
                                << ", rms " << f.meshToSurface.rms << "; sphere->mesh max "
                                << f.surfaceToMesh.max << ", expected " << expected);
  CHECK(f.meshToSurface.max == doctest::Approx(expected).epsilon(1e-3));
  // From the sphere side the farthest points lie over the face centres, at the
  // same distance; the sampling misses the exact spot by a second-order amount.
  CHECK(f.surfaceToMesh.max == doctest::Approx(expected).epsilon(2e-3));
  CHECK(f.surfaceToMesh.max <= expected * (1 + 1e-9));
  CHECK(f.hausdorff == doctest::Approx(expected).epsilon(1e-3));
  CHECK(f.meshToSurface.rms > 0.0);
  CHECK(f.meshToSurface.rms < f.meshToSurface.max);
  CHECK(f.referenceArea == doctest::Approx(4.0 * kPi).epsilon(1e-3));
  CHECK(f.inverted == 0);
  CHECK(f.topology.components == 1);
  CHECK(f.topology.eulerCharacteristic == 2);
  // Equilateral: 60 deg everywhere, stretch 1.
  CHECK(f.angleMinDeg == doctest::Approx(60.0).epsilon(1e-9));
  CHECK(f.stretchMax == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(f.diagonal == doctest::Approx(2.0 * std::sqrt(3.0)).epsilon(1e-12));
}

TEST_CASE("judge: chord error of a subdivided octahedron, by hand per triangle") {
  const AnalyticModel sphere = makeAnalyticModel("sphere");
  const JudgeReference ref = makeAnalyticReference(sphere);
  TriangleSoup m = octahedron(Vec3(1, 1, 1));
  for (int level = 0; level < 3; ++level) m = subdivideOnSphere(m);
  const double expected = chordErrorByHand(m);
  const JudgeFigures f = judgeMesh(m, ref);
  MESSAGE(std::setprecision(12) << "octahedron x3 (" << m.triangles.size()
                                << " triangles): mesh->sphere max " << f.meshToSurface.max
                                << ", expected " << expected << ", rms " << f.meshToSurface.rms
                                << ", sphere->mesh max " << f.surfaceToMesh.max);
  CHECK(f.meshToSurface.max == doctest::Approx(expected).epsilon(1e-3));
  CHECK(f.meshToSurface.max <= expected * (1 + 1e-9));
  CHECK(f.hausdorff == doctest::Approx(expected).epsilon(1e-3));
  CHECK(f.inverted == 0);
  CHECK(f.normalMaxDeg < 20.0);
}

TEST_CASE("judge: a mesh against itself has zero error both ways") {
  TriangleSoup m = subdivideOnSphere(subdivideOnSphere(icosahedron()));
  // Stretch it: a non-uniform mesh, so the test is not helped by symmetry.
  for (Vec3& p : m.points) p = Vec3(2.0 * p.x(), p.y(), 0.5 * p.z());
  const TriangleMeshSurface surface(m);
  const JudgeFigures f = judgeMesh(m, selfReference(surface));
  CHECK(f.meshToSurface.max < 1e-12);
  CHECK(f.surfaceToMesh.max < 1e-12);
  CHECK(f.surfaceToMesh.samples >= 200000);
  CHECK(f.hausdorff < 1e-12);
  CHECK(f.normalMaxDeg < 1e-6);
  CHECK(f.inverted == 0);
  CHECK(f.referenceArea == doctest::Approx(f.meshArea).epsilon(1e-12));

  // A copy moved by 1e-3 along x is 1e-3 away at most (exactly, where the
  // surface is normal to x), and more than half of that on average.
  TriangleSoup moved = m;
  for (Vec3& p : moved.points) p.x() += 1e-3;
  const JudgeFigures g = judgeMesh(moved, selfReference(surface));
  CHECK(g.meshToSurface.max <= 1e-3 * (1 + 1e-9));
  CHECK(g.meshToSurface.max > 0.9e-3);
  CHECK(g.surfaceToMesh.max <= 1e-3 * (1 + 1e-9));
  CHECK(g.surfaceToMesh.max > 0.9e-3);
}

TEST_CASE("judge: a flipped mesh is counted as all inverted") {
  const AnalyticModel sphere = makeAnalyticModel("sphere");
  const JudgeReference ref = makeAnalyticReference(sphere);
  TriangleSoup m = subdivideOnSphere(subdivideOnSphere(icosahedron()));
  JudgeOptions o;
  o.surfaceSamples = 20000;
  const JudgeFigures straight = judgeMesh(m, ref, o);
  CHECK(straight.inverted == 0);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const JudgeFigures flipped = judgeMesh(m, ref, o);
  CHECK(flipped.inverted == static_cast<long>(m.triangles.size()));
  CHECK(flipped.normalMaxDeg > 170.0);
  CHECK(flipped.normalMaxUnorientedDeg == doctest::Approx(straight.normalMaxDeg).epsilon(1e-9));
  // Distances do not depend on the orientation.
  CHECK(flipped.hausdorff == doctest::Approx(straight.hausdorff).epsilon(1e-12));
  CHECK(flipped.topology.misorientedEdges == 0);
}

TEST_CASE("judge: parametric samplers cover the exact areas") {
  struct Case {
    const char* name;
    double area;
  };
  // Sphere 4 pi; torus R = 1, r = 0.3: 4 pi^2 R r; f2 has no closed form, so only
  // the positivity and the sample count are checked for it.
  for (const Case& c : {Case{"sphere", 4 * kPi}, Case{"torus", 4 * kPi * kPi * 0.3}}) {
    const AnalyticModel model = makeAnalyticModel(c.name);
    const JudgeReference ref = makeAnalyticReference(model);
    const auto samples = ref.sample(100000);
    double area = 0.0;
    double worst = 0.0;
    for (const auto& s : samples) {
      area += s.weight;
      const SurfacePoint p = model.surface->closestPoint(s.x, nullptr);
      worst = std::max(worst, (p.x - s.x).norm());
    }
    CAPTURE(c.name);
    CHECK(area == doctest::Approx(c.area).epsilon(1e-3));
    CHECK(worst < 1e-12);  // every sample on the surface
    CHECK(samples.size() >= 100000);
    CHECK(samples.size() < 200000);
  }
  // f1 (ellipsoid 0.8, 0.8, 0.4): the oblate-spheroid area formula.
  {
    const double a = 0.8, c = 0.4, e = std::sqrt(1 - c * c / (a * a));
    const double exact = 2 * kPi * a * a * (1 + (1 - e * e) / e * std::atanh(e));
    const AnalyticModel f1 = makeAnalyticModel("f1");
    const auto samples = makeAnalyticReference(f1).sample(100000);
    double area = 0.0;
    for (const auto& s : samples) area += s.weight;
    CHECK(area == doctest::Approx(exact).epsilon(1e-3));
  }
  // f3's walls: samples on the steep part as dense as on the flat part (3D spacing).
  {
    const AnalyticModel f3 = makeAnalyticModel("f3");
    const auto samples = makeAnalyticReference(f3).sample(200000);
    double area = 0.0;
    for (const auto& s : samples) area += s.weight;
    double areaSteep = 0.0;
    long steep = 0;
    for (const auto& s : samples) {
      const SurfacePoint p = f3.surface->closestPoint(s.x, nullptr);
      if (p.n.z() < 0.2) {
        ++steep;
        areaSteep += s.weight;
      }
    }
    REQUIRE(steep > 0);
    CHECK(samples.size() < 300000);  // near the request despite the oblique wall
    const double densitySteep = steep / areaSteep;
    const double density = static_cast<double>(samples.size()) / area;
    MESSAGE("f3: area " << area << ", " << samples.size() << " samples, steep density "
                        << densitySteep << " vs mean " << density);
    CHECK(densitySteep > 0.5 * density);
  }
}

TEST_CASE("judge: f2 grid mesh, 6D figures and the report writers") {
  const AnalyticModel f2 = makeAnalyticModel("f2");
  const JudgeReference ref = makeAnalyticReference(f2);
  const TriangleSoup m = gridOverSquare(f2.height, 16);
  {
    // Through TriMesh and back: same soup.
    std::vector<TriMesh::Vertex> vertices;
    for (const Vec3& p : m.points)
      vertices.push_back(TriMesh::makeVertex(p, Vec3::UnitZ(), Vec2::Zero()));
    std::vector<std::array<TriMesh::Index, 3>> triangles;
    for (const auto& t : m.triangles) triangles.push_back({t[0], t[1], t[2]});
    TriMesh mesh;
    mesh.build(std::move(vertices), triangles);
    const TriangleSoup back = soupOf(mesh);
    CHECK(back.points.size() == m.points.size());
    CHECK(back.triangles.size() == m.triangles.size());
    CHECK(meshTopology(back).boundaryEdges == 4 * 16);
  }
  JudgeOptions o;
  o.anisotropy = 0.0;
  o.targetLength = 0.125;
  o.surfaceSamples = 50000;
  const JudgeFigures f = judgeMesh(m, ref, o);
  CHECK(f.topology.boundaryEdges == 4 * 16);
  CHECK(f.topology.components == 1);
  CHECK(f.inverted == 0);
  CHECK(f.hausdorff > 0.0);
  CHECK(f.hausdorff < 0.05);
  // s = 0: the 6D angles are the 3D ones.
  CHECK(f.has6D);
  CHECK(f.angle6DMinDeg == doctest::Approx(f.angleMinDeg).epsilon(1e-9));
  CHECK(f.angle6DMeanMinDeg == doctest::Approx(f.angleMeanMinDeg).epsilon(1e-9));
  long total = 0;
  for (long c : f.angle6DHistogram) total += c;
  CHECK(total == f.topology.triangles);
  CHECK(f.hasLengths);
  CHECK(f.lengthMin > 0.9);  // edges of the grid are at least 2/16 = L long
  // s = 1: the normals add to the lengths.
  o.anisotropy = 1.0;
  const JudgeFigures g = judgeMesh(m, ref, o);
  CHECK(g.normalWeight == doctest::Approx(f2.surface->boundingBox().meanDimension()));
  CHECK(g.lengthMax > f.lengthMax);

  const std::string json = judgeJson(g, "grid.msh");
  CHECK(json.find("\"hausdorff\"") != std::string::npos);
  CHECK(json.find("\"quality_6d\"") != std::string::npos);
  CHECK(json.find("\"boundary_edges\": 64") != std::string::npos);
  CHECK(std::count(json.begin(), json.end(), '{') == std::count(json.begin(), json.end(), '}'));
  std::ostringstream summary;
  printJudgeSummary(summary, g, "grid.msh");
  CHECK(summary.str().find("Hausdorff") != std::string::npos);
}
