// The split guard of the CAD fold retry (RemeshOptions::splitGuardDeg and
// splitGuardBoxes): where it holds, SAMPLING refuses splits the paper's rule
// takes; outside its boxes the paper's rule is untouched.
#include <doctest/doctest.h>

#include "geometry/analytic/AnalyticModel.hpp"
#include "pipeline/AnalyticPipeline.hpp"

using namespace remesh6d;

namespace {

AnalyticRunResult runF3(double guardDeg, const std::vector<GuardBox>& boxes) {
  const AnalyticModel model = makeAnalyticModel("f3");
  AnalyticRunOptions o;
  o.remesh.anisotropy = 1.0;
  o.targetTriangles = 2000;
  o.remesh.splitGuardDeg = guardDeg;
  o.remesh.splitGuardBoxes = boxes;
  return remeshAnalytic(model, o);
}

bool samePositions(const TriMesh& a, const TriMesh& b) {
  if (a.vertexSlots() != b.vertexSlots() || a.faceSlots() != b.faceSlots()) return false;
  for (TriMesh::Index v = 0; v < a.vertexSlots(); ++v)
    if (a.vertexAlive(v) != b.vertexAlive(v) ||
        (a.vertexAlive(v) && a.position(v) != b.position(v)))
      return false;
  return true;
}

}  // namespace

TEST_CASE("split guard: strict everywhere refuses splits; boxes limit it to where they are") {
  const AnalyticRunResult paper = runF3(0.0, {});
  // 60 degrees stricter than the 90-degree test: no new face more than 30
  // degrees off the normal, which the fronts of f3 need while they refine.
  const AnalyticRunResult everywhere = runF3(60.0, {});
  CHECK(paper.stats.splitRefusedFoldGuard == 0);
  CHECK(everywhere.stats.splitRefusedFoldGuard > 0);
  CHECK_FALSE(samePositions(everywhere.mesh, paper.mesh));

  const GuardBox far{Vec3(100, 100, 100), Vec3(101, 101, 101)};
  const AnalyticRunResult outside = runF3(60.0, {far});
  CHECK(outside.stats.splitRefusedFoldGuard == 0);
  CHECK(outside.stats.splitRefusedInverted == paper.stats.splitRefusedInverted);
  CHECK(samePositions(outside.mesh, paper.mesh));

  // Over half of f3's square: refusals there, a mesh unlike both.
  const GuardBox half{Vec3(-10, -10, -10), Vec3(0, 10, 10)};
  const AnalyticRunResult halfway = runF3(60.0, {half});
  CHECK(halfway.stats.splitRefusedFoldGuard > 0);
  CHECK_FALSE(samePositions(halfway.mesh, paper.mesh));
  CHECK_FALSE(samePositions(halfway.mesh, everywhere.mesh));

  const GuardBox all{Vec3(-10, -10, -10), Vec3(10, 10, 10)};
  const AnalyticRunResult inside = runF3(60.0, {far, all});
  CHECK(inside.stats.splitRefusedFoldGuard == everywhere.stats.splitRefusedFoldGuard);
  CHECK(samePositions(inside.mesh, everywhere.mesh));
}
