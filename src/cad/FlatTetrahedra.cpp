#include "cad/FlatTetrahedra.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "cad/GmshSession.hpp"

namespace remesh6d {

namespace {

using Face = std::array<std::size_t, 3>;  // node tags, sorted

Face faceOf(std::size_t a, std::size_t b, std::size_t c) {
  Face f{a, b, c};
  std::sort(f.begin(), f.end());
  return f;
}

struct FaceHash {
  std::size_t operator()(const Face& f) const {
    std::size_t h = f[0];
    for (int i = 1; i < 3; ++i) h = h * 0x9E3779B97F4A7C15ull + f[i];
    return h;
  }
};

// The four faces of tetrahedron k of a getElementsByType(4) connectivity.
std::array<Face, 4> facesOf(const std::vector<std::size_t>& nodes, std::size_t k) {
  const std::size_t* n = &nodes[4 * k];
  return {faceOf(n[1], n[2], n[3]), faceOf(n[0], n[2], n[3]), faceOf(n[0], n[1], n[3]),
          faceOf(n[0], n[1], n[2])};
}

struct PlaneTriangle {
  std::size_t element = 0;
  int surface = 0;
  std::array<std::size_t, 3> nodes{};  // as oriented in the surface
};

// Every triangle of a plane surface, by its corners.
std::unordered_map<Face, PlaneTriangle, FaceHash> planeTriangles() {
  std::unordered_map<Face, PlaneTriangle, FaceHash> out;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    std::string type;
    gmsh::model::getType(dim, tag, type);
    if (type != "Plane") continue;
    std::vector<std::size_t> elements, nodes;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const std::array<std::size_t, 3> n{nodes[3 * k], nodes[3 * k + 1], nodes[3 * k + 2]};
      out.emplace(faceOf(n[0], n[1], n[2]), PlaneTriangle{elements[k], tag, n});
    }
  }
  return out;
}

// The mesh of one model entity as Gmsh's API gives it, to be written back.
struct EntityMesh {
  int dim = 0, tag = 0;
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> elements, elementNodes;
};

std::vector<EntityMesh> readModelMesh() {
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  std::vector<EntityMesh> out;
  for (const auto& [dim, tag] : entities) {
    EntityMesh e;
    e.dim = dim;
    e.tag = tag;
    gmsh::model::mesh::getNodes(e.nodeTags, e.xyz, e.parametric, dim, tag, false, true);
    gmsh::model::mesh::getElements(e.types, e.elements, e.elementNodes, dim, tag);
    out.push_back(std::move(e));
  }
  return out;
}

// Nodes first (elements refer to the nodes of their boundary entities).
void writeModelMesh(const std::vector<EntityMesh>& mesh) {
  gmsh::model::mesh::clear();
  for (const EntityMesh& e : mesh)
    if (!e.nodeTags.empty()) {
      const bool withParameters = e.parametric.size() == e.nodeTags.size() * e.dim && e.dim > 0;
      gmsh::model::mesh::addNodes(e.dim, e.tag, e.nodeTags, e.xyz,
                                  withParameters ? e.parametric : std::vector<double>{});
    }
  for (const EntityMesh& e : mesh)
    if (!e.types.empty())
      gmsh::model::mesh::addElements(e.dim, e.tag, e.types, e.elements, e.elementNodes);
}

// The node tags of triangle `element` of surface `tag`, for the rewrite.
std::size_t* triangleNodes(std::vector<EntityMesh>& mesh, int tag, std::size_t element) {
  for (EntityMesh& e : mesh) {
    if (e.dim != 2 || e.tag != tag) continue;
    for (std::size_t t = 0; t < e.types.size(); ++t) {
      if (e.types[t] != 2) continue;
      const auto at = std::find(e.elements[t].begin(), e.elements[t].end(), element);
      if (at != e.elements[t].end())
        return &e.elementNodes[t][3 * static_cast<std::size_t>(at - e.elements[t].begin())];
    }
  }
  return nullptr;
}

struct Volume {
  int tag = 0;
  std::vector<std::size_t> tets, tetNodes;
};

std::vector<Volume> readVolumes(const std::vector<int>& tags) {
  std::vector<Volume> out;
  for (const int tag : tags) {
    Volume v;
    v.tag = tag;
    // Fresh arrays each time: Gmsh 4.8.4 takes a filled one for a preallocation.
    gmsh::model::mesh::getElementsByType(4, v.tets, v.tetNodes, tag);
    if (v.tets.empty()) {
      std::string last;
      gmsh::logger::getLastError(last);
      throw std::runtime_error("no tetrahedra in volume " + std::to_string(tag) +
                               (last.empty() ? "" : " (" + firstLine(last) + ")"));
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace

bool isFlatTetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Below this times its longest edge cubed (0.118 for the regular tetrahedron),
  // a volume is rounding.
  constexpr double kFlatVolume = 1e-12;
  const double longest = std::max({(b - a).norm(), (c - a).norm(), (d - a).norm(), (c - b).norm(),
                                   (d - b).norm(), (d - c).norm()});
  return std::abs((b - a).cross(c - a).dot(d - a)) / 6.0 <=
         kFlatVolume * longest * longest * longest;
}

namespace {

// One round of the mend: those behind a flat tetrahedron that goes come to the
// surface and can go in the next.
TetrahedraCount countAndMendOnce(const std::vector<int>& volumeTags, const PlaneEdgeFlipper& flip) {
  std::vector<Volume> volumes = readVolumes(volumeTags);
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  gmsh::model::mesh::getNodes(nodeTags, xyz, parametric, -1, -1, true, false);
  std::unordered_map<std::size_t, std::size_t> index;
  index.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i) index.emplace(nodeTags[i], i);
  const auto at = [&](std::size_t tag) {
    const std::size_t i = index.at(tag);
    return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  };

  TetrahedraCount count;
  std::vector<std::vector<char>> flat(volumes.size());
  for (std::size_t v = 0; v < volumes.size(); ++v) {
    const std::vector<std::size_t>& n = volumes[v].tetNodes;
    count.total += static_cast<long>(volumes[v].tets.size());
    flat[v].resize(volumes[v].tets.size(), 0);
    for (std::size_t k = 0; k < volumes[v].tets.size(); ++k) {
      flat[v][k] =
          isFlatTetrahedron(at(n[4 * k]), at(n[4 * k + 1]), at(n[4 * k + 2]), at(n[4 * k + 3]));
      count.flat += flat[v][k];
    }
  }
  if (count.flat == 0 || !flip) return count;

  // The flat tetrahedra on two consistently oriented triangles abc, bad of one
  // plane whose other two faces are each a face of one tetrahedron that stays:
  // with ab flipped to cd, those faces are the surface. That one can be flat
  // too: Gmsh stacks flat tetrahedra between two triangulations of a plane
  // region, and the next round takes the next layer.
  const auto onPlanes = planeTriangles();
  struct Candidate {
    std::size_t volume, tet;
    const PlaneTriangle *first, *second;
    std::array<std::size_t, 4> abcd;
    std::array<Face, 2> behind;
  };
  std::vector<Candidate> candidates;
  std::unordered_set<std::size_t> used;  // a triangle goes into one flip at most
  struct Behind {
    int tetrahedra = 0, candidates = 0;
  };
  std::unordered_map<Face, Behind, FaceHash> behind;
  for (std::size_t v = 0; v < volumes.size(); ++v) {
    for (std::size_t k = 0; k < volumes[v].tets.size(); ++k) {
      if (!flat[v][k]) continue;
      std::vector<const PlaneTriangle*> surface;
      std::vector<Face> inner;
      for (const Face& f : facesOf(volumes[v].tetNodes, k)) {
        const auto it = onPlanes.find(f);
        if (it != onPlanes.end())
          surface.push_back(&it->second);
        else
          inner.push_back(f);
      }
      if (surface.size() != 2 || surface[0]->surface != surface[1]->surface) continue;
      if (used.count(surface[0]->element) || used.count(surface[1]->element)) continue;
      // a -> b along the first triangle, c its third corner; the second must run b -> a.
      const auto& t = surface[0]->nodes;
      const auto& u = surface[1]->nodes;
      int i = 0;
      while (i < 3 && std::count(u.begin(), u.end(), t[(i + 2) % 3]) != 0) ++i;
      if (i == 3) continue;
      const std::size_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      int j = 0;
      while (j < 3 && !(u[j] == b && u[(j + 1) % 3] == a)) ++j;
      if (j == 3) continue;
      const std::size_t d = u[(j + 2) % 3];
      used.insert({surface[0]->element, surface[1]->element});
      candidates.push_back({v, k, surface[0], surface[1], {a, b, c, d}, {inner[0], inner[1]}});
      ++behind[inner[0]].candidates;
      ++behind[inner[1]].candidates;
    }
  }
  for (std::size_t v = 0; v < volumes.size(); ++v)
    for (std::size_t k = 0; k < volumes[v].tets.size(); ++k)
      for (const Face& f : facesOf(volumes[v].tetNodes, k)) {
        const auto it = behind.find(f);
        if (it != behind.end()) ++it->second.tetrahedra;
      }
  const auto staysBehind = [&](const Face& f) {
    const Behind& b = behind.at(f);
    return b.tetrahedra == 2 && b.candidates == 1;
  };
  std::vector<const Candidate*> asked;
  std::vector<PlaneEdgeFlip> edges;
  for (const Candidate& c : candidates)
    if (staysBehind(c.behind[0]) && staysBehind(c.behind[1])) {
      asked.push_back(&c);
      edges.push_back({c.first->surface, at(c.abcd[0]), at(c.abcd[1])});
    }
  if (asked.empty()) return count;
  const std::vector<char> flipped = flip(edges);

  // The same flips in Gmsh's mesh (abc, bad become cdb, dca, as in TriMesh::flip),
  // and the tetrahedra under them removed.
  std::vector<EntityMesh> mesh = readModelMesh();
  std::unordered_set<std::size_t> dropped;
  for (std::size_t k = 0; k < asked.size(); ++k) {
    if (!flipped[k]) continue;
    const Candidate& c = *asked[k];
    std::size_t* first = triangleNodes(mesh, c.first->surface, c.first->element);
    std::size_t* second = triangleNodes(mesh, c.second->surface, c.second->element);
    if (!first || !second) throw std::logic_error("a flipped triangle is not in the model");
    const auto [a, b, cc, d] = c.abcd;
    first[0] = cc, first[1] = d, first[2] = b;
    second[0] = d, second[1] = cc, second[2] = a;
    dropped.insert(volumes[c.volume].tets[c.tet]);
    count.flipped.push_back(edges[k]);
  }
  for (EntityMesh& e : mesh) {
    if (e.dim != 3) continue;
    for (std::size_t t = 0; t < e.types.size(); ++t) {
      if (e.types[t] != 4) continue;
      std::vector<std::size_t> kept, keptNodes;
      for (std::size_t k = 0; k < e.elements[t].size(); ++k) {
        if (dropped.count(e.elements[t][k])) continue;
        kept.push_back(e.elements[t][k]);
        keptNodes.insert(keptNodes.end(), e.elementNodes[t].begin() + 4 * k,
                         e.elementNodes[t].begin() + 4 * k + 4);
      }
      e.elements[t] = std::move(kept);
      e.elementNodes[t] = std::move(keptNodes);
    }
  }
  writeModelMesh(mesh);
  const long removed = static_cast<long>(dropped.size());
  count.mended = removed;
  count.total -= removed;
  count.flat -= removed;
  return count;
}

}  // namespace

TetrahedraCount countAndMendFlatTetrahedra(const std::vector<int>& volumes,
                                           const PlaneEdgeFlipper& flip) {
  // pump_carter at --relative-size 0.05 with Mesh.Optimize 0: 149, 128, 15, 3, 1, 0 removed.
  constexpr int kRounds = 8;
  TetrahedraCount all = countAndMendOnce(volumes, flip);
  for (int round = 1; round < kRounds && all.flat > 0 && flip; ++round) {
    TetrahedraCount next = countAndMendOnce(volumes, flip);
    all.total = next.total;
    all.flat = next.flat;
    all.mended += next.mended;
    all.flipped.insert(all.flipped.end(), next.flipped.begin(), next.flipped.end());
    if (next.mended == 0) break;
  }
  return all;
}

}  // namespace remesh6d
