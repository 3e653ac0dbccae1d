// Output of the initial-mesh generators: indexed triangles, consistently oriented.
#pragma once

#include <array>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

struct TriangleSoup {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
};

}  // namespace remesh6d
