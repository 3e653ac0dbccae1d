// Marching tetrahedra on a Kuhn (Freudenthal) split of a regular grid.
//
// Every cube is cut into the six tetrahedra 0 -> e_a -> e_a + e_b -> (1,1,1) along
// its main diagonal. Each tetrahedron's corners, read as bit sets (bit 0 = x,
// bit 1 = y, bit 2 = z), form a chain c0 < c1 < c2 < c3 under inclusion, and the
// same split is used in every cube, so the triangulation is conforming: a shared
// cube face is cut by the same diagonal from both sides. The level set of the
// piecewise-linear interpolant on a conforming triangulation is a closed
// 2-manifold as long as no node value is exactly zero, which the nudge below
// guarantees, and the surface stays off the grid boundary, which the box margin
// guarantees.

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "initial/InitialMesh.hpp"

namespace remesh6d {

namespace {

// Corner codes of the six tetrahedra, ordered so that each is positively oriented
// (det(v1 - v0, v2 - v0, v3 - v0) > 0). The chain for axis permutation (a, b, c)
// has the sign of the permutation, so odd permutations have v1 and v2 swapped.
constexpr int kTets[6][4] = {
    {0, 1, 3, 7},  // (x, y, z) even
    {0, 5, 1, 7},  // (x, z, y) odd, swapped
    {0, 3, 2, 7},  // (y, x, z) odd, swapped
    {0, 2, 6, 7},  // (y, z, x) even
    {0, 4, 5, 7},  // (z, x, y) even
    {0, 6, 4, 7},  // (z, y, x) odd, swapped
};

// For a positively oriented tetrahedron, the face opposite vertex i listed so that
// its normal points away from i.
constexpr int kOppositeFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// Keeps interpolated vertices off the grid nodes: a crossing at t = 0 would put
// vertices of several edges at the same point and produce zero-area triangles.
// The cost is a displacement of at most this fraction of an edge.
constexpr double kMinEdgeFraction = 1e-3;

bool isEvenPermutation(const int p[4]) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (p[i] > p[j]) ++inversions;
  return inversions % 2 == 0;
}

class Extractor {
 public:
  Extractor(const std::function<double(const Vec3&)>& implicit, const BoundingBox& box, int cells)
      : cells_(cells < 1 ? 1 : cells), nodes_(cells_ + 1) {
    // The margin keeps the surface strictly inside so that every boundary node is
    // outside and the extracted surface is closed; a flat box still gets a margin
    // from its largest dimension.
    const Vec3 size = box.size();
    const double floorMargin = 0.05 * size.maxCoeff();
    for (int a = 0; a < 3; ++a) {
      const double margin = std::max(0.05 * size[a], floorMargin);
      origin_[a] = box.min[a] - margin;
      step_[a] = (size[a] + 2.0 * margin) / cells_;
    }
    if (!(step_.minCoeff() > 0.0)) step_ = Vec3::Constant(1.0 / cells_);

    values_.resize(static_cast<size_t>(nodes_) * nodes_ * nodes_);
    for (int k = 0; k < nodes_; ++k)
      for (int j = 0; j < nodes_; ++j)
        for (int i = 0; i < nodes_; ++i) {
          double v = implicit(nodePosition(i, j, k));
          // Exact zeros make the sign test ambiguous; counting them as outside
          // is a consistent tie-break shared by every tetrahedron at the node.
          if (v == 0.0) v = 1e-300;
          values_[nodeIndex(i, j, k)] = v;
        }
  }

  TriangleSoup run() {
    edgeVertex_.reserve(static_cast<size_t>(cells_) * cells_ * 8);
    for (int k = 0; k < cells_; ++k)
      for (int j = 0; j < cells_; ++j)
        for (int i = 0; i < cells_; ++i) processCube(i, j, k);
    return std::move(soup_);
  }

 private:
  size_t nodeIndex(int i, int j, int k) const {
    return static_cast<size_t>(i) +
           static_cast<size_t>(nodes_) * (j + static_cast<size_t>(nodes_) * k);
  }
  Vec3 nodePosition(int i, int j, int k) const {
    return origin_ + Vec3(i * step_[0], j * step_[1], k * step_[2]);
  }

  void processCube(int i, int j, int k) {
    double f[8];
    int negatives = 0;
    for (int c = 0; c < 8; ++c) {
      f[c] = values_[nodeIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
      if (f[c] < 0.0) ++negatives;
    }
    if (negatives == 0 || negatives == 8) return;
    for (const auto& tet : kTets) processTet(i, j, k, tet, f);
  }

  void processTet(int i, int j, int k, const int corner[4], const double f[8]) {
    int negMask = 0;
    for (int v = 0; v < 4; ++v)
      if (f[corner[v]] < 0.0) negMask |= 1 << v;
    const int negCount = __builtin_popcount(negMask);
    if (negCount == 0 || negCount == 4) return;

    auto vertex = [&](int a, int b) { return edgeVertex(i, j, k, corner[a], corner[b], f); };

    if (negCount == 1 || negCount == 3) {
      // The lone vertex is the one whose sign differs from the other three.
      const int loneMask = negCount == 1 ? negMask : (~negMask & 0xF);
      const int lone = __builtin_ctz(loneMask);
      const int* face = kOppositeFace[lone];
      int t0 = vertex(lone, face[0]), t1 = vertex(lone, face[1]), t2 = vertex(lone, face[2]);
      // This orientation points away from the lone vertex, i.e. outward exactly
      // when the lone vertex is the inside one.
      if (negCount == 3) std::swap(t1, t2);
      soup_.triangles.push_back({t0, t1, t2});
      return;
    }

    // Two inside (a, b), two outside (c, d), ordered as an even permutation; then
    // the quad (ac, ad, bd, bc) has its normal from {a, b} towards {c, d}.
    int p[4];
    int n = 0, m = 2;
    for (int v = 0; v < 4; ++v) p[(negMask >> v) & 1 ? n++ : m++] = v;
    if (!isEvenPermutation(p)) std::swap(p[2], p[3]);
    const int ac = vertex(p[0], p[2]), ad = vertex(p[0], p[3]);
    const int bd = vertex(p[1], p[3]), bc = vertex(p[1], p[2]);
    // The diagonal lies inside this tetrahedron only, so either choice keeps the
    // surface manifold; the shorter one gives better-shaped triangles.
    const auto& P = soup_.points;
    if ((P[ac] - P[bd]).squaredNorm() <= (P[ad] - P[bc]).squaredNorm()) {
      soup_.triangles.push_back({ac, ad, bd});
      soup_.triangles.push_back({ac, bd, bc});
    } else {
      soup_.triangles.push_back({ac, ad, bc});
      soup_.triangles.push_back({ad, bd, bc});
    }
  }

  // The vertex on the grid edge between cube corners u and v. Tetrahedron edges
  // join a corner to a superset of it, so the edge is keyed by its lower node and
  // the bit set of its direction; computing the point from that lower node makes
  // the result bit-identical whichever cube asks first.
  int edgeVertex(int i, int j, int k, int u, int v, const double f[8]) {
    if ((u & v) != u) std::swap(u, v);
    const int li = i + (u & 1), lj = j + ((u >> 1) & 1), lk = k + ((u >> 2) & 1);
    const int dir = u ^ v;
    const uint64_t key = static_cast<uint64_t>(nodeIndex(li, lj, lk)) * 8 + dir;
    auto [it, inserted] = edgeVertex_.try_emplace(key, static_cast<int>(soup_.points.size()));
    if (inserted) {
      const double fu = f[u], fv = f[v];
      double t = fu / (fu - fv);
      t = std::min(std::max(t, kMinEdgeFraction), 1.0 - kMinEdgeFraction);
      const Vec3 pu = nodePosition(li, lj, lk);
      const Vec3 pv = nodePosition(li + (dir & 1), lj + ((dir >> 1) & 1), lk + ((dir >> 2) & 1));
      soup_.points.push_back(pu + t * (pv - pu));
    }
    return it->second;
  }

  int cells_;
  int nodes_;
  Vec3 origin_ = Vec3::Zero();
  Vec3 step_ = Vec3::Zero();
  std::vector<double> values_;
  std::unordered_map<uint64_t, int> edgeVertex_;
  TriangleSoup soup_;
};

}  // namespace

// Zero-area triangles cannot arise: with every crossing strictly inside its edge
// (kMinEdgeFraction), no three vertices of one tetrahedron's patch are collinear,
// so nothing is dropped and closedness is never put at risk.
TriangleSoup marchingTetrahedra(const std::function<double(const Vec3&)>& implicit,
                                const BoundingBox& box, int cells) {
  return Extractor(implicit, box, cells).run();
}

}  // namespace remesh6d
