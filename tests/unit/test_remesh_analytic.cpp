// End to end on the paper's analytic surfaces: the whole method (initial mesh, curve
// stage, patch stage) and the criteria of issue 2, item 7.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "AnalyticRunCache.hpp"
#include "report/MeshQuality.hpp"

using namespace remesh6d;
using remesh6d::testing::cachedRun;
using remesh6d::testing::CachedRun;
using Index = TriMesh::Index;

namespace {

// Boundary loops of the mesh: their number, and whether every corner of the model is
// a vertex on the first loop.
struct BoundaryReport {
  int loops = 0;
  long edgesWalked = 0;
  int cornersOnLoop = 0;
};

BoundaryReport walkBoundary(const TriMesh& m, const std::vector<Vec3>& corners, double tol) {
  BoundaryReport r;
  std::vector<char> seen(static_cast<std::size_t>(3 * m.faceSlots()), 0);
  std::vector<char> onFirstLoop(static_cast<std::size_t>(m.vertexSlots()), 0);
  for (Index h0 = 0; h0 < 3 * m.faceSlots(); ++h0) {
    if (!m.faceAlive(TriMesh::face(h0)) || !m.isBoundaryEdge(h0) || seen[h0]) continue;
    ++r.loops;
    Index h = h0;
    long steps = 0;
    do {
      seen[h] = 1;
      if (r.loops == 1) onFirstLoop[m.from(h)] = 1;
      ++steps;
      h = m.vertex(m.to(h)).halfedge;  // the boundary half-edge out of the next vertex
    } while (h != h0 && h != TriMesh::kInvalid && m.isBoundaryEdge(h) &&
             steps <= 3 * m.faceSlots());
    r.edgesWalked += steps;
  }
  for (const Vec3& c : corners)
    for (Index v = 0; v < m.vertexSlots(); ++v)
      if (m.vertexAlive(v) && (m.position(v) - c).norm() <= tol && onFirstLoop[v]) {
        ++r.cornersOnLoop;
        break;
      }
  return r;
}

// All the criteria of one run, each a CHECK, with the measured numbers printed.
void checkEndToEnd(const CachedRun& run) {
  const AnalyticModel& model = run.model;
  const TriMesh& mesh = run.result.mesh;
  const RemeshOptions& used = run.result.used;
  const Surface& surface = *model.surface;
  const double w = used.normalWeight();
  const double L = used.targetLength;

  const QualitySummary q = summarizeQuality(mesh, w, L, &surface, used.inversionAngleDeg);
  const std::vector<double> angles = faceMinAngles(mesh, w);
  const double half = 0.5 * used.minAngleDeg;
  const auto good =
      std::count_if(angles.begin(), angles.end(), [&](double a) { return a >= half; });
  const double goodFraction = angles.empty() ? 0.0 : double(good) / double(angles.size());

  const double diag = surface.boundingBox().diagonal();
  double worstDistance = 0.0;
  for (Index v = 0; v < mesh.vertexSlots(); ++v) {
    if (!mesh.vertexAlive(v)) continue;
    const TriMesh::Vertex& x = mesh.vertex(v);
    const SurfacePoint p = surface.closestPoint(x.x, &x.uv);
    worstDistance = std::max(worstDistance, (p.x - x.x).norm());
  }

  MESSAGE(
      model.name << " s=" << used.anisotropy << " L=" << L << " h=" << used.scale << ": "
                 << q.triangles << " triangles, " << q.vertices << " vertices in " << run.seconds
                 << " s; inverted " << q.inverted << "; distance to surface " << worstDistance
                 << " (" << worstDistance / diag << " of the diagonal); lengths in [L/2, 1.5L] "
                 << 100.0 * q.lengthFractionInRange << "% (min " << q.lengthMin << " median "
                 << q.lengthMedian << " max " << q.lengthMax << "); min angle " << q.minAngleDeg
                 << ", mean min angle " << q.meanMinAngleDeg << "; " << 100.0 * goodFraction
                 << "% >= " << half << " deg; flips " << run.result.stats.flips << " (guard hits "
                 << run.result.stats.flipGuardHits << "), splits " << run.result.stats.splits
                 << " (guard hits " << run.result.stats.splitGuardHits << "), collapses "
                 << run.result.stats.collapses << ", moves " << run.result.stats.moves);

  CHECK(q.triangles > 0);
  CHECK(q.inverted == 0);
  CHECK(mesh.validate() == "");
  if (model.closed) {
    CHECK(mesh.numBoundaryEdges() == 0);
    CHECK(mesh.eulerCharacteristic() == 2);
  } else {
    const BoundaryReport b = walkBoundary(mesh, model.corners, 1e-9 * diag);
    MESSAGE(model.name << ": " << b.loops << " boundary loop(s), " << b.edgesWalked << " of "
                       << mesh.numBoundaryEdges() << " boundary edges walked, " << b.cornersOnLoop
                       << " corners on the loop; Euler characteristic "
                       << mesh.eulerCharacteristic());
    CHECK(mesh.eulerCharacteristic() == 1);
    CHECK(b.loops == 1);
    CHECK(b.edgesWalked == mesh.numBoundaryEdges());
    CHECK(b.cornersOnLoop == 4);
  }
  CHECK(worstDistance < 1e-10 * diag);
  CHECK(q.lengthFractionInRange >= 0.9);
  CHECK(q.meanMinAngleDeg >= 45.0);
  CHECK(goodFraction >= 0.99);
}

}  // namespace

TEST_CASE("remesh analytic: f1 at s = 1") {
  checkEndToEnd(cachedRun("f1", 1.0, 5000));
}

TEST_CASE("remesh analytic: f2 at s = 1") {
  checkEndToEnd(cachedRun("f2", 1.0, 5000));
}

TEST_CASE("remesh analytic: f3 at s = 1") {
  checkEndToEnd(cachedRun("f3", 1.0, 5000));
}

TEST_CASE("remesh analytic: f4 at s = 1") {
  checkEndToEnd(cachedRun("f4", 1.0, 5000));
}

TEST_CASE("remesh analytic: f1 from the octahedron at s = 1") {
  const CachedRun& run = cachedRun("f1", 1.0, 5000, 0.0, InitialMeshKind::Octahedron);
  CHECK(run.result.initialTriangles == 8);
  checkEndToEnd(run);
}

// The paper's Example 4: f4 at one L (0.5, a 6D length) and s = 0.1, 1, 5, 25.
TEST_CASE("remesh analytic: f4 at L = 0.5, s = 0.1") {
  checkEndToEnd(cachedRun("f4", 0.1, 0, 0.5));
}

TEST_CASE("remesh analytic: f4 at L = 0.5, s = 1") {
  checkEndToEnd(cachedRun("f4", 1.0, 0, 0.5));
}

TEST_CASE("remesh analytic: f4 at L = 0.5, s = 5") {
  checkEndToEnd(cachedRun("f4", 5.0, 0, 0.5));
}

TEST_CASE("remesh analytic: f4 at L = 0.5, s = 25") {
  const CachedRun& run = cachedRun("f4", 25.0, 0, 0.5);
  MESSAGE("f4 s = 25 at L = 0.5: " << run.result.mesh.numFaces() << " triangles in " << run.seconds
                                   << " s");
  checkEndToEnd(run);
}

// Where f3's two fronts cross (near (0, -0.5)), rows of three points across a bend
// make faces that stand across the surface with fine 6D angles; their long edges
// could not be split without inverting a face (docs/method.md, FLIPEDGES). At
// about 32k triangles that left edges of 9.15 L there.
TEST_CASE("remesh analytic: f3 at 32k triangles has no long 6D edge at the front crossing") {
  const CachedRun& run = cachedRun("f3", 1.0, 32000);
  const TriMesh& mesh = run.result.mesh;
  const RemeshOptions& used = run.result.used;
  const QualitySummary q = summarizeQuality(mesh, used.normalWeight(), used.targetLength,
                                            run.model.surface.get(), used.inversionAngleDeg);
  MESSAGE("f3 s=1 N=32000: " << q.triangles << " triangles, longest 6D edge " << q.lengthMax
                             << " L, " << q.inverted << " inverted, in " << run.seconds << " s");
  CHECK(q.inverted == 0);
  CHECK(q.lengthMax <= 2.0);
}
