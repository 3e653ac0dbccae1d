#include "cad/FlatTetrahedra.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "cad/GmshSession.hpp"
#include "cad/MeshRewrite.hpp"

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

// The four faces of tetrahedron k of a getElementsByType(4) connectivity; face i
// is opposite corner i.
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

struct TetRef {
  std::size_t volume = 0, index = 0;
};

// What one round sees of Gmsh's mesh after generate(3).
struct MeshState {
  struct Volume {
    int tag = 0;
    std::vector<std::size_t> tets, tetNodes;
    std::vector<char> flat;
  };
  std::vector<Volume> volumes;
  std::unordered_map<std::size_t, Vec3> position;
  std::unordered_map<Face, PlaneTriangle, FaceHash> planeTriangles;
  std::unordered_map<std::size_t, int> planeNodes;  // nodes inside a plane surface -> its tag
  long total = 0, flat = 0;

  Vec3 at(std::size_t node) const { return position.at(node); }
};

MeshState readState(const std::vector<int>& volumeTags) {
  MeshState s;
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  gmsh::model::mesh::getNodes(nodeTags, xyz, parametric, -1, -1, true, false);
  s.position.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i)
    s.position.emplace(nodeTags[i], Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
  for (const int tag : volumeTags) {
    MeshState::Volume v;
    v.tag = tag;
    // Fresh arrays each time: Gmsh 4.8.4 takes a filled one for a preallocation.
    gmsh::model::mesh::getElementsByType(4, v.tets, v.tetNodes, tag);
    if (v.tets.empty()) {
      std::string last;
      gmsh::logger::getLastError(last);
      throw std::runtime_error("no tetrahedra in volume " + std::to_string(tag) +
                               (last.empty() ? "" : " (" + firstLine(last) + ")"));
    }
    v.flat.resize(v.tets.size(), 0);
    for (std::size_t k = 0; k < v.tets.size(); ++k) {
      const std::size_t* n = &v.tetNodes[4 * k];
      v.flat[k] = isFlatTetrahedron(s.at(n[0]), s.at(n[1]), s.at(n[2]), s.at(n[3]));
      s.flat += v.flat[k];
    }
    s.total += static_cast<long>(v.tets.size());
    s.volumes.push_back(std::move(v));
  }
  if (s.flat == 0) return s;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    std::string type;
    gmsh::model::getType(dim, tag, type);
    if (type != "Plane") continue;
    std::vector<std::size_t> elements, nodes, inside;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const std::array<std::size_t, 3> n{nodes[3 * k], nodes[3 * k + 1], nodes[3 * k + 2]};
      s.planeTriangles.emplace(faceOf(n[0], n[1], n[2]), PlaneTriangle{elements[k], tag, n});
    }
    std::vector<double> x, uv;
    gmsh::model::mesh::getNodes(inside, x, uv, dim, tag, false, false);
    for (const std::size_t node : inside) s.planeNodes.emplace(node, tag);
  }
  return s;
}

// One mend asked of the editor, and what it changes in Gmsh's mesh if made.
struct Mend {
  PlaneEdit edit;
  std::vector<std::pair<std::size_t, std::array<std::size_t, 3>>> triangles;  // new corners
  std::vector<std::size_t> droppedTriangles, droppedTets;
  std::size_t droppedNode = 0;  // 0: none
};

// Flat tetrahedra abcd on two consistently oriented triangles abc, bad of one
// plane, whose other two faces are each a face of one other tetrahedron that no
// other mend of the round removes: with ab flipped to cd (abc, bad become cdb,
// dca, as in TriMesh::flip), those faces are the surface. The tetrahedron behind
// can be flat too: Gmsh stacks flat tetrahedra between two triangulations of a
// plane region, and the next round takes the next layer.
std::vector<Mend> flipMends(const MeshState& s) {
  struct Candidate {
    TetRef tet;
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
  for (std::size_t v = 0; v < s.volumes.size(); ++v) {
    const MeshState::Volume& vol = s.volumes[v];
    for (std::size_t k = 0; k < vol.tets.size(); ++k) {
      if (!vol.flat[k]) continue;
      std::vector<const PlaneTriangle*> surface;
      std::vector<Face> inner;
      for (const Face& f : facesOf(vol.tetNodes, k)) {
        const auto it = s.planeTriangles.find(f);
        if (it != s.planeTriangles.end())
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
      candidates.push_back({{v, k}, surface[0], surface[1], {a, b, c, d}, {inner[0], inner[1]}});
      ++behind[inner[0]].candidates;
      ++behind[inner[1]].candidates;
    }
  }
  for (const MeshState::Volume& vol : s.volumes)
    for (std::size_t k = 0; k < vol.tets.size(); ++k)
      for (const Face& f : facesOf(vol.tetNodes, k)) {
        const auto it = behind.find(f);
        if (it != behind.end()) ++it->second.tetrahedra;
      }
  const auto staysBehind = [&](const Face& f) {
    const Behind& b = behind.at(f);
    return b.tetrahedra == 2 && b.candidates == 1;
  };
  std::vector<Mend> out;
  for (const Candidate& c : candidates) {
    if (!staysBehind(c.behind[0]) || !staysBehind(c.behind[1])) continue;
    const auto [a, b, cc, d] = c.abcd;
    Mend m;
    m.edit = {c.first->surface, s.at(a), s.at(b), false};
    m.triangles = {{c.first->element, {cc, d, b}}, {c.second->element, {d, cc, a}}};
    m.droppedTets = {s.volumes[c.tet.volume].tets[c.tet.index]};
    out.push_back(std::move(m));
  }
  return out;
}

// A node a inside a plane surface whose tetrahedra are all flat: they lie
// between a's fan and the faces behind them, which triangulate the fan's
// polygon without a. Removing a onto a neighbour c (TriMesh::collapse) leaves
// the fan from c; where that is exactly the faces behind, a goes with its
// tetrahedra. Both a node inside a triangle (three flat tetrahedra) and two flat
// tetrahedra back to back (the flips cannot take them: each is behind the other)
// are of this kind.
std::vector<Mend> removalMends(const MeshState& s) {
  std::unordered_map<std::size_t, std::vector<TetRef>> tetsAt;  // of candidate nodes
  for (std::size_t v = 0; v < s.volumes.size(); ++v)
    for (std::size_t k = 0; k < s.volumes[v].tets.size(); ++k)
      if (s.volumes[v].flat[k])
        for (int i = 0; i < 4; ++i) {
          const std::size_t node = s.volumes[v].tetNodes[4 * k + i];
          if (s.planeNodes.count(node)) tetsAt[node];
        }
  if (tetsAt.empty()) return {};
  for (std::size_t v = 0; v < s.volumes.size(); ++v)
    for (std::size_t k = 0; k < s.volumes[v].tets.size(); ++k) {
      for (int i = 0; i < 4; ++i) {
        const auto it = tetsAt.find(s.volumes[v].tetNodes[4 * k + i]);
        if (it != tetsAt.end()) it->second.push_back({v, k});
      }
    }
  std::unordered_map<std::size_t, std::vector<const PlaneTriangle*>> fanOf;
  for (const auto& [face, t] : s.planeTriangles)
    for (const std::size_t node : t.nodes)
      if (tetsAt.count(node)) fanOf[node].push_back(&t);

  struct Candidate {
    std::size_t a, c;
    int surface;
    std::vector<TetRef> tets;
    std::vector<const PlaneTriangle*> fan;
    std::vector<Face> behind;
  };
  std::vector<Candidate> candidates;
  for (const auto& [a, tets] : tetsAt) {
    if (std::any_of(tets.begin(), tets.end(),
                    [&](const TetRef& t) { return !s.volumes[t.volume].flat[t.index]; }))
      continue;
    const std::vector<const PlaneTriangle*>& fan = fanOf[a];
    const int surface = s.planeNodes.at(a);
    if (fan.size() < 3 || std::any_of(fan.begin(), fan.end(), [&](const PlaneTriangle* t) {
          return t->surface != surface;
        }))
      continue;
    // The faces opposite a that no other tetrahedron of a shares.
    std::map<Face, int> opposite;
    for (const TetRef& t : tets) {
      const std::size_t* n = &s.volumes[t.volume].tetNodes[4 * t.index];
      for (int i = 0; i < 4; ++i)
        if (n[i] == a) ++opposite[facesOf(s.volumes[t.volume].tetNodes, t.index)[i]];
    }
    std::set<Face> behind;
    for (const auto& [f, n] : opposite)
      if (n == 1) behind.insert(f);
    if (behind.size() + 2 != fan.size()) continue;
    // The neighbour c whose fan, with a removed onto it, is the faces behind.
    std::set<std::size_t> ring;
    for (const PlaneTriangle* t : fan)
      for (const std::size_t node : t->nodes)
        if (node != a) ring.insert(node);
    for (const std::size_t c : ring) {
      std::set<Face> left;
      for (const PlaneTriangle* t : fan) {
        if (std::count(t->nodes.begin(), t->nodes.end(), c)) continue;
        std::array<std::size_t, 3> n = t->nodes;
        std::replace(n.begin(), n.end(), a, c);
        left.insert(faceOf(n[0], n[1], n[2]));
      }
      if (left != behind) continue;
      candidates.push_back({a, c, surface, tets, fan, {behind.begin(), behind.end()}});
      break;
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.a < y.a; });
  // Per face behind: the tetrahedra that have it, and the candidates it is behind.
  struct Behind {
    int tetrahedra = 0, candidates = 0;
  };
  std::unordered_map<Face, Behind, FaceHash> behindCounts;
  for (const Candidate& c : candidates)
    for (const Face& f : c.behind) ++behindCounts[f].candidates;
  for (const MeshState::Volume& vol : s.volumes)
    for (std::size_t k = 0; k < vol.tets.size(); ++k)
      for (const Face& f : facesOf(vol.tetNodes, k)) {
        const auto it = behindCounts.find(f);
        if (it != behindCounts.end()) ++it->second.tetrahedra;
      }

  std::vector<Mend> out;
  std::unordered_set<std::size_t> usedTriangles, usedNodes;
  for (const Candidate& c : candidates) {
    // Each face behind is the surface afterwards: one tetrahedron of a's and one
    // other, which no other removal takes (two nodes whose tetrahedra meet face to
    // face would leave that face with none).
    if (std::any_of(c.behind.begin(), c.behind.end(), [&](const Face& f) {
          const Behind& b = behindCounts.at(f);
          return b.tetrahedra != 2 || b.candidates != 1;
        }))
      continue;
    if (usedNodes.count(c.a) || usedNodes.count(c.c) ||
        std::any_of(c.fan.begin(), c.fan.end(),
                    [&](const PlaneTriangle* t) { return usedTriangles.count(t->element); }))
      continue;
    Mend m;
    m.edit = {c.surface, s.at(c.a), s.at(c.c), true};
    for (const PlaneTriangle* t : c.fan) {
      usedTriangles.insert(t->element);
      for (const std::size_t node : t->nodes) usedNodes.insert(node);
      if (std::count(t->nodes.begin(), t->nodes.end(), c.c)) {
        m.droppedTriangles.push_back(t->element);
        continue;
      }
      std::array<std::size_t, 3> n = t->nodes;
      std::replace(n.begin(), n.end(), c.a, c.c);
      m.triangles.push_back({t->element, n});
    }
    for (const TetRef& t : c.tets) m.droppedTets.push_back(s.volumes[t.volume].tets[t.index]);
    m.droppedNode = c.a;
    out.push_back(std::move(m));
  }
  return out;
}

// One round: the flips first; where none is made, the node removals. What a
// round removes brings the flat tetrahedra behind to the surface for the next.
TetrahedraCount countAndMendOnce(const std::vector<int>& volumeTags, const PlaneEditor& edit) {
  const MeshState s = readState(volumeTags);
  TetrahedraCount count;
  count.total = s.total;
  count.flat = s.flat;
  if (s.flat == 0 || !edit) return count;
  std::vector<Mend> mends;
  std::vector<const Mend*> taken;
  for (const auto find : {flipMends, removalMends}) {
    mends = find(s);
    if (mends.empty()) continue;
    std::vector<PlaneEdit> edits;
    for (const Mend& m : mends) edits.push_back(m.edit);
    const std::vector<char> made = edit(edits);
    for (std::size_t k = 0; k < mends.size(); ++k)
      if (made[k]) {
        taken.push_back(&mends[k]);
        count.edits.push_back(mends[k].edit);
        count.mended += static_cast<long>(mends[k].droppedTets.size());
      }
    if (!taken.empty()) break;
  }
  if (taken.empty()) return count;
  MeshChanges changes;
  for (const Mend* m : taken) {
    for (const auto& [element, nodes] : m->triangles) changes.triangleCorners[element] = nodes;
    changes.droppedElements.insert(m->droppedTriangles.begin(), m->droppedTriangles.end());
    changes.droppedElements.insert(m->droppedTets.begin(), m->droppedTets.end());
    if (m->droppedNode) changes.droppedNodes.insert(m->droppedNode);
  }
  rewriteModelMesh(changes);
  count.total -= count.mended;
  count.flat -= count.mended;
  return count;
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

TetrahedraCount countAndMendFlatTetrahedra(const std::vector<int>& volumes,
                                           const PlaneEditor& edit) {
  // pump_carter at --relative-size 0.05 with Mesh.Optimize 0: the flips removed
  // 291, 78, 13 and 1 flat tetrahedra in their rounds.
  constexpr int kRounds = 12;
  TetrahedraCount all = countAndMendOnce(volumes, edit);
  for (int round = 1; round < kRounds && all.mended > 0 && all.flat > 0 && edit; ++round) {
    const TetrahedraCount next = countAndMendOnce(volumes, edit);
    all.total = next.total;
    all.flat = next.flat;
    all.mended += next.mended;
    all.edits.insert(all.edits.end(), next.edits.begin(), next.edits.end());
    if (next.mended == 0) break;
  }
  return all;
}

}  // namespace remesh6d
