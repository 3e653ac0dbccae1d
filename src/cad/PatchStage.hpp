// The patch stage of the CAD pipeline: one TriMesh per CAD surface, its boundary
// chains made to conform to the resampled curves, then remeshed by the core.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <vector>

#include "cad/CadModelData.hpp"
#include "cad/GmshSurface.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/Remesher.hpp"

namespace remesh6d {

// Resampled nodes of every curve, by curve tag (ends: the CAD points).
using CurveTargets = std::map<int, std::vector<CurveNode>>;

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

  // Locks the corners and runs remeshPatch.
  RemeshStats remesh(const RemeshOptions& options);

 private:
  const CadPatch* patch_;
  const CadModelData* model_;
  std::unique_ptr<GmshSurface> surface_;
  TriMesh mesh_;
  bool built_ = false;
  // Current chain (vertex indices and t) of each boundary curve.
  std::map<int, std::vector<TriMesh::Index>> chains_;
  std::map<int, std::vector<double>> chainT_;
};

}  // namespace remesh6d
