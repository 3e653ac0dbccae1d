// A compact triangle mesh with adjacency, and the four local operations of
// Section 4.3: flip an edge, split an edge, collapse an edge, move a vertex.
//
// Storage is flat arrays indexed by int32. Half-edge h = 3 f + i of face f runs
// from corner i to corner (i + 1) % 3; opposite(h) is the twin half-edge in the
// neighbouring face, or kInvalid on the boundary. Removed faces and vertices are
// marked dead and recycled by later splits; compact() squeezes them out.
//
// Every operation keeps the mesh an oriented 2-manifold (with boundary) and
// refuses, returning false, what would break it. Geometry beyond the 3D fold test
// (surface normals, 6D quality) is the remesher's business.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

class TriMesh {
 public:
  using Index = std::int32_t;
  static constexpr Index kInvalid = -1;

  enum VertexFlag : std::uint8_t { kLocked = 1, kDead = 2 };

  struct Vertex {
    Vec3 x;            // position in R^3
    Vec3 n;            // unit surface normal at x
    Vec2 uv;           // surface parameters of x (the next projection's hint)
    Index halfedge;    // an outgoing half-edge; the boundary one on the boundary
    std::int32_t tag;  // caller's id (e.g. a CAD node), -1 for vertices made here
    std::uint8_t flags;
  };

  TriMesh() = default;

  // Builds the mesh from vertices and counter-clockwise triangles. Throws
  // std::invalid_argument when the triangles are not an oriented manifold
  // (an edge used twice in the same direction or by more than two faces).
  void build(std::vector<Vertex> vertices, const std::vector<std::array<Index, 3>>& triangles);

  static Vertex makeVertex(const Vec3& x, const Vec3& n, const Vec2& uv, std::int32_t tag = -1) {
    return Vertex{x, n, uv, kInvalid, tag, 0};
  }

  // ---- sizes (dead elements excluded) and raw slots --------------------------
  Index numVertices() const { return numVertices_; }
  Index numFaces() const { return numFaces_; }
  Index vertexSlots() const { return static_cast<Index>(vertices_.size()); }
  Index faceSlots() const { return static_cast<Index>(he_.size() / 3); }
  bool faceAlive(Index f) const { return he_[3 * f].corner != kInvalid; }
  bool vertexAlive(Index v) const { return !(vertices_[v].flags & kDead); }

  // ---- vertices ---------------------------------------------------------------
  const Vertex& vertex(Index v) const { return vertices_[v]; }
  const Vec3& position(Index v) const { return vertices_[v].x; }
  const Vec3& normal(Index v) const { return vertices_[v].n; }
  bool isLocked(Index v) const { return vertices_[v].flags & kLocked; }
  void lockVertex(Index v) { vertices_[v].flags |= kLocked; }
  void unlockVertex(Index v) { vertices_[v].flags &= static_cast<std::uint8_t>(~kLocked); }
  bool isBoundaryVertex(Index v) const {
    const Index h = vertices_[v].halfedge;
    return h != kInvalid && he_[h].opposite == kInvalid;
  }

  // ---- half-edges ---------------------------------------------------------------
  static Index face(Index h) { return h / 3; }
  static Index next(Index h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static Index prev(Index h) { return h - h % 3 + (h % 3 + 2) % 3; }
  Index opposite(Index h) const { return he_[h].opposite; }
  Index from(Index h) const { return he_[h].corner; }
  Index to(Index h) const { return he_[next(h)].corner; }
  bool isBoundaryEdge(Index h) const { return he_[h].opposite == kInvalid; }
  // Feature edges (curves) and boundary edges are never flipped, split or collapsed.
  bool isLockedEdge(Index h) const { return edgeLocked_[h] || he_[h].opposite == kInvalid; }
  void lockEdge(Index h);
  Index corner(Index f, int i) const { return he_[3 * f + i].corner; }
  std::array<Index, 3> faceVertices(Index f) const {
    return {he_[3 * f].corner, he_[3 * f + 1].corner, he_[3 * f + 2].corner};
  }

  // Half-edge from a to b, or kInvalid when there is no such edge.
  Index findHalfedge(Index a, Index b) const;

  // Calls fn(h) for each half-edge h going out of v, in counter-clockwise order,
  // starting at the boundary for boundary vertices.
  template <class Fn>
  void forEachOutgoing(Index v, Fn&& fn) const {
    const Index start = vertices_[v].halfedge;
    if (start == kInvalid) return;
    Index h = start;
    do {
      fn(h);
      h = he_[prev(h)].opposite;
    } while (h != kInvalid && h != start);
  }
  // The vertex at the end of every outgoing edge (the ring of v); for boundary
  // vertices this includes the last neighbour, reached only by an incoming edge.
  template <class Fn>
  void forEachNeighbour(Index v, Fn&& fn) const {
    Index last = kInvalid;
    forEachOutgoing(v, [&](Index h) {
      fn(to(h));
      last = h;
    });
    if (last != kInvalid && he_[prev(last)].opposite == kInvalid) fn(from(prev(last)));
  }
  Index valence(Index v) const;

  // ---- geometry helpers -----------------------------------------------------------
  Vec3 faceNormal(Index f) const;  // unit (zero for a degenerate face)
  Vec3 centroid(Index f) const;

  // ---- local operations ---------------------------------------------------------------
  // Topological legality, without changing anything.
  bool canFlip(Index h) const;      // interior, unlocked, and the new edge does not exist
  bool canCollapse(Index h) const;  // link condition; from(h) unlocked; not a tetrahedron

  // Replaces faces abc, bad of edge ab = h by cdb, dca. Refuses locked or boundary
  // edges and an edge cd that already exists. Afterwards h runs from c to d.
  bool flip(Index h);

  // Inserts vertex v on edge h (Fig. 6, right): two faces become four (one becomes
  // two on the boundary). Refuses locked edges unless `onFeature`, in which case the
  // two halves inherit the lock (used by the curve stage). Returns the new vertex.
  Index split(Index h, const Vertex& v, bool onFeature = false);

  // Removes from(h), merging it onto to(h) with position unchanged. Refuses when
  // canCollapse fails or a remaining face would fold over (its 3D normal turns by
  // more than 90 degrees). Returns the surviving vertex or kInvalid.
  Index collapse(Index h);

  // Sets a vertex's position, normal and parameters (checks are the caller's).
  void move(Index v, const Vec3& x, const Vec3& n, const Vec2& uv);

  // Removes dead slots; old-to-new vertex index map returned (kInvalid for dead).
  std::vector<Index> compact();

  // Renumbers the vertex slots along a Morton curve of their positions and the face
  // slots in the order of their first vertex, dead slots last: the neighbours of a
  // vertex then sit a few cache lines from it, where insertion order scatters them
  // over the whole mesh. Does nothing and returns false when at most `tolerance`
  // of the live vertices are out of that order; else returns true with
  // (*newVertex)[old] and (*newFace)[old], for the caller's per-slot data.
  bool sortForLocality(double tolerance, std::vector<Index>* newVertex,
                       std::vector<Index>* newFace);

  // Moves block i of a (its elements block i .. block i + block - 1) to block to[i],
  // for i < to.size(), in place (to: a permutation of 0 .. to.size() - 1).
  template <class T, int block = 1>
  static void permuteSlots(std::vector<T>& a, const std::vector<Index>& to) {
    std::vector<bool> done(to.size(), false);
    for (std::size_t i = 0; i < to.size(); ++i) {
      if (done[i]) continue;
      T carried[block];
      for (int k = 0; k < block; ++k) carried[k] = a[block * i + k];
      for (std::size_t j = static_cast<std::size_t>(to[i]); !done[i];
           j = static_cast<std::size_t>(to[j])) {
        for (int k = 0; k < block; ++k) std::swap(carried[k], a[block * j + k]);
        done[j] = true;
      }
    }
  }

  // Full consistency check: twins, orientation, manifold vertices, vertex
  // half-edges, counts. Returns an empty string when valid, else what is wrong.
  std::string validate() const;

  int eulerCharacteristic() const;
  Index numBoundaryEdges() const;

 private:
  Index newFace(Index a, Index b, Index c);
  void setCorners(Index f, Index a, Index b, Index c);
  void link(Index h, Index g);  // make h and g twins (g may be kInvalid)
  void deleteFace(Index f);
  void fixOutgoing(Index v);  // restore the boundary-first invariant of v

  std::vector<Vertex> vertices_;
  // Per half-edge its start corner and its twin, side by side: a walk around a
  // vertex reads both for each face, from one cache line instead of two.
  struct HalfedgeSlot {
    Index corner;    // he_[3f].corner == kInvalid when face f is dead
    Index opposite;  // kInvalid on the boundary
  };
  std::vector<HalfedgeSlot> he_;          // 3 per face
  std::vector<std::uint8_t> edgeLocked_;  // 3 per face, mirrored on twins
  std::vector<Index> freeFaces_;
  std::vector<Index> freeVertices_;
  Index numVertices_ = 0;
  Index numFaces_ = 0;
};

}  // namespace remesh6d
