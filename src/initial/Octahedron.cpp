#include "initial/InitialMesh.hpp"

namespace remesh6d {

TriangleSoup octahedron(const Vec3& radii) {
  TriangleSoup soup;
  // +x, -x, +y, -y, +z, -z.
  soup.points = {Vec3(radii.x(), 0, 0),  Vec3(-radii.x(), 0, 0), Vec3(0, radii.y(), 0),
                 Vec3(0, -radii.y(), 0), Vec3(0, 0, radii.z()),  Vec3(0, 0, -radii.z())};
  // One face per octant; (x, y, z) order is outward in the (+,+,+) octant and each
  // sign flip mirrors the face, so odd numbers of flips reverse the order.
  soup.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return soup;
}

}  // namespace remesh6d
