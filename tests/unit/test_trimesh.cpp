// The mesh and its four local operations keep an oriented manifold.
#include <doctest/doctest.h>

#include <random>

#include "mesh/TriMesh.hpp"

using namespace remesh6d;
using Index = TriMesh::Index;

namespace {

// A (n x n)-quad planar grid over [0,1]^2, counter-clockwise seen from +z.
TriMesh planarGrid(int n) {
  std::vector<TriMesh::Vertex> vertices;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      vertices.push_back(TriMesh::makeVertex(Vec3(double(i) / n, double(j) / n, 0.0), Vec3::UnitZ(),
                                             Vec2(double(i) / n, double(j) / n)));
  std::vector<std::array<Index, 3>> tris;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  TriMesh m;
  m.build(std::move(vertices), tris);
  return m;
}

// The octahedron, a closed surface of genus 0.
TriMesh octahedronMesh() {
  const Vec3 p[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<TriMesh::Vertex> vertices;
  for (const Vec3& x : p) vertices.push_back(TriMesh::makeVertex(x, x, Vec2::Zero()));
  const std::vector<std::array<Index, 3>> tris = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                                  {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  TriMesh m;
  m.build(std::move(vertices), tris);
  return m;
}

Index randomAliveHalfedge(const TriMesh& m, std::mt19937& rng) {
  std::uniform_int_distribution<Index> pick(0, 3 * m.faceSlots() - 1);
  for (;;) {
    const Index h = pick(rng);
    if (m.faceAlive(TriMesh::face(h))) return h;
  }
}

}  // namespace

TEST_CASE("trimesh: build gives adjacency, counts and Euler characteristic") {
  const TriMesh grid = planarGrid(4);
  CHECK(grid.validate() == "");
  CHECK(grid.numVertices() == 25);
  CHECK(grid.numFaces() == 32);
  CHECK(grid.numBoundaryEdges() == 16);
  CHECK(grid.eulerCharacteristic() == 1);
  CHECK(grid.isBoundaryVertex(0));
  CHECK_FALSE(grid.isBoundaryVertex(6));
  CHECK(grid.valence(6) == 6);
  CHECK(grid.valence(0) == 3);  // corner: neighbours 1, 5, 6
  const TriMesh octa = octahedronMesh();
  CHECK(octa.validate() == "");
  CHECK(octa.eulerCharacteristic() == 2);
  CHECK(octa.numBoundaryEdges() == 0);
}

TEST_CASE("trimesh: build refuses non-manifold and inconsistently oriented input") {
  std::vector<TriMesh::Vertex> v;
  for (int i = 0; i < 5; ++i)
    v.push_back(TriMesh::makeVertex(Vec3(i, i * i, 0), Vec3::UnitZ(), Vec2::Zero()));
  TriMesh m;
  CHECK_THROWS_AS(m.build(v, {{0, 1, 2}, {0, 1, 3}}), std::invalid_argument);  // same direction
  CHECK_THROWS_AS(m.build(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), std::invalid_argument);
  // Two fans meeting at vertex 0 only: a non-manifold vertex.
  std::vector<TriMesh::Vertex> w;
  for (int i = 0; i < 5; ++i)
    w.push_back(TriMesh::makeVertex(Vec3(i, 1.0 / (i + 1), 0), Vec3::UnitZ(), Vec2::Zero()));
  CHECK_THROWS_AS(m.build(w, {{0, 1, 2}, {0, 3, 4}}), std::invalid_argument);
}

TEST_CASE("trimesh: flip replaces abc, bad by cdb, dca and refuses existing edges") {
  TriMesh m = planarGrid(1);  // faces (0,1,3), (0,3,2)
  const Index h = m.findHalfedge(0, 3);
  REQUIRE(h != TriMesh::kInvalid);
  REQUIRE(m.flip(h));
  CHECK(m.validate() == "");
  CHECK(m.findHalfedge(0, 3) == TriMesh::kInvalid);
  CHECK(m.findHalfedge(3, 0) == TriMesh::kInvalid);
  CHECK((m.findHalfedge(1, 2) != TriMesh::kInvalid || m.findHalfedge(2, 1) != TriMesh::kInvalid));
  CHECK_FALSE(m.flip(m.findHalfedge(0, 1)));  // boundary
  // On the octahedron every flip would create an existing edge? No: 0-1 does not exist.
  TriMesh o = octahedronMesh();
  const Index e = o.findHalfedge(2, 4);  // faces (2,4,0)-(4,2,1): new edge 0-1
  CHECK(o.flip(e));
  CHECK(o.validate() == "");
  // Now 0-1 exists; flipping 0-1 back creates 2-4 again, fine; but edge 3-4 of faces
  // (1,3,4),(3,0,4) would create 0-1 which now exists: refused.
  CHECK_FALSE(o.flip(o.findHalfedge(3, 4)));
}

TEST_CASE("trimesh: locked edges are never flipped, split or collapsed") {
  TriMesh m = planarGrid(2);
  const Index h =
      m.findHalfedge(4, 8) != TriMesh::kInvalid ? m.findHalfedge(4, 8) : m.findHalfedge(8, 4);
  REQUIRE(h != TriMesh::kInvalid);
  m.lockEdge(h);
  CHECK(m.isLockedEdge(h));
  CHECK(m.isLockedEdge(m.opposite(h)));
  CHECK_FALSE(m.flip(h));
  CHECK(m.split(h, TriMesh::makeVertex(Vec3(0.75, 0.75, 0), Vec3::UnitZ(), Vec2::Zero())) ==
        TriMesh::kInvalid);
  // Split on a feature keeps the lock on both halves.
  const Index v =
      m.split(h, TriMesh::makeVertex(Vec3(0.75, 0.75, 0), Vec3::UnitZ(), Vec2::Zero()), true);
  REQUIRE(v != TriMesh::kInvalid);
  CHECK(m.validate() == "");
  CHECK(m.isLockedEdge(m.findHalfedge(v, 8) != TriMesh::kInvalid ? m.findHalfedge(v, 8)
                                                                 : m.findHalfedge(8, v)));
  m.lockVertex(4);
  CHECK_FALSE(m.canCollapse(m.findHalfedge(4, 5)));
}

TEST_CASE("trimesh: split and collapse change the vertex count by one") {
  TriMesh m = planarGrid(3);
  const Index v0 = m.numVertices(), f0 = m.numFaces();
  const Index h = m.findHalfedge(5, 10);  // an interior diagonal
  REQUIRE(h != TriMesh::kInvalid);
  const Vec3 mid = 0.5 * (m.position(5) + m.position(10));
  const Index v = m.split(h, TriMesh::makeVertex(mid, Vec3::UnitZ(), Vec2::Zero()));
  REQUIRE(v != TriMesh::kInvalid);
  CHECK(m.validate() == "");
  CHECK(m.numVertices() == v0 + 1);
  CHECK(m.numFaces() == f0 + 2);
  CHECK(m.valence(v) == 4);
  const Index back = m.findHalfedge(v, 5);
  REQUIRE(back != TriMesh::kInvalid);
  CHECK(m.collapse(back) == 5);
  CHECK(m.validate() == "");
  CHECK(m.numVertices() == v0);
  CHECK(m.numFaces() == f0);
  CHECK(m.eulerCharacteristic() == 1);
}

TEST_CASE("trimesh: collapse refuses the link condition and folds") {
  // On the octahedron every edge has exactly two common neighbours, so collapses
  // pass the link condition, but the result must stay a closed manifold with four
  // faces or more: after two collapses (6 -> 4 vertices, a tetrahedron) no more.
  TriMesh o = octahedronMesh();
  REQUIRE(o.collapse(o.findHalfedge(4, 0)) != TriMesh::kInvalid);
  CHECK(o.validate() == "");
  CHECK(o.eulerCharacteristic() == 2);
  int refused = 0;
  for (Index h = 0; h < 3 * o.faceSlots(); ++h)
    if (o.faceAlive(TriMesh::face(h)) && !o.canCollapse(h)) ++refused;
  CHECK(refused > 0);  // edges whose ends share a third neighbour
  // A fold: moving a planar grid vertex far out then collapsing towards it.
  TriMesh m = planarGrid(2);
  m.move(0, Vec3(3.0, 3.0, 0.0), Vec3::UnitZ(), Vec2::Zero());
  CHECK(m.collapse(m.findHalfedge(4, 0)) == TriMesh::kInvalid);
  CHECK(m.validate() == "");
}

TEST_CASE("trimesh: random sequences of operations keep a valid oriented manifold") {
  std::mt19937 rng(12345);
  for (int round = 0; round < 2; ++round) {
    TriMesh m = round == 0 ? planarGrid(8) : octahedronMesh();
    const int euler = m.eulerCharacteristic();
    std::uniform_int_distribution<int> op(0, 3);
    for (int step = 0; step < 4000; ++step) {
      const Index h = randomAliveHalfedge(m, rng);
      const Index v0 = m.numVertices();
      switch (op(rng)) {
        case 0:
          if (m.flip(h)) CHECK(m.numVertices() == v0);
          break;
        case 1: {
          const Vec3 mid = 0.5 * (m.position(m.from(h)) + m.position(m.to(h)));
          if (m.split(h, TriMesh::makeVertex(mid, Vec3::UnitZ(), Vec2::Zero())) !=
              TriMesh::kInvalid)
            CHECK(m.numVertices() == v0 + 1);
          break;
        }
        case 2:
          if (m.numVertices() > 8 && m.collapse(h) != TriMesh::kInvalid)
            CHECK(m.numVertices() == v0 - 1);
          break;
        default: {
          const Index v = m.from(h);
          m.move(v, m.position(v) * 1.0001, m.normal(v), m.vertex(v).uv);
        }
      }
      const std::string why = m.validate();
      if (!why.empty()) {
        FAIL_CHECK("step " << step << ": " << why);
        break;
      }
      REQUIRE(m.eulerCharacteristic() == euler);
    }
    const auto map = m.compact();
    CHECK(m.validate() == "");
    CHECK(m.eulerCharacteristic() == euler);
    CHECK(m.faceSlots() == m.numFaces());
  }
}
