// The local target length of the patch stage. L everywhere, except next to
// feature curves whose edges are shorter than L / 2 (a narrow neighbour set
// their spacing, see resampleCurve): there the target is that edge length,
// growing away from the curve by kGradation per unit of 6D distance, as MMG's
// hgrad or Gmsh's extension of boundary sizes. Without it a patch goes from
// 0.1 L edges on its boundary to L edges one triangle in, and the triangles
// along the boundary are caps and needles (a 0.05-thick plate: 58% of the top's
// triangles above theta_min / 2).
#include <functional>
#include <queue>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
constexpr double kGradation = 0.3;
}  // namespace

void PatchRemesher::initSizes() {
  const double target = options_.targetLength;
  size_.assign(static_cast<std::size_t>(mesh_.vertexSlots()), target);
  using Entry = std::pair<double, Index>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> front;
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      if (!mesh_.isLockedEdge(h)) continue;
      const Index a = mesh_.from(h), b = mesh_.to(h);
      // Into a conical point (zero normal, Metric6D) the length is the 3D one,
      // not the 6D spacing the curve stage chose along the curve.
      if (mesh_.normal(a).squaredNorm() == 0.0 || mesh_.normal(b).squaredNorm() == 0.0) continue;
      const double l = length(a, b);
      if (l >= shortLength_) continue;
      for (const Index v : {a, b})
        if (l < size_[v]) {
          size_[v] = l;
          front.emplace(l, v);
        }
    }
  }
  // Dijkstra over the edges: size(w) <= size(v) + kGradation |vw|.
  while (!front.empty()) {
    const auto [s, v] = front.top();
    front.pop();
    if (s > size_[v]) continue;
    mesh_.forEachOutgoing(v, [&](Index h) {
      const Index w = mesh_.to(h);
      const double candidate = s + kGradation * length(v, w);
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
    s = std::min(s, size_[w] + kGradation * length(v, w));
  });
  size_[v] = s;
}

}  // namespace remesh6d
