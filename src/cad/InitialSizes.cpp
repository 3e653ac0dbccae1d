#include "cad/InitialSizes.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

namespace {

// The largest size at which the triangles of surface `tag`'s current mesh would
// turn the normal by at most `turn`: each triangle's longest edge scaled by turn /
// its own turn (the widest angle between the surface normals at its corners and
// centre), the smallest over the triangles that turn more; `size` when none does.
// Triangles at a CAD point are left out, as a cone's apex has no normal. One
// pass, not a bound: a triangle that spans a fillet turns by the fillet's angle
// whatever its size, so the cap can stay above the fillet's width; and near a
// cone's apex every size turns (cone.brep: 782 → 4,486 initial triangles).
double sizeForTurn(int tag, double size, double turn, const std::set<std::size_t>& onPoints) {
  std::vector<std::size_t> elements, nodes;
  gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
  std::vector<std::size_t> tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(tags, coords, params, 2, tag, true, false);
  std::map<std::size_t, std::size_t> index;
  for (std::size_t i = 0; i < tags.size(); ++i) index[tags[i]] = i;
  // Query points: every node, then every triangle's centre.
  std::vector<double> xyz = coords;
  std::vector<std::array<std::size_t, 3>> corners;
  for (std::size_t t = 0; t + 2 < nodes.size(); t += 3) {
    std::array<std::size_t, 3> c{};
    double centre[3] = {0, 0, 0};
    bool known = true;
    for (int k = 0; k < 3 && known; ++k) {
      const auto it = index.find(nodes[t + k]);
      known = it != index.end();
      if (!known) break;
      c[k] = it->second;
      for (int q = 0; q < 3; ++q) centre[q] += coords[3 * c[k] + q] / 3.0;
    }
    if (!known) continue;
    corners.push_back(c);
    xyz.insert(xyz.end(), centre, centre + 3);
  }
  if (corners.empty()) return size;
  std::vector<double> uv, normals;
  try {
    gmsh::model::getParametrization(2, tag, xyz, uv);
    gmsh::model::getNormal(tag, uv, normals);
  } catch (...) {
    return size;  // an inverse mapping that does not converge: no cap
  }
  const auto normal = [&](std::size_t i) {
    return Vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
  };
  const auto position = [&](std::size_t i) {
    return Vec3(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
  };
  double capped = size;
  for (std::size_t t = 0; t < corners.size(); ++t) {
    if (onPoints.count(tags[corners[t][0]]) || onPoints.count(tags[corners[t][1]]) ||
        onPoints.count(tags[corners[t][2]]))
      continue;
    Vec3 n[4] = {normal(tags.size() + t)};
    double longest = 0.0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = corners[t][k], b = corners[t][(k + 1) % 3];
      longest = std::max(longest, (position(a) - position(b)).norm());
      n[k + 1] = normal(a);
    }
    double widest = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        widest = std::max(widest, std::acos(std::clamp(n[i].dot(n[j]), -1.0, 1.0)));
    if (widest > turn && std::isfinite(widest)) capped = std::min(capped, longest * turn / widest);
  }
  return capped;
}

// The smallest of `sizes` over the entities one dimension up that bound (dim, tag).
double smallestAbove(int dim, int tag, const std::map<int, double>& sizes, double fallback) {
  std::vector<int> up, down;
  gmsh::model::getAdjacencies(dim, tag, up, down);
  double s = fallback;
  for (int t : up) {
    const auto it = sizes.find(std::abs(t));
    if (it != sizes.end()) s = std::min(s, it->second);
  }
  return s;
}

}  // namespace

double InitialSizes::of(int dim, int tag) const {
  const std::map<int, double>& sizes = dim == 2 ? surface_ : dim == 1 ? curve_ : point_;
  const auto it = sizes.find(tag);
  return it == sizes.end() ? size_ : it->second;
}

InitialSizes turnCappedSizes(double size, double turn, double floor) {
  InitialSizes sizes;
  sizes.size_ = size;
  gmsh::vectorpair surfaces, curves, points;
  gmsh::model::getEntities(surfaces, 2);
  gmsh::model::getEntities(curves, 1);
  gmsh::model::getEntities(points, 0);
  std::vector<std::size_t> pointNodes;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(pointNodes, coords, params, 0, -1, false, false);
  const std::set<std::size_t> onPoints(pointNodes.begin(), pointNodes.end());
  for (const auto& [dim, tag] : surfaces) {
    const double s = std::max(floor, sizeForTurn(tag, size, turn, onPoints));
    sizes.surface_[tag] = s;
    if (s < size) sizes.capped_ = true;
  }
  for (const auto& [dim, tag] : curves)
    sizes.curve_[tag] = smallestAbove(1, tag, sizes.surface_, size);
  for (const auto& [dim, tag] : points)
    sizes.point_[tag] = smallestAbove(0, tag, sizes.curve_, size);
  return sizes;
}

}  // namespace remesh6d
