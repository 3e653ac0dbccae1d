// RemeshOptions::coarseBalls, the larger hmin the CAD pipeline puts around a
// CAD point where a parametrization folds: inside a ball SAMPLING splits no
// edge shorter than twice its hmin; outside every ball the mesh is untouched.
#include <doctest/doctest.h>

#include "geometry/analytic/AnalyticModel.hpp"
#include "pipeline/AnalyticPipeline.hpp"

using namespace remesh6d;

namespace {

AnalyticRunResult runF3(const std::vector<CoarseBall>& balls) {
  const AnalyticModel model = makeAnalyticModel("f3");
  AnalyticRunOptions o;
  o.remesh.anisotropy = 1.0;
  o.targetTriangles = 2000;
  o.remesh.coarseBalls = balls;
  return remeshAnalytic(model, o);
}

long verticesWithin(const TriMesh& mesh, const Vec3& center, double radius) {
  long n = 0;
  for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v)
    if (mesh.vertexAlive(v) && (mesh.position(v) - center).norm() <= radius) ++n;
  return n;
}

}  // namespace

TEST_CASE("coarse ball: hmin is the largest of the global one and the balls' around a point") {
  RemeshOptions o;
  o.minEdgeLength = 0.01;
  o.coarseBalls = {CoarseBall{Vec3(0, 0, 0), 1.0, 0.5}, CoarseBall{Vec3(0.5, 0, 0), 1.0, 0.2}};
  CHECK(o.minEdgeLengthAt(Vec3(2, 0, 0)) == 0.01);
  CHECK(o.minEdgeLengthAt(Vec3(0, 0.9, 0)) == 0.5);
  CHECK(o.minEdgeLengthAt(Vec3(1.4, 0, 0)) == 0.2);
  CHECK(o.minEdgeLengthAt(Vec3(0.7, 0, 0)) == 0.5);  // in both: the larger
}

TEST_CASE("coarse ball: no split below twice its hmin inside, the same mesh outside every ball") {
  const AnalyticRunResult plain = runF3({});
  // f3's square is [-1, 1]^2; its fronts refine around the origin.
  const Vec3 center(0, 0, 0);
  const double radius = 0.5;
  const long plainInside = verticesWithin(plain.mesh, center, radius);
  REQUIRE(plainInside > 20);

  const AnalyticRunResult far = runF3({CoarseBall{Vec3(100, 100, 100), 1.0, 1.0}});
  REQUIRE(far.mesh.vertexSlots() == plain.mesh.vertexSlots());
  bool same = true;
  for (TriMesh::Index v = 0; v < plain.mesh.vertexSlots(); ++v)
    same = same && plain.mesh.position(v) == far.mesh.position(v);
  CHECK(same);

  // hmin 0.25 in the ball: no split there below 0.5, so fewer vertices inside
  // (70 against 131 when measured; smoothing draws some in from the finer mesh
  // around).
  const AnalyticRunResult coarse = runF3({CoarseBall{center, radius, 0.25}});
  const long coarseInside = verticesWithin(coarse.mesh, center, radius);
  CAPTURE(plainInside);
  CAPTURE(coarseInside);
  CHECK(coarseInside * 4 < plainInside * 3);
}
