// conformChain (the curve stage's second half): a patch boundary chain made to
// match a resampled curve, on a flat grid where the answer is known.
#include <doctest/doctest.h>

#include <array>
#include <vector>

#include "PlaneSurface.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/CurveStage.hpp"

using namespace remesh6d;
using remesh6d::testing::PlaneSurface;
using Index = TriMesh::Index;

namespace {

// An n x n grid of squares over the unit square, two triangles each; the bottom
// row of vertices (y = 0) is the chain, with t = x.
struct Grid {
  TriMesh mesh;
  std::vector<Index> chain;
  std::vector<double> chainT;
};

Grid makeGrid(int n) {
  Grid g;
  std::vector<TriMesh::Vertex> vertices;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Vec3 x(double(i) / n, double(j) / n, 0.0);
      vertices.push_back(TriMesh::makeVertex(x, Vec3::UnitZ(), Vec2(x.x(), x.y())));
    }
  std::vector<std::array<Index, 3>> triangles;
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  g.mesh.build(std::move(vertices), triangles);
  for (int i = 0; i <= n; ++i) {
    g.chain.push_back(id(i, 0));
    g.chainT.push_back(double(i) / n);
  }
  return g;
}

std::vector<CurveNode> nodesAt(const std::vector<double>& ts) {
  std::vector<CurveNode> nodes;
  for (double t : ts) nodes.push_back({Vec3(t, 0.0, 0.0), t});
  return nodes;
}

std::vector<double> chainParameters(const TriMesh& mesh, const std::vector<Index>& chain) {
  std::vector<double> ts;
  for (Index v : chain) ts.push_back(mesh.position(v).x());
  return ts;
}

}  // namespace

TEST_CASE("conform chain: the chain becomes the target, locked, the mesh valid") {
  const PlaneSurface plane;
  Grid g = makeGrid(4);  // chain at t = 0, 0.25, 0.5, 0.75, 1
  const std::vector<double> want{0.0, 0.1, 0.3, 0.5, 0.9, 1.0};
  const std::vector<Index> chain = conformChain(g.mesh, plane, g.chain, g.chainT, nodesAt(want));
  CHECK(g.mesh.validate() == "");
  const std::vector<double> got = chainParameters(g.mesh, chain);
  REQUIRE(got.size() == want.size());
  for (std::size_t k = 0; k < want.size(); ++k) CHECK(got[k] == doctest::Approx(want[k]));
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
    CHECK(g.mesh.isLocked(chain[k]));
    Index h = g.mesh.findHalfedge(chain[k], chain[k + 1]);
    if (h == TriMesh::kInvalid) h = g.mesh.findHalfedge(chain[k + 1], chain[k]);
    REQUIRE(h != TriMesh::kInvalid);
    CHECK(g.mesh.isLockedEdge(h));
  }
}

// The CAD path conforms in rounds: a node another patch had to keep is added to
// the curve, and each patch conforms again to the new target. A node of the first
// round that the new target lacks (replaced by a node a hair away) must go, though
// the first round locked it.
TEST_CASE("conform chain: a second round removes a node the first round locked") {
  const PlaneSurface plane;
  Grid g = makeGrid(4);
  const std::vector<Index> first =
      conformChain(g.mesh, plane, g.chain, g.chainT, nodesAt({0.0, 0.3, 0.6, 1.0}));
  REQUIRE(chainParameters(g.mesh, first).size() == 4);
  const std::vector<double> want{0.0, 0.3, 0.6 + 1e-3, 1.0};
  const std::vector<Index> second =
      conformChain(g.mesh, plane, first, chainParameters(g.mesh, first), nodesAt(want));
  CHECK(g.mesh.validate() == "");
  const std::vector<double> got = chainParameters(g.mesh, second);
  REQUIRE(got.size() == want.size());
  for (std::size_t k = 0; k < want.size(); ++k) CHECK(got[k] == doctest::Approx(want[k]));
}
