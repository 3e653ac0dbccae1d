#include "cad/Stitcher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>

namespace remesh6d {

namespace {

using Key = std::array<double, 3>;
Key key(const Vec3& x) {
  return {x.x(), x.y(), x.z()};
}

// A triangle by its corners' positions, bit for bit, in a fixed order.
using Corners = std::array<Key, 3>;
Corners cornersOf(Key a, Key b, Key c) {
  Corners k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

struct CornersHash {
  std::size_t operator()(const Corners& k) const {
    std::size_t h = 0;
    for (const Key& x : k)
      for (double v : x) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 0x100000001B3ull;
      }
    return h;
  }
};

}  // namespace

StitchResult stitch(const CadModelData& model, const CurveTargets& targets,
                    const std::vector<StitchPatch>& patches) {
  StitchResult result;
  gmsh::model::mesh::clear();
  std::size_t nextNode = 1, nextElement = 1;
  // Curve and point nodes by exact position: locked vertices never move, so the
  // patches carry them bit for bit.
  std::map<Key, std::size_t> byPosition;
  std::map<int, std::size_t> pointNode;

  for (const auto& p : model.points) {
    if (!p.node) continue;
    const std::size_t id = nextNode++;
    pointNode[p.tag] = id;
    byPosition[key(p.x)] = id;
    gmsh::model::mesh::addNodes(0, p.tag, {id}, {p.x.x(), p.x.y(), p.x.z()});
    gmsh::model::mesh::addElementsByType(p.tag, 15, {nextElement++}, {id});
  }

  for (const auto& c : model.curves) {
    const auto target = targets.find(c.tag);
    if (c.degenerate || target == targets.end() || target->second.size() < 2) continue;
    const auto& nodes = target->second;
    std::vector<std::size_t> ids(nodes.size(), 0), inner;
    std::vector<double> xyz, t;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const bool first = i == 0, last = i + 1 == nodes.size();
      const int point = first ? c.beginPoint : last ? c.endPoint : -1;
      if (point >= 0 && pointNode.count(point)) {
        ids[i] = pointNode[point];
        continue;
      }
      if (last && c.closed) {
        ids[i] = ids[0];
        continue;
      }
      ids[i] = nextNode++;
      inner.push_back(ids[i]);
      xyz.insert(xyz.end(), {nodes[i].x.x(), nodes[i].x.y(), nodes[i].x.z()});
      t.push_back(nodes[i].t);
      byPosition[key(nodes[i].x)] = ids[i];
    }
    if (!inner.empty()) gmsh::model::mesh::addNodes(1, c.tag, inner, xyz, t);
    std::vector<std::size_t> elements, connectivity;
    for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
      elements.push_back(nextElement++);
      connectivity.insert(connectivity.end(), {ids[i], ids[i + 1]});
    }
    gmsh::model::mesh::addElementsByType(c.tag, 1, elements, connectivity);
  }

  for (const auto& sp : patches) {
    std::vector<std::size_t> inner(sp.interiorX.size());
    std::vector<double> xyz, uv;
    xyz.reserve(3 * inner.size());
    uv.reserve(2 * inner.size());
    for (std::size_t i = 0; i < inner.size(); ++i) {
      inner[i] = nextNode++;
      xyz.insert(xyz.end(), {sp.interiorX[i].x(), sp.interiorX[i].y(), sp.interiorX[i].z()});
      uv.insert(uv.end(), {sp.interiorUV[i].x(), sp.interiorUV[i].y()});
    }
    std::vector<std::size_t> boundary(sp.boundaryX.size(), 0);
    for (std::size_t k = 0; k < boundary.size(); ++k) {
      const auto it = byPosition.find(key(sp.boundaryX[k]));
      if (it != byPosition.end()) {
        boundary[k] = it->second;
      } else {
        // Should not happen; keep the mesh valid by making it a surface node.
        ++result.unresolved;
        boundary[k] = nextNode++;
        gmsh::model::mesh::addNodes(
            2, sp.tag, {boundary[k]},
            {sp.boundaryX[k].x(), sp.boundaryX[k].y(), sp.boundaryX[k].z()});
      }
    }
    if (!inner.empty()) gmsh::model::mesh::addNodes(2, sp.tag, inner, xyz, uv);
    std::vector<std::size_t> elements, connectivity;
    elements.reserve(sp.triangles.size());
    connectivity.reserve(3 * sp.triangles.size());
    for (std::size_t f = 0; f < sp.triangles.size(); ++f) {
      for (long c : sp.triangles[f])
        connectivity.push_back(c >= 0 ? inner[static_cast<std::size_t>(c)]
                                      : boundary[static_cast<std::size_t>(-c - 1)]);
      elements.push_back(nextElement++);
    }
    gmsh::model::mesh::addElementsByType(sp.tag, 2, elements, connectivity);
  }
  result.nodes = static_cast<long>(nextNode - 1);
  return result;
}

TriangleValues valuesOnModelTriangles(const std::vector<StitchPatch>& patches) {
  std::unordered_map<Corners, double, CornersHash> byCorners;
  for (const StitchPatch& sp : patches) {
    const auto at = [&](long c) {
      return key(c >= 0 ? sp.interiorX[static_cast<std::size_t>(c)]
                        : sp.boundaryX[static_cast<std::size_t>(-c - 1)]);
    };
    for (std::size_t f = 0; f < sp.triangles.size(); ++f) {
      const auto& t = sp.triangles[f];
      byCorners.emplace(cornersOf(at(t[0]), at(t[1]), at(t[2])), sp.faceValues[f]);
    }
  }
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  gmsh::model::mesh::getNodes(nodeTags, xyz, parametric, -1, -1, true, false);
  std::unordered_map<std::size_t, Key> position;
  position.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i)
    position.emplace(nodeTags[i], Key{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});

  TriangleValues out;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    // Fresh arrays each time: Gmsh 4.8.4 takes a filled one for a preallocation.
    std::vector<std::size_t> elements, nodes;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const auto it = byCorners.find(cornersOf(
          position.at(nodes[3 * k]), position.at(nodes[3 * k + 1]), position.at(nodes[3 * k + 2])));
      out.tags.push_back(elements[k]);
      out.values.push_back(it != byCorners.end() ? it->second : std::nan(""));
    }
  }
  return out;
}

}  // namespace remesh6d
