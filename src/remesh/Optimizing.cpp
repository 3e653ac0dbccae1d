// OPTIMIZING (Fig. 8 of the paper):
//   theta_max := 180 - 2 theta_min
//   collapse too short edges
//   for i in 1..I:
//     for j in 1..J:
//       for k in 1..K: smooth all vertices
//       collapse edges for removing angles < theta_min
//     split edges for removing angles >= theta_max
//   smooth all vertices; collapse edges for removing angles < theta_min  (ours)
//   move the vertices of angles < theta_min / 2 to raise them; collapse
//   the needles left when every face they leave is good                   (ours)
//   split the caps left, smooth, rescue again; keep only if fewer are bad  (ours)
#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

void PatchRemesher::optimizing() {
  collapseShortEdges();
  for (int i = 0; i < options_.outerIterations; ++i) {
    for (int j = 0; j < options_.collapseIterations; ++j) {
      for (int k = 0; k < options_.smoothIterations; ++k) smoothAllVertices();
      collapseSmallAngles();
    }
    splitLargeAngles();
  }
  // The loop ends with splits, whose new vertices sit next to the apex of the cap
  // they split: they leave needles (at s = 5 on f4 the last split round raised the
  // triangles below 15 degrees from 31 to 69) that only the next round's smoothing
  // and collapses would remove. One more sweep of each removes them.
  smoothAllVertices();
  collapseSmallAngles();
  rescueBadTriangles();
  splitBadCaps();
}

// An edge is too short below L / 2; a collapse must not make an edge longer than
// 1.5 L, or SAMPLING's work would be undone.
void PatchRemesher::collapseShortEdges() {
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    for (int i = 0; i < 3 && mesh_.faceAlive(f); ++i) {
      const Index h = 3 * f + i;
      const Index a = mesh_.from(h), b = mesh_.to(h);
      if (mesh_.isLockedEdge(h) || length(a, b) >= kShortEdge * targetOf(a, b)) continue;
      if (collapseEdge(h, longLength_)) i = -1;  // face f may hold new short edges
    }
  }
}

// The edge opposite a face's smallest angle is its shortest; removing it removes
// the angle (a needle). Caps, whose small angles sit beside a long edge, are the
// split's job below.
void PatchRemesher::collapseSmallAngles() {
  for (Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    double angles[3];
    faceAngles(f, angles);
    int smallest = 0;
    for (int i = 1; i < 3; ++i)
      if (angles[i] < angles[smallest]) smallest = i;
    if (angles[smallest] >= minAngle_) continue;
    collapseEdge(3 * f + (smallest + 1) % 3, longLength_);  // the edge opposite corner i
  }
}

void PatchRemesher::splitLargeAngles() {
  const Index slots = mesh_.faceSlots();  // faces made by these splits wait for the next round
  for (Index f = 0; f < slots; ++f) {
    if (!mesh_.faceAlive(f)) continue;
    double angles[3];
    faceAngles(f, angles);
    int largest = 0;
    for (int i = 1; i < 3; ++i)
      if (angles[i] > angles[largest]) largest = i;
    if (angles[largest] < maxAngle_) continue;
    splitEdge(3 * f + (largest + 1) % 3);
  }
}

}  // namespace remesh6d
