// Edits of the patch meshes asked by positions (the flat-tetrahedron mend of
// --volume, FlatTetrahedra.hpp: Gmsh's 3D mesher renumbers the surface's nodes
// and elements, and keeps their positions bit for bit).
#pragma once

#include <vector>

#include "cad/FlatTetrahedra.hpp"
#include "mesh/TriMesh.hpp"

namespace remesh6d {

// meshes[i] is the mesh of the patch on surface tags[i]. Makes each edit asked
// whose vertices and edge are in its surface's mesh, where TriMesh allows it (a
// flip of an unlocked edge whose other diagonal is no edge yet; a collapse of a
// free vertex that folds nothing); returns, per edit, whether it was made, and
// sets touched[i] for the patches changed.
std::vector<char> applyPlaneEdits(const std::vector<TriMesh*>& meshes, const std::vector<int>& tags,
                                  const std::vector<PlaneEdit>& edits, std::vector<char>& touched);

}  // namespace remesh6d
