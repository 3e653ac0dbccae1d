// Changes to Gmsh's mesh of the current model that its API cannot make in place
// (it removes no single element or node): the mesh is read whole, changed, and
// written back whole with the same tags (FlatTetrahedra's mends).
#pragma once

#include <array>
#include <cstddef>
#include <unordered_map>
#include <unordered_set>

namespace remesh6d {

struct MeshChanges {
  std::unordered_map<std::size_t, std::array<std::size_t, 3>> triangleCorners;  // new corners
  std::unordered_set<std::size_t> droppedElements, droppedNodes;
};

// Nodes first (elements refer to the nodes of their boundary entities), each
// entity's parametric coordinates kept.
void rewriteModelMesh(const MeshChanges& changes);

}  // namespace remesh6d
