// Reads the current Gmsh model and its (initial) mesh into plain data.
#pragma once

#include "cad/CadModelData.hpp"

namespace remesh6d {

// Points, curve chains (with t), surface patches (with uv per node and per
// corner, triangles oriented along the patch normal) of the current model.
//
// Orientation rule: each patch first follows Gmsh's getNormal (area-weighted vote
// of its triangles against the normal at their centroids, so that poles and
// other degenerate spots do not decide). Then, per volume in increasing tag order,
// the patches of its boundary are made consistent with each other across shared
// curve edges (an edge runs opposite ways in its two patches) and the whole shell
// is flipped when its enclosed signed volume is negative: outward normals. A face
// shared by two volumes keeps the orientation of the lower-tagged volume.
CadModelData extractModel();

}  // namespace remesh6d
