// Crude initial meshes, as in the paper (its f3 example starts from marching cubes).
// Every generator returns triangles oriented counter-clockwise seen from the side
// the normal points to (outward for closed surfaces, +z for graph surfaces).
#pragma once

#include <functional>

#include "geometry/Vec.hpp"
#include "initial/TriangleSoup.hpp"

namespace remesh6d {

// Marching tetrahedra of the zero level set of `implicit` (negative inside) on a
// grid of `cells` cubes per axis over `box` (slightly enlarged), each cube split
// into six tetrahedra. Vertices are on grid edges (linear interpolation), shared
// between neighbouring cells, so the result is a closed manifold when the level set
// is regular on the grid. Degenerate (zero-area) triangles are dropped.
TriangleSoup marchingTetrahedra(const std::function<double(const Vec3&)>& implicit,
                                const BoundingBox& box, int cells);

// A regular (n x n)-quad grid over [-1, 1]^2, each quad cut in two triangles,
// lifted to z = height(x, y). Vertex (i, j) has index j * (n + 1) + i.
TriangleSoup gridOverSquare(const std::function<double(double, double)>& height, int n);

// The regular octahedron with vertices (+-1,0,0), (0,+-1,0), (0,0,+-1) scaled by
// `radii`, outward oriented: the very coarse start of the paper's robustness claim.
TriangleSoup octahedron(const Vec3& radii);

}  // namespace remesh6d
