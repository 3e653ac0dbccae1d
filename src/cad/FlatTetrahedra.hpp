// --volume: the flat (zero-volume) tetrahedra Gmsh's 3D mesher leaves on our
// surface meshes, and the mend of the kind that sits on a plane.
//
// Gmsh's boundary recovery puts a flat tetrahedron abcd where two surface
// triangles abc and abd of one plane share the edge ab that its own
// tetrahedralization would not have: the four corners are coplanar, so the
// tetrahedron has no volume, and the optimizer cannot touch it (its two faces are
// the boundary). Removing it and flipping ab to cd in the surface mesh leaves the
// volume the same shape: its other two faces, acd and bcd, are faces of the
// tetrahedra behind it and become the surface there (docs/cad_models.md,
// *Session 18*).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

// The edge ab of surface `surface`'s mesh to flip, by its ends' positions.
struct PlaneEdgeFlip {
  int surface = 0;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
};

// Flips the edges asked in our surface mesh, where it can; returns, per edge,
// whether it did.
using PlaneEdgeFlipper = std::function<std::vector<char>(const std::vector<PlaneEdgeFlip>&)>;

// Four corners in one plane, to rounding: a tetrahedron of zero volume.
bool isFlatTetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct TetrahedraCount {
  long total = 0, flat = 0;
  long mended = 0;  // flat tetrahedra removed by flipping the plane edge under them
  std::vector<PlaneEdgeFlip> flipped;  // what `flip` flipped for them
};

// Counts the tetrahedra of `volumes` (throws when a volume has none: Gmsh can
// print its error and return without throwing) and mends the flat ones that
// stand on two triangles of one plane, when `flip` is given: the edges it flips
// in our mesh are flipped in Gmsh's too, and those tetrahedra removed. The
// count is of the mesh as it is left.
TetrahedraCount countAndMendFlatTetrahedra(const std::vector<int>& volumes,
                                           const PlaneEdgeFlipper& flip);

}  // namespace remesh6d
