// FLIPEDGES (Fig. 5 of the paper).
//
// An edge ab (faces abc and bad) needs a flip when
//   (a) abc or bad is inverted, or
//   (b) neither is inverted and the smallest 6D angle of cdb and dca is larger than
//       that of abc and bad;
// and it is flippable when
//   (c) cd is not already an edge, and
//   (d) neither cdb nor dca is inverted.
// Edges that need a flip but are not flippable wait on S1 and are tried again as
// long as the previous sweep flipped something. Termination is not proven in the
// paper, so a flip budget bounds every call; hitting it is counted.
//
// One addition to (b): the new edge may not be longer than both 1.5 times its local
// target (1.5 L where the target is L) and the old edge (see below), except at
// s = 0 on a flat quad, where the flip is Lawson's.
//
// One addition to (a): a face within a few degrees of the threshold counts as
// inverted when the flip brings the pair's worse normal closer to the surface's.
// Such a face stands almost across the surface: three points nearly in a row
// across a bend, which the 6D angles see as a fine triangle (on f3's fronts the
// split of its long edge would invert a face, so it was refused and edges of
// 4-18 L stayed: f3 at 128k triangles had a Hausdorff distance of 6.8e-3, 1.0e-4
// with this rule).
#include <algorithm>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
// A flip for quality must gain more than rounding noise, or two equal
// configurations could flip back and forth.
constexpr double kAngleGain = 1e-12;
}  // namespace

void PatchRemesher::flipEdges() {
  const std::size_t budget =
      static_cast<std::size_t>(options_.flipBudgetPerEdge) * stack_.size() + 64;
  std::size_t flips = 0;
  while (!stack_.empty()) {
    std::size_t count = 0;
    while (!stack_.empty()) {
      const auto [a, b] = stack_.back();
      stack_.pop_back();
      if (!mesh_.vertexAlive(a) || !mesh_.vertexAlive(b)) continue;
      Index h = mesh_.findHalfedge(a, b);
      if (h == TriMesh::kInvalid) h = mesh_.findHalfedge(b, a);
      if (h == TriMesh::kInvalid || mesh_.isLockedEdge(h)) continue;
      const Index x = mesh_.from(h), y = mesh_.to(h);  // x y as ab, in h's direction
      const Index c = mesh_.from(TriMesh::prev(h));
      const Index d = mesh_.from(TriMesh::prev(mesh_.opposite(h)));

      const Index f = TriMesh::face(h), g = TriMesh::face(mesh_.opposite(h));
      const double cosF = faceNormalCos(f), cosG = faceNormalCos(g);
      const double worseBefore = std::min(cosF, cosG);
      const bool conditionA = worseBefore < cosInversion_;
      // Nearly inverted: the flip must improve the normals, not the angles (two
      // criteria, each monotone alone, could undo each other's flips).
      const bool nearlyInverted = !conditionA && worseBefore < cosNearlyInverted_;
      bool conditionB = false;
      if (!conditionA && !nearlyInverted) {
        // Compared as cosines: a larger smallest angle is a smaller largest cosine.
        const double before = std::max(minAngleCosine(x, y, c), minAngleCosine(y, x, d));
        const double after = std::max(minAngleCosine(c, d, y), minAngleCosine(d, c, x));
        // A quality flip may not make an edge that SAMPLING would split again: on
        // a curved patch that would undo the split that made c or d, forever. That
        // needs a bulging quad; on a flat one at s = 0 the flip is Lawson's, whose
        // insertions end (and stay Delaunay). At s > 0 a flat quad keeps the rule:
        // there Delaunay's long edges grade the flat regions next to the fronts
        // down (f4 at s = 25, L = 0.5: 160,147 triangles instead of 144,469).
        conditionB = after < before - kAngleGain;
        if (conditionB && length(c, d) > std::max(kLongEdge * targetOf(c, d), length(x, y)) &&
            !(options_.normalWeight() == 0.0 && isFlatQuad(x, y, c, d))) {
          conditionB = false;
          ++stats_.flipRefusedLength;
        }
      }
      if (!conditionA && !conditionB && !nearlyInverted) continue;

      // The flip keeps the face slots: f becomes cdb and g becomes dca.
      const bool topologyValid = mesh_.canFlip(h);
      const double cosCdy = topologyValid ? normalCos(c, d, y) : -1.0;
      const double cosDcx = topologyValid ? normalCos(d, c, x) : -1.0;
      const double worseAfter = std::min(cosCdy, cosDcx);
      if (nearlyInverted && topologyValid && !(worseAfter > worseBefore)) continue;
      // (d); a quality flip may not make a nearly inverted face either, which the
      // rule above would flip back.
      if (!topologyValid || worseAfter < (conditionB ? cosNearlyInverted_ : cosInversion_)) {
        ++stats_.flipDeferred;
        deferred_.emplace_back(a, b);
        continue;
      }
      if (flips == budget) {  // the guard: stop here, leave the rest as it is
        ++stats_.flipGuardHits;
        stats_.flips += static_cast<std::int64_t>(flips);
        stack_.clear();
        deferred_.clear();
        return;
      }
      mesh_.flip(h);
      rememberFace(f, cosCdy);
      rememberFace(g, cosDcx);
      ++flips;
      ++count;
      if (recordTouched_) {
        touchedFaces_.push_back(f);
        touchedFaces_.push_back(g);
      }
      for (const Index v : {x, y, c, d}) markDirty(v);
      pushEdge(x, c);
      pushEdge(c, y);
      pushEdge(y, d);
      pushEdge(d, x);
    }
    if (!deferred_.empty() && count > 0) stack_.swap(deferred_);
    deferred_.clear();
  }
  stats_.flips += static_cast<std::int64_t>(flips);
}

void PatchRemesher::flipAllEdges() {
  for (Index h = 0; h < 3 * mesh_.faceSlots(); ++h) {
    if (!mesh_.faceAlive(TriMesh::face(h)) || mesh_.isLockedEdge(h)) continue;
    if (mesh_.opposite(h) < h) continue;  // each edge once
    pushEdge(mesh_.from(h), mesh_.to(h));
  }
  flipEdges();
}

void PatchRemesher::pushLinkEdges(Index v) {
  markDirty(v);
  mesh_.forEachOutgoing(v, [&](Index h) {
    markDirty(mesh_.to(h));
    const Index n = TriMesh::next(h);
    pushEdge(mesh_.from(n), mesh_.to(n));
  });
}

void PatchRemesher::pushEarEdges(Index v) {
  if (!mesh_.isLocked(v)) return;
  mesh_.forEachOutgoing(v, [&](Index h) {
    if (!mesh_.isLocked(mesh_.to(h)) || !mesh_.isLocked(mesh_.from(TriMesh::prev(h)))) return;
    for (const Index e : {h, TriMesh::next(h), TriMesh::prev(h)})
      if (!mesh_.isLockedEdge(e)) pushEdge(mesh_.from(e), mesh_.to(e));
  });
}

}  // namespace remesh6d
