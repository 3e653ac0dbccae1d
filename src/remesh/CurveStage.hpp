// The curve stage's entry points: resample a feature curve once for every patch
// along it, and make a patch's boundary chain conform to the resampled nodes.
#pragma once

#include <limits>
#include <vector>

#include "geometry/Surface.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

// One node of a feature curve: its position and curve parameter.
struct CurveNode {
  Vec3 x;
  double t;
};

// One patch along a curve: gives that patch's unit normal at a point of the curve
// (the analytic surfaces project; CAD patches reparametrize t onto the surface).
class CurveSide {
 public:
  virtual ~CurveSide() = default;
  virtual Vec3 normalAt(const CurvePoint& p) const = 0;
  // 6D distance from the curve point x (with this side's normal n) across the
  // patch to its nearest other boundary curve that does not touch this one: the
  // width of a strip, the gap to a hole. Infinite when there is none.
  virtual double clearance(const Vec3& /*x*/, const Vec3& /*n*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // The size this side's other boundary curves ask for at x, graded from their
  // short edges (GradedSizes), at most `upper`.
  virtual double gradedSize(const Vec3& /*x*/, const Vec3& /*n*/, double upper) const {
    return upper;
  }
};

// The curve stage: resamples the chain `nodes` (first and last kept: they are
// corners) so that its 6D edge lengths are near the local target, L or the
// clearance of a side where that is smaller (a patch narrower than L between
// two curves has good triangles only with edges as short as it is wide), or a
// side's graded size where that is smaller still: edges
// longer than 1.5 times the target are split at the curve point closest to
// their midpoint, then interior nodes next to an edge shorter than half of it
// are dropped where the merged edge is not long. The 6D length of an edge is
// the maximum over `sides`, the patches that share the curve (each side has its
// own normal). Every returned node is exactly on the curve.
std::vector<CurveNode> resampleCurve(const Curve& curve, const std::vector<const CurveSide*>& sides,
                                     std::vector<CurveNode> nodes, const RemeshOptions& options);

// Makes the patch boundary chain `chain` (mesh vertices in order along a curve,
// ends included, `chainT` their curve parameters) conform to the resampled curve
// `target` (same ends): splits chain edges at the target nodes and collapses the
// old nodes that are not targets; then locks the chain's vertices and edges.
// Returns the new chain. A node that cannot be removed without breaking the mesh
// stays (it is then in the returned chain but not in `target`).
std::vector<TriMesh::Index> conformChain(TriMesh& mesh, const Surface& surface,
                                         const std::vector<TriMesh::Index>& chain,
                                         const std::vector<double>& chainT,
                                         const std::vector<CurveNode>& target);

}  // namespace remesh6d
