// Vertex smoothing (Section 4.3): move v towards the barycentre of its faces with
// a relaxation factor, snap it onto the surface, and keep the move only when it
// improves v's faces (below) and no face inverts; then FLIPEDGES on its link edges.
//
// "Improves" has two meanings. Where a face around v has a smallest 6D angle below
// theta_min / 2 (a bad triangle), the smallest angle around v must grow, as in the
// paper. Elsewhere the sum of the faces' smallest angles must grow while none drops
// below theta_min / 2: raising only the worst angle stops at a local max-min, where
// the mean smallest angle stays low (f4 at L = 0.5: 44.0 degrees at s = 0.1 and
// s = 1; 45.5 and 46.0 with the sum).
//
// The barycentres are weighted by the faces' 6D areas: the 3D part of the 6D
// centroid of v's cell, as a centroidal Voronoi step in R^6 would move it, so the
// smoothing pulls towards 6D, not 3D, isotropy.
#include <cmath>
#include <vector>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
// A move for the sum must gain more than rounding noise (radians).
constexpr double kGain = 1e-12;
// Faces around a vertex whose cosines and link sides are kept between the passes
// of smoothVertex; those of any further faces are computed again.
constexpr int kRingCache = 32;
// Renumber the mesh for locality when more than this fraction of its vertices is
// out of Morton order (about half after SAMPLING; the moves of one sweep alone
// leave 5-15%, which is still local), and only from this size on. The sweeps'
// order changes the mesh: below this size, which all of the unit tests' meshes
// are (at most 75k vertices), the gain is smaller (f3 at 200k triangles: 13% less
// CPU time; at 1M: 35%) and f4 at s = 25 (71k vertices) fell just below its flat-
// region area bound (0.661-0.665 against 0.667; 0.66699 in insertion order).
constexpr double kDisorder = 0.25;
constexpr TriMesh::Index kLocalityMinVertices = 100000;
}  // namespace

void PatchRemesher::smoothAllVertices() {
  dirty_.resize(static_cast<std::size_t>(mesh_.vertexSlots()), 1);
  // The sweep below reads each vertex's ring: in SAMPLING's insertion order the
  // ring is scattered over the mesh (at 1M triangles, over 100 MB), so first bring
  // neighbours together in memory, when the order has decayed (the collapses and
  // splits between sweeps reuse slots anywhere).
  std::vector<Index> newVertex, newFace;
  if (mesh_.numVertices() >= kLocalityMinVertices &&
      mesh_.sortForLocality(kDisorder, &newVertex, &newFace)) {
    TriMesh::permuteSlots(dirty_, newVertex);
    if (!size_.empty()) {
      if (size_.size() < newVertex.size()) size_.resize(newVertex.size(), options_.targetLength);
      TriMesh::permuteSlots(size_, newVertex);
    }
    if (faceNormalCos_.size() < newFace.size()) faceNormalCos_.resize(newFace.size(), kUnknownCos);
    TriMesh::permuteSlots(faceNormalCos_, newFace);
  }
  for (Index v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!dirty_[v] || !mesh_.vertexAlive(v) || mesh_.isLocked(v) || mesh_.isBoundaryVertex(v))
      continue;
    dirty_[v] = 0;
    smoothVertex(v);
  }
}

bool PatchRemesher::smoothVertex(Index v) {
  const TriMesh::Vertex& vv = mesh_.vertex(v);
  Vec3 target = Vec3::Zero();
  double weight = 0.0;
  // Smallest angles as cosines: the worst is the largest cosine.
  double before = -1.0;
  // Squared 6D lengths of v's edges relative to their local targets.
  double shortest = INFINITY, longest = 0.0;
  // Per face: the smallest angle's cosine, and the squared link side bc, which
  // the move does not change.
  double cosBefore[kRingCache], linkSide[kRingCache];
  int k = 0;
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
    const Vec3 &pb = mesh_.position(b), &nb = mesh_.normal(b);
    const Vec3 &pc = mesh_.position(c), &nc = mesh_.normal(c);
    // Each side once, in the argument order of Metric6D::area and minAngleCosine.
    const double lvb = metric_.squaredLength(vv.x, vv.n, pb, nb);
    const double lbc = metric_.squaredLength(pb, nb, pc, nc);
    const double area =
        Metric6D::areaFromSquares(lvb, metric_.squaredLength(vv.x, vv.n, pc, nc), lbc);
    target += area * (vv.x + pb + pc) / 3.0;
    weight += area;
    const double cosine =
        Metric6D::minAngleCosineFromSquares(lbc, metric_.squaredLength(pc, nc, vv.x, vv.n), lvb);
    before = std::max(before, cosine);
    if (k < kRingCache) {
      cosBefore[k] = cosine;
      linkSide[k] = lbc;
    }
    ++k;
    const double tvb = targetOf(v, b);
    shortest = std::min(shortest, lvb / (tvb * tvb));
    longest = std::max(longest, lvb / (tvb * tvb));
  });
  if (!(weight > 0.0)) return false;
  target /= weight;

  const Vec3 goal = vv.x + options_.relaxation * (target - vv.x);
  const Vec2 hint = vv.uv;
  const SurfacePoint q = surface_.closestPoint(goal, &hint);
  // Towards a trim curve the move would end on it, onto a degenerate bound on
  // a neighbour (see splitEdge).
  if (q.trimmed) return false;
  if (landsOnNeighbour(v, q.x)) return false;

  // The cheap test first: the angles (see the top of the file).
  double after = -1.0;
  double shortestAfter = INFINITY, longestAfter = 0.0;
  double cosAfter[kRingCache];
  k = 0;
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
    const Vec3 &pb = mesh_.position(b), &nb = mesh_.normal(b);
    const Vec3 &pc = mesh_.position(c), &nc = mesh_.normal(c);
    const double lqb = metric_.squaredLength(q.x, q.n, pb, nb);
    const double lbc = k < kRingCache ? linkSide[k] : metric_.squaredLength(pb, nb, pc, nc);
    const double cosine =
        Metric6D::minAngleCosineFromSquares(lbc, metric_.squaredLength(pc, nc, q.x, q.n), lqb);
    after = std::max(after, cosine);
    if (k < kRingCache) cosAfter[k] = cosine;
    ++k;
    const double tvb = targetOf(v, b);
    shortestAfter = std::min(shortestAfter, lqb / (tvb * tvb));
    longestAfter = std::max(longestAfter, lqb / (tvb * tvb));
  });
  if (before > cosHalfMinAngle_) {
    if (!(after < before)) return false;
  } else {
    // The sum of angles knows no size: the move may not push an edge of v out of
    // [1/2, 3/2] of its local target (or further out), or the sizes SAMPLING and the collapses set
    // drift (without this, f4's flat-region triangles at L = 0.5 were 2.3 times
    // larger at s = 0.1 than at s = 25).
    if (!(after <= cosHalfMinAngle_)) return false;
    if (longestAfter > std::max(longest, kLongEdge * kLongEdge) ||
        shortestAfter < std::min(shortest, kShortEdge * kShortEdge))
      return false;
    // The acos last, as only a move passing the tests above needs the sums.
    double sumBefore = 0.0, sumAfter = 0.0;
    k = 0;
    mesh_.forEachOutgoing(v, [&](Index h) {
      if (k < kRingCache) {
        sumBefore += std::acos(cosBefore[k]);
        sumAfter += std::acos(cosAfter[k]);
      } else {
        const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
        sumBefore += std::acos(minAngleCosine(v, b, c));
        sumAfter += std::acos(metric_.minAngleCosine(q.x, q.n, mesh_.position(b), mesh_.normal(b),
                                                     mesh_.position(c), mesh_.normal(c)));
      }
      ++k;
    });
    if (!(sumAfter > sumBefore + kGain)) return false;
  }
  bool inverted = false;
  ringCos_.clear();
  mesh_.forEachOutgoing(v, [&](Index h) {
    if (inverted) return;
    const auto& vb = mesh_.vertex(mesh_.to(h));
    const auto& vc = mesh_.vertex(mesh_.from(TriMesh::prev(h)));
    ringCos_.push_back(normalCos(q.x, q.uv, vb.x, vb.uv, vc.x, vc.uv));
    inverted = ringCos_.back() < cosInversion_;
  });
  if (inverted) return false;

  mesh_.move(v, q.x, q.n, q.uv);
  ++stats_.moves;
  // Every face around v was just measured at the new position (same order).
  std::size_t i = 0;
  mesh_.forEachOutgoing(v, [&](Index h) { rememberFace(TriMesh::face(h), ringCos_[i++]); });
  pushLinkEdges(v);
  flipEdges();
  return true;
}

}  // namespace remesh6d
