// After OPTIMIZING (ours, not the paper's): the vertices of the triangles still
// below theta_min / 2 are moved to raise the smallest 6D angle of their faces.
//
// The paper's smoothing moves a vertex towards the 6D centroid of its faces and
// keeps the move only when it helps; next to a CAD corner or a curve whose nodes
// are spaced unlike L, the centroid is often on the wrong side of the worst
// angle, the move is refused, and the bad triangle stays. Here the vertex walks
// instead: a compass search in its tangent plane (eight directions, the step
// halved when none helps), each trial snapped onto the surface from the current
// (u, v), the smallest angle of the ring as the objective (optimisation-based
// smoothing, as in Freitag and Ollivier-Gooch's max-min smoothing). A needle that
// no walk opens is then collapsed, if every face it leaves is good.
#include <algorithm>
#include <cmath>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
constexpr int kSweeps = 3;             // rounds over the bad triangles left
constexpr int kDirections = 8;         // compass directions per trial
constexpr int kMaxTrials = 16;         // trials per vertex (each of kDirections moves)
constexpr double kFirstStep = 0.25;    // of the shortest 3D edge at the vertex
constexpr double kLastStep = 0.01;     // the search ends below this step (same unit)
constexpr double kGain = 1e-12;        // a trial must beat the cosine by more than rounding
constexpr double kNeedleLength = 2.0;  // the longest edge a needle's collapse may leave / target
constexpr int kCapRounds = 3;          // rounds of splitBadCaps
}  // namespace

void PatchRemesher::collectRescueVertices() {
  rescue_.clear();
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    const auto t = mesh_.faceVertices(f);
    if (minAngleCosine(t[0], t[1], t[2]) <= cosHalfMinAngle_) continue;
    for (const Index v : t)
      if (!mesh_.isLocked(v) && !mesh_.isBoundaryVertex(v)) rescue_.push_back(v);
  }
  std::sort(rescue_.begin(), rescue_.end());
  rescue_.erase(std::unique(rescue_.begin(), rescue_.end()), rescue_.end());
}

void PatchRemesher::rescueBadTriangles() {
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    collectRescueVertices();
    if (rescue_.empty()) return;
    bool moved = false;
    for (const Index v : rescue_)
      if (mesh_.vertexAlive(v) && !mesh_.isLocked(v)) moved = raiseSmallestAngle(v) || moved;
    for (Index f = 0; f < mesh_.faceSlots(); ++f)
      if (mesh_.faceAlive(f)) moved = collapseNeedle(f) || moved;
    if (!moved) return;
  }
}

// A needle no move opened: its shortest side is collapsed when every face left
// has its smallest angle above theta_min / 2, even where that leaves an edge up
// to kNeedleLength times its local target (OPTIMIZING stops at 1.5).
bool PatchRemesher::collapseNeedle(Index f) {
  const auto t = mesh_.faceVertices(f);
  if (minAngleCosine(t[0], t[1], t[2]) <= cosHalfMinAngle_) return false;
  Index shortest = TriMesh::kInvalid;
  double best = INFINITY;
  for (int i = 0; i < 3; ++i) {
    const Index h = 3 * f + i;
    const double l = length(mesh_.from(h), mesh_.to(h));
    if (l < best) {
      best = l;
      shortest = h;
    }
  }
  if (mesh_.isLockedEdge(shortest)) return false;
  for (const Index e : {shortest, mesh_.opposite(shortest)}) {
    if (e == TriMesh::kInvalid) continue;
    if (collapseQuality(e, INFINITY, kNeedleLength) >= 0.5 * minAngle_ && collapseOnto(e))
      return true;
  }
  return false;
}

PatchRemesher::Ring PatchRemesher::ringAround(Index v, const Vec3& x, const Vec3& n) const {
  Ring ring;
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
    const double cosine = metric_.minAngleCosine(x, n, mesh_.position(b), mesh_.normal(b),
                                                 mesh_.position(c), mesh_.normal(c));
    ring.worst = std::max(ring.worst, cosine);
    if (cosine > cosHalfMinAngle_) ++ring.bad;
  });
  return ring;
}

// The patch stage's last resort on a patch below the quality asked, which counts
// bad triangles: the rescue's walks with the ring's count of bad faces as the
// first objective (the max-min walk can push a good face below theta_min / 2
// while it raises the worst one), no needle collapses, and each sweep kept only
// when the patch has fewer bad triangles and no more inverted faces after it.
// On every patch, that objective traded two bad triangles of 10 degrees for one
// of 3 (docs/method.md); here it runs only where the count decides.
void PatchRemesher::rescueCountingBad() {
  countFirst_ = true;
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    const auto [bad, inverted] = countBadFaces();
    if (bad == 0) break;
    collectRescueVertices();
    if (rescue_.empty()) break;
    saveRound();
    for (const Index v : rescue_)
      if (mesh_.vertexAlive(v) && !mesh_.isLocked(v)) raiseSmallestAngle(v);
    const auto [badAfter, invertedAfter] = countBadFaces();
    if (badAfter < bad && invertedAfter <= inverted) continue;
    restoreRound();
    break;
  }
  countFirst_ = false;
}

bool PatchRemesher::raiseSmallestAngle(Index v) {
  const TriMesh::Vertex start = mesh_.vertex(v);
  if (start.n.squaredNorm() == 0.0) return false;  // a conical point: no tangent plane
  const Ring first = ringAround(v, start.x, start.n);
  double worst = first.worst;
  if (worst <= cosHalfMinAngle_) return false;
  // The max-min walk compares the worst angles alone.
  int bad = countFirst_ ? first.bad : 0;
  double shortest = INFINITY;
  mesh_.forEachOutgoing(v, [&](Index h) {
    shortest = std::min(shortest, (mesh_.position(mesh_.to(h)) - start.x).norm());
  });
  if (!(shortest > 0.0) || !std::isfinite(shortest)) return false;

  SurfacePoint at{start.x, start.n, start.uv, false};
  double step = kFirstStep * shortest;
  for (int trial = 0; trial < kMaxTrials && step > kLastStep * shortest; ++trial) {
    // A tangent frame at the current point.
    const Vec3 n = at.n;
    const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = n.cross(seed).normalized();
    const Vec3 e2 = n.cross(e1);
    SurfacePoint best;
    double bestWorst = worst - kGain;
    int bestBad = bad;
    bool found = false;
    for (int d = 0; d < kDirections; ++d) {
      const double phi = 2.0 * kPi * d / kDirections;
      const Vec3 goal = at.x + step * (std::cos(phi) * e1 + std::sin(phi) * e2);
      const SurfacePoint q = surface_.closestPoint(goal, &at.uv);
      if (q.trimmed || q.n.squaredNorm() == 0.0) continue;
      if (landsOnNeighbour(v, q.x)) continue;
      const Ring ring = ringAround(v, q.x, q.n);
      const double w = ring.worst;
      const int b = countFirst_ ? ring.bad : 0;
      if (b < bestBad || (b == bestBad && w < bestWorst)) {
        bestWorst = w;
        bestBad = b;
        best = q;
        found = true;
      }
    }
    bool inverted = !found;
    if (found) {
      mesh_.forEachOutgoing(v, [&](Index h) {
        if (inverted) return;
        const auto& vb = mesh_.vertex(mesh_.to(h));
        const auto& vc = mesh_.vertex(mesh_.from(TriMesh::prev(h)));
        inverted = normalCos(best.x, best.uv, vb.x, vb.uv, vc.x, vc.uv) < cosNearlyInverted_;
      });
    }
    if (inverted) {
      step *= 0.5;
      continue;
    }
    at = best;
    worst = bestWorst;
    bad = bestBad;
    if (worst <= cosHalfMinAngle_) break;  // good enough: no longer bad
  }
  if ((at.x - start.x).squaredNorm() == 0.0) return false;
  mesh_.move(v, at.x, at.n, at.uv);
  ++stats_.moves;
  forgetFacesAround(v);
  markDirty(v);
  pushLinkEdges(v);
  flipEdges();
  return true;
}

std::pair<long, long> PatchRemesher::countBadFaces() {
  long bad = 0, inverted = 0;
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    const auto t = mesh_.faceVertices(f);
    if (minAngleCosine(t[0], t[1], t[2]) > cosHalfMinAngle_) ++bad;
    if (isFaceInverted(f)) ++inverted;
  }
  return {bad, inverted};
}

// OPTIMIZING's split rounds come before its last smoothing and collapses, which
// make caps again: at its end, 66 of the 92 caps of one of fridge_opened's patches
// could still be split. Each round here splits the long edge of every cap below
// theta_min / 2, smooths, and runs the rescue again; a split next to the cap's
// apex makes two needles, so the round is kept only when the patch then has fewer
// bad triangles and no more inverted faces, and otherwise undone.
void PatchRemesher::splitBadCaps() {
  for (int round = 0; round < kCapRounds; ++round) {
    const auto [bad, inverted] = countBadFaces();
    if (bad == 0) return;
    saveRound();
    long splits = 0;
    const Index slots = mesh_.faceSlots();  // the faces the splits make wait for the next round
    for (Index f = 0; f < slots; ++f) {
      if (!mesh_.faceAlive(f)) continue;
      double angles[3];
      faceAngles(f, angles);
      const int largest = static_cast<int>(std::max_element(angles, angles + 3) - angles);
      if (angles[largest] < maxAngle_ || *std::min_element(angles, angles + 3) >= 0.5 * minAngle_)
        continue;
      if (splitEdge(3 * f + (largest + 1) % 3) != TriMesh::kInvalid) ++splits;
    }
    if (splits == 0) return;
    smoothAllVertices();
    rescueBadTriangles();
    const auto [badAfter, invertedAfter] = countBadFaces();
    if (badAfter < bad && invertedAfter <= inverted) continue;
    restoreRound();
    return;
  }
}

}  // namespace remesh6d
