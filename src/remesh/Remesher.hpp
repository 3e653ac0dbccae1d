// Public entry points of the patch stage and the curve stage.
#pragma once

#include <vector>

#include "geometry/Surface.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/RemeshOptions.hpp"
#include "remesh/RemeshStats.hpp"

namespace remesh6d {

// Remeshes one patch in place: SAMPLING (Fig. 7) then OPTIMIZING (Fig. 8), each
// local operation followed by FLIPEDGES (Fig. 5). Locked vertices and edges
// (feature curves, corners, the patch boundary) are never moved, collapsed,
// split or flipped. Vertices must carry their surface normal and parameters.
RemeshStats remeshPatch(TriMesh& mesh, const Surface& surface, const RemeshOptions& options);

// FLIPEDGES (Fig. 5) alone, with every unlocked edge of the mesh on its stack.
RemeshStats flipAllEdges(TriMesh& mesh, const Surface& surface, const RemeshOptions& options);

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
};

// The curve stage: resamples the chain `nodes` (first and last kept: they are
// corners) into round(6D length / L) edges of equal 6D length, measured on the
// chain refined (split at the curve point closest to edge midpoints) until its
// edges are below L / 4; edges still longer than 1.5 L are split. The 6D length of an edge is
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
