// Public entry points of the patch stage (the curve stage: remesh/CurveStage.hpp).
#pragma once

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

// The rescue of bad triangles once more on a patch below the quality asked, with
// their count as its first objective (PatchRemesher::rescueCountingBad).
RemeshStats rescueCountingBad(TriMesh& mesh, const Surface& surface, const RemeshOptions& options);

// FLIPEDGES (Fig. 5) alone, with every unlocked edge of the mesh on its stack.
RemeshStats flipAllEdges(TriMesh& mesh, const Surface& surface, const RemeshOptions& options);

}  // namespace remesh6d
