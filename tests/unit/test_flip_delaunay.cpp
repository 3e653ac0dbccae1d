// FLIPEDGES on a planar point set with s = 0 is Lawson's flip: it ends in a Delaunay
// triangulation (every interior edge passes the empty-circle test).
//
// Two forms of Lawson's property:
//  - from a deliberately bad triangulation (random anti-Lawson flips of a Delaunay
//    one), FLIPEDGES on every edge (flipAllEdges) ends Delaunay on the same points;
//  - incrementally, through SAMPLING (every split is followed by FLIPEDGES on the
//    link edges of the new vertex): a Delaunay start stays Delaunay however many
//    vertices are inserted.
// The checker and the bad start are tested first (the start really is far from
// Delaunay).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "PlaneSurface.hpp"
#include "geometry/Surface.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/PatchRemesher.hpp"
#include "remesh/Remesher.hpp"

using namespace remesh6d;
using Index = TriMesh::Index;
using remesh6d::testing::PlaneSurface;

namespace {

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Circumcentre of a, b, c (not collinear).
Vec2 circumcentre(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - a;
  const double d = 2.0 * (u.x() * v.y() - u.y() * v.x());
  const double uu = u.squaredNorm(), vv = v.squaredNorm();
  return a + Vec2(v.y() * uu - u.y() * vv, u.x() * vv - v.x() * uu) / d;
}

// How far d is inside the circumcircle of abc, relative to the radius:
// 1 - |d - centre| / R (> 0 strictly inside).
double penetration(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 o = circumcentre(a, b, c);
  const double r = (a - o).norm();
  return 1.0 - (d - o).norm() / r;
}

Vec2 xy(const TriMesh& m, Index v) {
  return m.position(v).head<2>();
}

struct DelaunayReport {
  long interiorEdges = 0;
  long violations = 0;  // edges whose opposite vertex is inside by more than the tolerance
  double worst = -1.0;  // largest penetration seen
  // Of the violations: the flip to cd would make an edge longer than both 1.5 L and
  // ab (the length clause FlipEdges.cpp adds to condition (b)); cd is an edge already.
  long longerThanClause = 0;
  long existingDiagonal = 0;
};

// The empty-circle test on every interior edge ab (faces abc and bad): d must not be
// strictly inside the circumcircle of abc (nor c inside that of bad).
DelaunayReport checkDelaunay(const TriMesh& m, double tol = 1e-9, double L = INFINITY) {
  DelaunayReport r;
  for (Index h = 0; h < 3 * m.faceSlots(); ++h) {
    if (!m.faceAlive(TriMesh::face(h))) continue;
    const Index o = m.opposite(h);
    if (o == TriMesh::kInvalid || o < h) continue;
    ++r.interiorEdges;
    const Vec2 a = xy(m, m.from(h)), b = xy(m, m.to(h));
    const Vec2 c = xy(m, m.from(TriMesh::prev(h))), d = xy(m, m.from(TriMesh::prev(o)));
    const double p = std::max(penetration(a, b, c, d), penetration(b, a, d, c));
    r.worst = std::max(r.worst, p);
    if (p > tol) {
      ++r.violations;
      if ((d - c).norm() > std::max(1.5 * L, (b - a).norm())) ++r.longerThanClause;
      const Index vc = m.from(TriMesh::prev(h)), vd = m.from(TriMesh::prev(o));
      if (m.findHalfedge(vc, vd) != TriMesh::kInvalid ||
          m.findHalfedge(vd, vc) != TriMesh::kInvalid)
        ++r.existingDiagonal;
    }
  }
  return r;
}

// Random points in the unit square: the four corners, `perSide` points on each side
// (even spacing jittered by up to a fifth of it, so no four are cocircular and no
// boundary edge is longer than 1.4 / (perSide + 1)) and `inside` random interior
// points at least `gap` apart.
std::vector<Vec2> randomPoints(int perSide, int inside, double gap, unsigned seed) {
  std::mt19937 rng(seed);
  const double step = 1.0 / (perSide + 1);
  std::uniform_real_distribution<double> jitter(-0.2 * step, 0.2 * step);
  std::vector<Vec2> p = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 1; k <= perSide; ++k) {
    p.emplace_back(k * step + jitter(rng), 0.0);
    p.emplace_back(1.0, k * step + jitter(rng));
    p.emplace_back(k * step + jitter(rng), 1.0);
    p.emplace_back(0.0, k * step + jitter(rng));
  }
  std::uniform_real_distribution<double> w(0.05, 0.95);
  while (static_cast<int>(p.size()) < 4 + 4 * perSide + inside) {
    const Vec2 q(w(rng), w(rng));
    bool ok = true;
    for (const Vec2& r : p) ok = ok && (q - r).norm() >= gap;
    if (ok) p.push_back(q);
  }
  return p;
}

// Delaunay triangulation by brute force (points in general position): the
// counter-clockwise triangles whose circumcircle holds no other point.
std::vector<std::array<Index, 3>> bruteForceDelaunay(const std::vector<Vec2>& p) {
  std::vector<std::array<Index, 3>> tris;
  const Index n = static_cast<Index>(p.size());
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j)
      for (Index k = j + 1; k < n; ++k) {
        double o = orient(p[i], p[j], p[k]);
        if (std::abs(o) < 1e-14) continue;
        std::array<Index, 3> t =
            o > 0 ? std::array<Index, 3>{i, j, k} : std::array<Index, 3>{i, k, j};
        bool empty = true;
        for (Index l = 0; l < n && empty; ++l)
          if (l != i && l != j && l != k && penetration(p[t[0]], p[t[1]], p[t[2]], p[l]) > 0)
            empty = false;
        if (empty) tris.push_back(t);
      }
  return tris;
}

TriMesh planarMesh(const std::vector<Vec2>& p, const std::vector<std::array<Index, 3>>& tris) {
  std::vector<TriMesh::Vertex> v;
  for (const Vec2& q : p)
    v.push_back(TriMesh::makeVertex(Vec3(q.x(), q.y(), 0.0), Vec3::UnitZ(), q));
  TriMesh m;
  m.build(std::move(v), tris);
  return m;
}

double totalArea(const TriMesh& m) {
  double a = 0.0;
  for (Index f = 0; f < m.faceSlots(); ++f) {
    if (!m.faceAlive(f)) continue;
    const auto t = m.faceVertices(f);
    a += 0.5 * orient(xy(m, t[0]), xy(m, t[1]), xy(m, t[2]));
  }
  return a;
}

bool allFacesPositive(const TriMesh& m) {
  for (Index f = 0; f < m.faceSlots(); ++f) {
    if (!m.faceAlive(f)) continue;
    const auto t = m.faceVertices(f);
    if (!(orient(xy(m, t[0]), xy(m, t[1]), xy(m, t[2])) > 0)) return false;
  }
  return true;
}

// Makes a triangulation bad: random anti-Lawson flips, each on a strictly convex
// quad whose edge is locally Delaunay, so that the flipped edge is not.
void spoil(TriMesh& m, int flips, unsigned seed) {
  std::mt19937 rng(seed);
  for (int done = 0, tries = 0; done < flips && tries < 100 * flips; ++tries) {
    const Index h = std::uniform_int_distribution<Index>(0, 3 * m.faceSlots() - 1)(rng);
    if (!m.faceAlive(TriMesh::face(h)) || !m.canFlip(h)) continue;
    const Vec2 a = xy(m, m.from(h)), b = xy(m, m.to(h));
    const Vec2 c = xy(m, m.from(TriMesh::prev(h))), d = xy(m, m.from(TriMesh::prev(m.opposite(h))));
    // Strictly convex quad a d b c: the new faces c d b and d c a are positive.
    if (!(orient(c, d, b) > 1e-6 && orient(d, c, a) > 1e-6)) continue;
    if (penetration(a, b, c, d) > 0) continue;  // already non-Delaunay
    m.flip(h);
    ++done;
  }
}

}  // namespace

TEST_CASE("flip delaunay: the checker and the bad start") {
  const std::vector<Vec2> p = randomPoints(6, 40, 0.06, 7);
  const auto tris = bruteForceDelaunay(p);
  TriMesh m = planarMesh(p, tris);
  REQUIRE(m.validate() == "");
  CHECK(m.eulerCharacteristic() == 1);
  CHECK(totalArea(m) == doctest::Approx(1.0).epsilon(1e-12));  // covers the square once
  const DelaunayReport good = checkDelaunay(m);
  MESSAGE("brute-force Delaunay: " << m.numFaces() << " triangles, " << good.interiorEdges
                                   << " interior edges, worst penetration " << good.worst);
  CHECK(good.violations == 0);

  spoil(m, 400, 11);
  REQUIRE(m.validate() == "");
  CHECK(allFacesPositive(m));
  const DelaunayReport bad = checkDelaunay(m);
  MESSAGE("spoiled: " << bad.violations << " of " << bad.interiorEdges
                      << " interior edges fail the empty-circle test, worst " << bad.worst);
  CHECK(bad.violations >= bad.interiorEdges / 4);
}

// Lawson's incremental property through SAMPLING: s = 0 on a plane, a Delaunay
// start of random points with the boundary locked by construction; every edge longer
// than 1.5 L is split at its midpoint and followed by FLIPEDGES on the link edges of
// the new vertex. The result must still be Delaunay.
TEST_CASE("flip delaunay: SAMPLING's insertions with FLIPEDGES keep a planar mesh Delaunay") {
  const PlaneSurface plane;
  for (const unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const std::vector<Vec2> p = randomPoints(20, 30, 0.08, seed);
    TriMesh m = planarMesh(p, bruteForceDelaunay(p));
    REQUIRE(checkDelaunay(m).violations == 0);
    const Index before = m.numVertices();
    RemeshOptions o;
    o.anisotropy = 0.0;
    o.scale = 1.0;
    // 1.5 L = 0.075 is above every boundary edge (<= 1.4 / 21): only interior edges,
    // ~0.15 long at the start, are split, a few times over.
    o.targetLength = 0.05;
    PatchRemesher remesher(m, plane, o);
    remesher.sampling();
    const RemeshStats& st = remesher.stats();
    CHECK(m.validate() == "");
    CHECK(m.eulerCharacteristic() == 1);
    CHECK(allFacesPositive(m));
    CHECK(totalArea(m) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(st.flipGuardHits == 0);
    CHECK(st.splits > 0);
    const DelaunayReport r = checkDelaunay(m, 1e-9, o.targetLength);
    double shortest = INFINITY, longest = 0.0;
    for (Index h = 0; h < 3 * m.faceSlots(); ++h)
      if (m.faceAlive(TriMesh::face(h))) {
        const double l = (m.position(m.to(h)) - m.position(m.from(h))).norm();
        shortest = std::min(shortest, l);
        longest = std::max(longest, l);
      }
    MESSAGE("seed " << seed << ": edges " << shortest / o.targetLength << " L to "
                    << longest / o.targetLength << " L; of the violations, " << r.longerThanClause
                    << " would flip to an edge longer than max(1.5 L, |ab|), " << r.existingDiagonal
                    << " have their other diagonal already");
    MESSAGE("seed " << seed << ": " << before << " -> " << m.numVertices() << " vertices, "
                    << st.splits << " splits, " << st.flips << " flips; " << r.violations << " of "
                    << r.interiorEdges
                    << " interior edges fail the empty-circle test (worst penetration " << r.worst
                    << ")");
    CHECK(r.violations == 0);
  }
}

// FLIPEDGES (Fig. 5) with every unlocked edge of the mesh on the stack, through
// `flipAllEdges` (remesh/Remesher.hpp), on a fixed point set.
TEST_CASE("flip delaunay: FLIPEDGES from a bad triangulation ends Delaunay (Lawson)") {
  const PlaneSurface plane;
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    CAPTURE(seed);
    const std::vector<Vec2> p = randomPoints(6, 60, 0.05, seed);
    TriMesh m = planarMesh(p, bruteForceDelaunay(p));
    spoil(m, 600, seed + 100);
    const DelaunayReport bad = checkDelaunay(m);
    REQUIRE(bad.violations > 0);
    const Index vertices = m.numVertices(), faces = m.numFaces();
    RemeshOptions o;
    o.anisotropy = 0.0;
    o.targetLength = 10.0;  // 1.5 L beyond every edge: the length clause never bites
    // With the default flip budget first (on a copy), then with a generous one.
    TriMesh copy = m;
    const RemeshStats defaults = flipAllEdges(copy, plane, o);
    const DelaunayReport rd = checkDelaunay(copy);
    MESSAGE("seed " << seed << ", default budget " << o.flipBudgetPerEdge << ": " << defaults.flips
                    << " flips, " << defaults.flipGuardHits << " guard hits, " << rd.violations
                    << " non-Delaunay edges left");
    CHECK(defaults.flipGuardHits == 0);
    CHECK(rd.violations == 0);
    o.flipBudgetPerEdge = 1000;
    const RemeshStats st = flipAllEdges(m, plane, o);
    CHECK(m.validate() == "");
    CHECK(m.numVertices() == vertices);  // same point set, only flips
    CHECK(m.numFaces() == faces);
    CHECK(st.splits == 0);
    CHECK(st.collapses == 0);
    CHECK(st.moves == 0);
    CHECK(st.flipGuardHits == 0);
    CHECK(allFacesPositive(m));
    CHECK(totalArea(m) == doctest::Approx(1.0).epsilon(1e-12));
    const DelaunayReport r = checkDelaunay(m);
    MESSAGE("seed " << seed << ": " << bad.violations << " -> " << r.violations
                    << " non-Delaunay edges of " << r.interiorEdges << " after " << st.flips
                    << " flips (worst penetration " << r.worst << ")");
    CHECK(r.violations == 0);
  }
}
