// --volume: the flat (zero-volume) tetrahedra Gmsh's 3D mesher leaves on our
// surface meshes, and the mend of those that sit on a plane.
//
// Gmsh's boundary recovery puts a flat tetrahedron abcd where two surface
// triangles abc and abd of one plane share the edge ab that its own
// tetrahedralization would not have: the four corners are coplanar, so the
// tetrahedron has no volume, and the optimizer cannot touch it (its two faces are
// the boundary). Removing it and flipping ab to cd in the surface mesh leaves the
// volume the same shape: its other two faces, acd and bcd, are faces of the
// tetrahedra behind it and become the surface there. Where flat tetrahedra
// surround a surface node (a node inside a triangle, or two flat tetrahedra back
// to back), the node is removed instead (docs/cad_models.md, *Session 18*).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

// An edit of surface `surface`'s mesh, by positions: flip the edge ab, or (with
// `collapse`) remove the vertex at a onto its neighbour at b.
struct PlaneEdit {
  int surface = 0;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  bool collapse = false;
};

// Makes the edits asked in our surface mesh, where it can; returns, per edit,
// whether it did.
using PlaneEditor = std::function<std::vector<char>(const std::vector<PlaneEdit>&)>;

// Four corners in one plane, to rounding: a tetrahedron of zero volume.
bool isFlatTetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct TetrahedraCount {
  long total = 0, flat = 0;
  long mended = 0;               // flat tetrahedra removed by the edits under them
  std::vector<PlaneEdit> edits;  // what `edit` made for them, in order
};

// Counts the tetrahedra of `volumes` (throws when a volume has none: Gmsh can
// print its error and return without throwing) and, when `edit` is given,
// mends the flat ones on planes: the edits it makes in our mesh are made in
// Gmsh's too, and those tetrahedra removed. The count is of the mesh as it is
// left.
TetrahedraCount countAndMendFlatTetrahedra(const std::vector<int>& volumes,
                                           const PlaneEditor& edit);

}  // namespace remesh6d
