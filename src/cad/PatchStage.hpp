// The patch stage of the CAD pipeline: one TriMesh per CAD surface, its boundary
// chains made to conform to the resampled curves, then remeshed by the core.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <set>
#include <unordered_set>
#include <vector>

#include "cad/BadTriangles.hpp"
#include "cad/CadModelData.hpp"
#include "cad/CurveTargets.hpp"
#include "cad/GmshSurface.hpp"
#include "mesh/TriMesh.hpp"
#include "metric/Metric6D.hpp"
#include "remesh/CurveStage.hpp"
#include "remesh/Remesher.hpp"

namespace remesh6d {

// A CAD point where |Su x Sv| < kFoldedSine |Su| |Sv| is a folded corner
// (PatchJob::foldedCorners), and the hmin around it is kFoldedCornerHmin times
// the model's diagonal: MMG's default hmin (its HMINCOE, a thousandth of the
// model's size).
inline constexpr double kFoldedSine = 0.05;
inline constexpr double kFoldedCornerHmin = 1e-3;

// A curve edge to split: the curve and its ends (parameter and position).
struct CurveEdgeSplit {
  int curve = 0;
  double t0 = 0.0, t1 = 0.0;
  Vec3 x0 = Vec3::Zero(), x1 = Vec3::Zero();
};

// A curve node: the curve, the node's position (to take out of the targets, to slide).
struct CurveNodeAt {
  int curve = 0;
  Vec3 x = Vec3::Zero();
};

class PatchJob {
 public:
  PatchJob(const CadPatch& patch, const CadModelData& model);

  const CadPatch& patch() const { return *patch_; }
  const GmshSurface& surface() const { return *surface_; }
  TriMesh& mesh() { return mesh_; }

  // Builds the TriMesh from the initial triangles (first call) and makes every
  // boundary chain conform to `targets`. Returns, per curve, the chain nodes
  // conformChain had to keep although they are not targets (t and x), so that
  // the caller can add them to the curve for the other patches.
  std::map<int, std::vector<CurveNode>> conform(const CurveTargets& targets);

  // Locks the corners and runs remeshPatch; when the patch's triangles then
  // cross each other, runs it again from the same start mesh with a stricter
  // split rule (RemeshOptions::splitGuardDeg), where they crossed and then
  // everywhere, and keeps the best result.
  RemeshStats remesh(const RemeshOptions& options);

  // The sides of triangles below theta_min / 2 that are a curve's first edge at
  // a CAD point and more than twice (6D) the shortest curve edge at that point:
  // the locked side of a needle, which no patch operation shortens
  // (CornerRepair). In a wedge between a curve that its other side samples
  // finely and a coarse one, the coarse one's first edges (block.stp's plane
  // 411: 0.25 against 0.04).
  std::vector<CurveEdgeSplit> needleCurveEdges(const RemeshOptions& options) const;

  // On a patch below the quality asked, the longest curve edge of each triangle
  // below theta_min / 2 whose three corners are curve nodes, when it is more than
  // twice (6D) the triangle's height on it: a strip or a wedge narrower than its
  // curve edges (m6_screw's thread ends, 0.02 wide between curve edges of 0.03
  // to 0.06), which the curve stage's clearance does not see (its curves share
  // a CAD point) or its floor does not follow. None otherwise
  // (splitStrandedNeedles).
  std::vector<CurveEdgeSplit> strandedNeedleEdges(const RemeshOptions& options) const;

  // Balls of radius 2 hmin with that hmin, around the CAD points of the patch
  // where its parametrization folds: Su and Sv less than kFoldedSine from
  // parallel, neither vanishing (capot.brep's Bezier corners: 0.0013, 0.022 and
  // 0.046; every other CAD point of the 20 models where neither vanishes is
  // above 0.64). The normal there
  // turns the faster the closer to the point (by 35 degrees within 0.05 of a
  // model 2,000 across), and refining after it only makes needles.
  std::vector<CoarseBall> foldedCorners(double hmin) const;

  // Its triangles below theta_min / 2, by where they are.
  BadTriangles badTriangles(const RemeshOptions& options) const;

  // At a narrow CAD corner (a cusp of two tangent curves, a wedge) the strip
  // between the two curves stays narrower than their edges for a while, and
  // every triangle across it is a needle with its three corners on the curves.
  // Only the corner's own triangle is excused, so the corner's first curve
  // nodes are the ones to drop: that triangle then spans more of the strip
  // (widenNarrowCorners). The first nodes of both curves at each narrow corner
  // whose triangle touches another such needle, each only when the curve edge
  // left without it is no longer than 1.5 L (6D), the curve stage's own bound:
  // at a cusp the strip can stay narrow farther than that, and the needles
  // there are the price of the accuracy asked (t20_data). None on a patch whose
  // angles reach the quality asked.
  std::vector<CurveNodeAt> narrowCornerNodes(const RemeshOptions& options) const;

  // Whether fewer than 99% of its triangles reach theta_min / 2, the triangles
  // of sharp CAD corners not counted (the angles of qualityReached).
  bool belowQualityAsked(const RemeshOptions& options) const;

  // The curve nodes (CAD points aside) of the triangles below theta_min / 2
  // whose three corners are curve nodes, when the patch is below the quality
  // asked; none otherwise. No patch operation moves them (CurveNodeSlide).
  std::vector<CurveNodeAt> strandedCurveNodes(const RemeshOptions& options) const;

  // The CAD points where a triangle has its smallest angle in a corner the
  // quality asked does not count (BadTriangles::atSharpCorners), sorted.
  std::vector<TriMesh::Index> sharpCornerPoints(const RemeshOptions& options) const;

  // The vertex of the chain along `curve` at x, or kInvalid (no such chain or
  // node, or the chain is a seam: its nodes are not on the patch's boundary).
  TriMesh::Index chainVertexAt(int curve, const Vec3& x) const;

  // Moves chain vertex v of `curve` to the curve node `to`, with q its
  // projection onto the patch (normal and parameters).
  void slideChainVertex(int curve, TriMesh::Index v, const CurveNode& to, const SurfacePoint& q);

  // Cosine of the 6D angle at the CAD point `point` between the curves of the
  // chain edges point-a and point-b, from chords of a thousandth of those edges'
  // parameter spans: the corner's angle as the curves leave the point, which
  // the curve stage's spacing does not change. -1 when it cannot be measured
  // (no chain ends at the point along a or b) and at a conical point.
  double cornerCosine(TriMesh::Index point, TriMesh::Index a, TriMesh::Index b,
                      const Metric6D& metric) const;

  // The mesh and chains, to go back to when a repair round folds the patch.
  struct Saved {
    TriMesh mesh;
    std::map<int, std::vector<TriMesh::Index>> chains;
    std::map<int, std::vector<double>> chainT;
  };
  Saved save() const { return Saved{mesh_, chains_, chainT_}; }
  void restore(Saved saved) {
    mesh_ = std::move(saved.mesh);
    chains_ = std::move(saved.chains);
    chainT_ = std::move(saved.chainT);
  }

  // Whether the patch has a chain along `curve`.
  bool hasChain(int curve) const { return chains_.count(curve) > 0; }

  // Whether the chains along `curves` have exactly their nodes in `targets`.
  bool conformsTo(const CurveTargets& targets, const std::set<int>& curves) const;

 private:
  // remeshPatch, and its retries when the result's triangles cross.
  RemeshStats remeshUncrossed(const RemeshOptions& options);
  // remeshPatch renumbers the vertices (TriMesh::compact, sortForLocality):
  // the chains are found again by their positions, which locked vertices keep.
  void findChains(const std::map<int, std::vector<Vec3>>& positions);
  // The parameter of x on curve `tag`, for a chain node whose t is not known.
  double parameterOn(int tag, const Vec3& x, const double* hint) const;
  // Where triangle f is bad (BadTriangles); `corner` (when not null) gets the
  // index in the face of its smallest angle's vertex when it is bad.
  enum class BadKind { kGood, kAtSharpCorner, kOnCurves, kInside };
  BadKind badKind(TriMesh::Index f, const Metric6D& metric, double badCos, int* corner) const;
  // Each chain edge, both ways round: its curve and index along the chain.
  struct ChainEdge {
    int curve;
    std::size_t k;
  };
  std::map<std::pair<TriMesh::Index, TriMesh::Index>, ChainEdge> chainEdges() const;
  CurveEdgeSplit splitOf(const ChainEdge& e) const;
  // Whether v is the node of a CAD point (a corner of the patch).
  bool isCadPoint(TriMesh::Index v) const {
    const int tag = mesh_.vertex(v).tag;
    return tag >= 0 && pointNodes_.count(static_cast<std::size_t>(tag)) > 0;
  }

  const CadPatch* patch_;
  const CadModelData* model_;
  std::unique_ptr<GmshSurface> surface_;
  std::unordered_set<std::size_t> pointNodes_;  // Gmsh node tags of the model's CAD points
  TriMesh mesh_;
  bool built_ = false;
  // Current chain (vertex indices and t) of each boundary curve.
  std::map<int, std::vector<TriMesh::Index>> chains_;
  std::map<int, std::vector<double>> chainT_;
};

}  // namespace remesh6d
