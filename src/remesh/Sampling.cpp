// SAMPLING (Fig. 7 of the paper):
//   while Q is non-empty: pop f; e := the longest edge of f;
//     if |e|_6d > 1.5 L (the local target, SizeField.cpp): split e at the surface point closest to
//     its midpoint; update Q.
// Feature and boundary edges are never split here (the curve stage sampled them):
// e is the longest of the face's other edges.
//
// A split may be refused (it would invert a face of a crude mesh); such faces are
// retried once the queue is empty, as long as the previous round split something,
// since refining their neighbours usually makes the split possible.
#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
// The split guard: far more splits than the output can hold means a cycle.
constexpr double kSplitBudgetPerTriangle = 20.0;
}  // namespace

void PatchRemesher::sampling() {
  initSizes();
  double area = 0.0;
  std::vector<Index> queue, refused;
  queue.reserve(2 * static_cast<std::size_t>(mesh_.faceSlots()));
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    queue.push_back(f);
    const auto t = mesh_.faceVertices(f);
    area += metric_.area(mesh_.position(t[0]), mesh_.normal(t[0]), mesh_.position(t[1]),
                         mesh_.normal(t[1]), mesh_.position(t[2]), mesh_.normal(t[2]));
  }
  const double equilateral = 0.4330127018922193 * options_.targetLength * options_.targetLength;
  const auto budget = static_cast<std::int64_t>(
      kSplitBudgetPerTriangle * (area / equilateral + static_cast<double>(queue.size())));

  recordTouched_ = true;
  std::int64_t splits = 0;
  for (bool progress = true; progress && !queue.empty();) {
    progress = false;
    std::size_t head = 0;
    while (head < queue.size()) {
      const Index f = queue[head++];
      if (!mesh_.faceAlive(f)) continue;
      // The longest edge relative to its target (the longest edge itself where
      // the target is L everywhere, as in the paper), among those SAMPLING may
      // split: in a strip between two sampled curves a long interior edge may have
      // a longer locked edge in both of its faces.
      Index longest = 3 * f;
      double longestRatio = 0.0;
      for (int i = 0; i < 3; ++i) {
        if (mesh_.isLockedEdge(3 * f + i)) continue;
        const Index a = mesh_.corner(f, i), b = mesh_.corner(f, (i + 1) % 3);
        const double r = length(a, b) / targetOf(a, b);
        if (r > longestRatio) {
          longestRatio = r;
          longest = 3 * f + i;
        }
      }
      if (longestRatio <= kLongEdge) continue;
      if (splits == budget) {
        ++stats_.splitGuardHits;
        queue.clear();
        refused.clear();
        break;
      }

      touchedFaces_.clear();
      const Index v = splitEdge(longest);
      if (v == TriMesh::kInvalid) {
        refused.push_back(f);
        continue;
      }
      ++splits;
      progress = true;
      // Update Q: the faces around the new vertex and those the flips changed.
      mesh_.forEachOutgoing(v, [&](Index h) { queue.push_back(TriMesh::face(h)); });
      queue.insert(queue.end(), touchedFaces_.begin(), touchedFaces_.end());
      // Keep the queue's memory proportional to the mesh, not to the work done.
      if (head > queue.size() / 2 && head > 4096) {
        queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head));
        head = 0;
      }
    }
    queue.swap(refused);
    refused.clear();
  }
  recordTouched_ = false;
  touchedFaces_.clear();
}

}  // namespace remesh6d
