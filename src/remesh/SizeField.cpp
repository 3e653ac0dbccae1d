// The local target length of the patch stage. L everywhere, except next to
// feature curves whose edges are shorter than L / 2 (a narrow neighbour set
// their spacing, see resampleCurve): there the target is that edge length,
// growing away from the curve by kSizeGradation per unit of 6D distance, as MMG's
// hgrad or Gmsh's extension of boundary sizes. Without it a patch goes from
// 0.1 L edges on its boundary to L edges one triangle in, and the triangles
// along the boundary are caps and needles (a 0.05-thick plate: 58% of the top's
// triangles above theta_min / 2).
#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

#include "remesh/GradedSizes.hpp"
#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
// The longest edge SAMPLING leaves over the shortest OPTIMIZING keeps.
constexpr double kLockedRatio = kLongEdge / kShortEdge;
}  // namespace

void PatchRemesher::initSizes() {
  const double target = options_.targetLength;
  size_.assign(static_cast<std::size_t>(mesh_.vertexSlots()), target);
  // The locked edges that set sizes: into a conical point (zero normal,
  // Metric6D) the length is the 3D one, not the 6D spacing the curve stage
  // chose along the curve.
  const auto forEachLockedEdge = [&](auto&& fn) {
    for (Index f = 0; f < mesh_.faceSlots(); ++f) {
      if (!mesh_.faceAlive(f)) continue;
      for (int i = 0; i < 3; ++i) {
        const Index h = 3 * f + i;
        if (!mesh_.isLockedEdge(h)) continue;
        const Index a = mesh_.from(h), b = mesh_.to(h);
        if (mesh_.normal(a).squaredNorm() == 0.0 || mesh_.normal(b).squaredNorm() == 0.0) continue;
        fn(a, b, length(a, b));
      }
    }
  };
  // A locked edge cannot be split: the triangle on it needs an apex about its
  // length away, so a vertex of it gets no size below kLockedRatio times less.
  // Where a CAD curve much shorter than its neighbour meets it (block.stp: a
  // 0.006 curve next to 0.77 edges, L = 6.1), the size of the short one would
  // make SAMPLING split, again and again, the edges from the long one's ends,
  // each split halving the distance of a new vertex to the long edge: slivers
  // by the thousand piled into the corner. With the bound the corner has a few
  // needles at the short curve, which no size can avoid there.
  std::vector<double> longest(size_.size(), 0.0);
  forEachLockedEdge([&](Index a, Index b, double l) {
    longest[a] = std::max(longest[a], l);
    longest[b] = std::max(longest[b], l);
  });
  using Entry = std::pair<double, Index>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;
  forEachLockedEdge([&](Index a, Index b, double l) {
    if (l >= shortLength_) return;
    for (const Index v : {a, b}) {
      // Never zero: a zero-length locked edge would make every ratio to the
      // target infinite (or NaN) in SAMPLING.
      const double s = std::max(
          {l, longest[v] / kLockedRatio, options_.minEdgeLength, 1e-9 * options_.targetLength});
      if (s < size_[v]) {
        size_[v] = s;
        front.emplace(s, v);
      }
    }
  });
  // A conical point (zero normal) sets the size of its shortest edge: its fan
  // needs triangles as narrow as they are long, since the normals around it
  // differ by the apex's spread whatever the distance. With L there, the fan's
  // far edges are long in 6D and its sides short in 3D, and the triangle
  // between two curve nodes next to it has a 6D angle of 0 (crankarm.brep's
  // surfaces 40 and 46: sides 1.25, 1.25 and 9.77).
  for (Index v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!mesh_.vertexAlive(v) || mesh_.normal(v).squaredNorm() != 0.0) continue;
    double shortest = INFINITY;
    mesh_.forEachNeighbour(v, [&](Index w) { shortest = std::min(shortest, length(v, w)); });
    const double s = std::max({shortest, options_.minEdgeLength, 1e-9 * options_.targetLength});
    if (std::isfinite(s) && s < size_[v]) {
      size_[v] = s;
      front.emplace(s, v);
    }
  }
  // Dijkstra over the edges: size(w) <= size(v) + kSizeGradation |vw|.
  while (!front.empty()) {
    const auto [s, v] = front.top();
    front.pop();
    if (s > size_[v]) continue;
    mesh_.forEachOutgoing(v, [&](Index h) {
      const Index w = mesh_.to(h);
      const double candidate = s + kSizeGradation * length(v, w);
      if (candidate < size_[w]) {
        size_[w] = candidate;
        front.emplace(candidate, w);
      }
    });
  }
}

void PatchRemesher::setSizeOfSplit(Index v) {
  if (size_.empty()) return;
  if (static_cast<std::size_t>(v) >= size_.size())
    size_.resize(2 * static_cast<std::size_t>(v) + 16, options_.targetLength);
  // The same bound as the initial propagation, from the new neighbours: the
  // mean of the split edge's ends would stretch the fine zone along the long
  // edges of the coarse initial mesh (a torus fillet of fridge_opened: 32,000
  // triangles where 6,000 do).
  double s = options_.targetLength;
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index w = mesh_.to(h);
    s = std::min(s, size_[w] + kSizeGradation * length(v, w));
  });
  size_[v] = s;
}

}  // namespace remesh6d
