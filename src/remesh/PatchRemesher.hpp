// The patch stage of the method: one object per patch, holding the mesh, the
// surface, the 6D metric and the scratch stacks reused by every operation (so the
// hot loops allocate nothing once warmed up). Its methods are spread over one
// file per operator: FlipEdges.cpp, Sampling.cpp, Optimizing.cpp, Smoothing.cpp,
// LocalOperations.cpp.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "geometry/Surface.hpp"
#include "mesh/TriMesh.hpp"
#include "metric/Metric6D.hpp"
#include "remesh/RemeshOptions.hpp"
#include "remesh/RemeshStats.hpp"

namespace remesh6d {

class PatchRemesher {
 public:
  using Index = TriMesh::Index;

  PatchRemesher(TriMesh& mesh, const Surface& surface, const RemeshOptions& options);

  void sampling();    // SAMPLING, Fig. 7
  void optimizing();  // OPTIMIZING, Fig. 8
  // For a patch still below the quality asked (BadTriangleRescue.cpp).
  void rescueCountingBad();
  const RemeshStats& stats() const { return stats_; }

  // Lawson-like flips of Fig. 5 on the edges pushed by pushEdge / pushLinkEdges.
  void flipEdges();
  void flipAllEdges();  // FLIPEDGES with every unlocked edge on the stack

  // ---- quality and geometry predicates (LocalOperations.cpp) -----------------
  // Section 4.1: the face normal and the surface normal at the closest point of
  // the centroid are more than the threshold apart (degenerate faces count too);
  // cached until the face changes.
  bool isFaceInverted(Index f);
  // Whether the split guard (options.splitGuardDeg) holds at x.
  bool guardsSplitAt(const Vec3& x) const;
  // Cosine of the angle between the face normal and the surface normal at the
  // closest point of the centroid (kDegenerateCos for a degenerate face): below
  // cos(threshold) the face is inverted.
  double normalCos(const Vec3& pa, const Vec2& uva, const Vec3& pb, const Vec2& uvb, const Vec3& pc,
                   const Vec2& uvc) const;
  double normalCos(Index a, Index b, Index c) const;
  // normalCos of an existing face, cached until the face changes.
  double faceNormalCos(Index f);
  double minAngleCosine(Index a, Index b, Index c) const;  // for comparisons
  double length(Index a, Index b) const;
  // The four lifted points lie in one plane of R^6 (up to rounding).
  bool isFlatQuad(Index a, Index b, Index c, Index d) const;
  // v moved to x would lie within the smallest edge length of a neighbour.
  bool landsOnNeighbour(Index v, const Vec3& x) const;

 private:
  // ---- local operations with their geometric checks (LocalOperations.cpp) -----
  // Splits edge h at the surface point closest to its midpoint, then FLIPEDGES on
  // the link edges of the new vertex. Returns the new vertex or kInvalid.
  Index splitEdge(Index h);
  // Collapses edge h by removing one end onto the other (from(h) first, as
  // Section 4.3 tries the endpoints) when no face would invert and no edge at the
  // kept vertex would exceed maxLength; FLIPEDGES after.
  bool collapseEdge(Index h, double maxLength);
  // The smallest 6D angle of the faces left by removing from(h) onto to(h), or -1
  // when topology or the length bound forbids it (cheap: no surface queries):
  // no edge left longer than maxLength or targetFactor times its local target.
  double collapseQuality(Index h, double maxLength, double targetFactor = kLongEdge);
  bool collapseOnto(Index h);  // removes from(h): inversion and fold tests, then commits

  // ---- optimizing phases (Optimizing.cpp, Smoothing.cpp) ----------------------
  void collapseShortEdges();
  void collapseSmallAngles();
  void splitLargeAngles();
  void smoothAllVertices();
  bool smoothVertex(Index v);
  // After OPTIMIZING: max-min moves of the vertices of bad triangles
  // (BadTriangleRescue.cpp).
  void rescueBadTriangles();
  void splitBadCaps();
  // Triangles below theta_min / 2 and inverted faces of the patch.
  std::pair<long, long> countBadFaces();
  bool raiseSmallestAngle(Index v);
  bool collapseNeedle(Index f);
  // v's faces with v at (x, n): the largest cosine (the smallest 6D angle), and
  // how many are below theta_min / 2 (rescueCountingBad's first objective).
  struct Ring {
    double worst = -1.0;
    int bad = 0;
  };
  Ring ringAround(Index v, const Vec3& x, const Vec3& n) const;
  void collectRescueVertices();  // rescue_: the free vertices of the bad triangles
  bool countFirst_ = false;      // raiseSmallestAngle: fewer bad faces first, then the worst

  // ---- local target lengths (SizeField.cpp) -----------------------------------
  void initSizes();
  void setSizeOfSplit(Index v);  // v: a vertex just inserted
  // The target 6D length of edge a-b: L, or less next to closely sampled curves.
  double targetOf(Index a, Index b) const {
    return size_.empty() ? options_.targetLength : 0.5 * (size_[a] + size_[b]);
  }

  // The three 6D angles of face f (radians), at its vertices in order.
  void faceAngles(Index f, double angles[3]) const {
    const auto t = mesh_.faceVertices(f);
    metric_.angles(mesh_.position(t[0]), mesh_.normal(t[0]), mesh_.position(t[1]),
                   mesh_.normal(t[1]), mesh_.position(t[2]), mesh_.normal(t[2]), angles);
  }
  void pushEdge(Index a, Index b) { stack_.emplace_back(a, b); }
  void pushLinkEdges(Index v);
  // The free edges of v's faces whose three corners are all locked (curve
  // nodes): an ear's inner edge, which no link edge of v is.
  void pushEarEdges(Index v);

  TriMesh& mesh_;
  const Surface& surface_;
  RemeshOptions options_;
  Metric6D metric_;
  double cosInversion_;
  double cosSplitGuard_;      // the split rule's threshold: cosInversion_ or stricter
  double cosNearlyInverted_;  // a few degrees inside the inversion threshold
  double longLength_;         // 1.5 L: the longest edge a collapse may make
  double shortLength_;        // L / 2: a locked edge shorter than this sets a local size
  double minAngle_;           // theta_min (radians)
  double cosHalfMinAngle_;    // cos(theta_min / 2): below theta_min / 2 a triangle is bad
  double maxAngle_;           // theta_max = 180 deg - 2 theta_min

  // FLIPEDGES' two stacks S and S1, as vertex pairs (half-edge slots are reused
  // by flips, vertex pairs stay meaningful).
  std::vector<std::pair<Index, Index>> stack_, deferred_;
  std::vector<Index> touchedFaces_;  // faces changed by flips (SAMPLING's "update Q")
  bool recordTouched_ = false;
  std::vector<Index> ring_;      // scratch: a vertex's outgoing half-edges
  std::vector<double> ringCos_;  // scratch: normalCos of the faces of ring_
  std::vector<Index> rescue_;    // scratch: the vertices of bad triangles
  // Vertices whose neighbourhood changed since they were last smoothed: smoothing
  // an unchanged neighbourhood again would reject the same move, so it is skipped.
  std::vector<std::uint8_t> dirty_;
  // normalCos per face slot (NaN: unknown). Flips, splits, collapses and moves
  // forget the faces they change, or remember the value they just computed. A
  // double, as computed: FLIPEDGES compares cached values with fresh ones, and a
  // rounded copy could make two configurations each look better than the other.
  std::vector<double> faceNormalCos_;
  void forgetFace(Index f) {
    if (static_cast<std::size_t>(f) < faceNormalCos_.size()) faceNormalCos_[f] = kUnknownCos;
  }
  void rememberFace(Index f, double normalCos) {
    if (static_cast<std::size_t>(f) >= faceNormalCos_.size())
      faceNormalCos_.resize(2 * static_cast<std::size_t>(f) + 16, kUnknownCos);
    faceNormalCos_[f] = normalCos;
  }
  static constexpr double kUnknownCos = std::numeric_limits<double>::quiet_NaN();
  void forgetFacesAround(Index v) {
    mesh_.forEachOutgoing(v, [&](Index h) { forgetFace(TriMesh::face(h)); });
  }
  void markDirty(Index v) {
    if (static_cast<std::size_t>(v) >= dirty_.size()) dirty_.resize(2 * v + 16, 1);
    dirty_[v] = 1;
  }
  std::vector<double> size_;  // per vertex slot; empty: L everywhere
  // The state before a round of splitBadCaps or rescueCountingBad, to go back to
  // (kept to reuse its memory).
  struct SavedRound {
    TriMesh mesh;
    std::vector<double> cos, size;
    std::vector<std::uint8_t> dirty;
    RemeshStats stats;
  };
  SavedRound savedRound_;
  void saveRound() {
    savedRound_.mesh = mesh_;
    savedRound_.cos = faceNormalCos_;
    savedRound_.size = size_;
    savedRound_.dirty = dirty_;
    savedRound_.stats = stats_;
  }
  void restoreRound() {
    mesh_ = savedRound_.mesh;
    faceNormalCos_ = savedRound_.cos;
    size_ = savedRound_.size;
    dirty_ = savedRound_.dirty;
    stats_ = savedRound_.stats;
  }
  RemeshStats stats_;
};

}  // namespace remesh6d
