// Edge flips in the patch meshes, asked by the positions of the edge's ends (the
// flat-tetrahedron mend of --volume, FlatTetrahedra.hpp: Gmsh's 3D mesher
// renumbers the surface's nodes and elements, positions stay bit for bit).
#pragma once

#include <vector>

#include "cad/FlatTetrahedra.hpp"
#include "mesh/TriMesh.hpp"

namespace remesh6d {

// meshes[i] is the mesh of the patch on surface tags[i]. Flips each edge asked
// that is an edge of its surface's mesh and can be flipped; returns, per edge
// asked, whether it was flipped, and sets touched[i] for the patches changed.
std::vector<char> flipEdgesAt(const std::vector<TriMesh*>& meshes, const std::vector<int>& tags,
                              const std::vector<PlaneEdgeFlip>& flips, std::vector<char>& touched);

}  // namespace remesh6d
