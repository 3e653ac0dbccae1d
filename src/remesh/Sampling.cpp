// SAMPLING (Fig. 7 of the paper):
//   while Q is non-empty: pop f; e := the longest edge of f;
//     if |e|_6d > 1.5 L: split e at the surface point closest to its midpoint; update Q.
// Feature and boundary edges are never split here (the curve stage sampled them),
// so "longest" means the longest edge that may be split.
#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

void PatchRemesher::sampling() {
  std::vector<Index> queue;
  queue.reserve(2 * static_cast<std::size_t>(mesh_.faceSlots()));
  for (Index f = 0; f < mesh_.faceSlots(); ++f)
    if (mesh_.faceAlive(f)) queue.push_back(f);

  recordTouched_ = true;
  std::size_t head = 0;
  while (head < queue.size()) {
    const Index f = queue[head++];
    if (!mesh_.faceAlive(f)) continue;
    Index longest = TriMesh::kInvalid;
    double longestLength = longLength_;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      if (mesh_.isLockedEdge(h)) continue;
      const double l = length(mesh_.from(h), mesh_.to(h));
      if (l > longestLength) {
        longestLength = l;
        longest = h;
      }
    }
    if (longest == TriMesh::kInvalid) continue;

    touchedFaces_.clear();
    const Index v = splitEdge(longest);
    if (v == TriMesh::kInvalid) continue;
    // Update Q: the faces around the new vertex and those the flips changed.
    mesh_.forEachOutgoing(v, [&](Index h) { queue.push_back(TriMesh::face(h)); });
    queue.insert(queue.end(), touchedFaces_.begin(), touchedFaces_.end());
    // Keep the queue's memory proportional to the mesh, not to the work done.
    if (head > queue.size() / 2 && head > 4096) {
      queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head));
      head = 0;
    }
  }
  recordTouched_ = false;
  touchedFaces_.clear();
}

}  // namespace remesh6d
