#include "cad/CadExtraction.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace remesh6d {

namespace {

Vec3 at(const std::vector<double>& xyz, std::size_t i) {
  return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
}

std::vector<CadPoint> extractPoints() {
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities, 0);
  std::vector<CadPoint> points;
  for (const auto& [dim, tag] : entities) {
    CadPoint p;
    p.tag = tag;
    std::vector<std::size_t> nodes;
    std::vector<double> xyz, param;
    gmsh::model::mesh::getNodes(nodes, xyz, param, 0, tag, false, false);
    if (!nodes.empty()) {
      p.node = nodes[0];
      p.x = at(xyz, 0);
    } else {
      gmsh::model::getValue(0, tag, {}, xyz);
      p.x = at(xyz, 0);
    }
    points.push_back(p);
  }
  return points;
}

// How many times `curve` appears in the boundary of `surface`: twice for a seam.
int boundaryUses(int surface, int curve) {
  gmsh::vectorpair boundary;
  gmsh::model::getBoundary({{2, surface}}, boundary, false, false, false);
  return static_cast<int>(std::count_if(boundary.begin(), boundary.end(), [&](const auto& dt) {
    return std::abs(dt.second) == curve;
  }));
}

CadCurve extractCurve(int tag, const std::map<int, const CadPoint*>& points) {
  CadCurve c;
  c.tag = tag;
  std::vector<int> up, down;
  gmsh::model::getAdjacencies(1, tag, up, down);
  c.surfaces = up;
  std::vector<double> tmin, tmax;
  gmsh::model::getParametrizationBounds(1, tag, tmin, tmax);

  // Which boundary point sits at tmin is checked geometrically: the sign
  // convention of getBoundary differs between kernels.
  std::vector<const CadPoint*> ends;
  for (int p : down)
    if (auto it = points.find(std::abs(p)); it != points.end()) ends.push_back(it->second);
  std::vector<double> xa, xb;
  gmsh::model::getValue(1, tag, {tmin[0]}, xa);
  gmsh::model::getValue(1, tag, {tmax[0]}, xb);
  const Vec3 a = at(xa, 0), b = at(xb, 0);
  const CadPoint* first = nullptr;
  const CadPoint* last = nullptr;
  if (ends.size() == 1) {
    first = last = ends[0];
  } else if (ends.size() >= 2) {
    const bool swap = (ends[0]->x - a).norm() + (ends[1]->x - b).norm() >
                      (ends[1]->x - a).norm() + (ends[0]->x - b).norm();
    first = ends[swap ? 1 : 0];
    last = ends[swap ? 0 : 1];
  }
  c.beginPoint = first ? first->tag : -1;
  c.endPoint = last ? last->tag : -1;
  c.closed = first && first == last;

  std::vector<std::size_t> nodes;
  std::vector<double> xyz, param;
  gmsh::model::mesh::getNodes(nodes, xyz, param, 1, tag, false, true);
  std::vector<std::size_t> elements, elementNodes;
  gmsh::model::mesh::getElementsByType(1, elements, elementNodes, tag);
  c.degenerate = elements.empty();
  if (c.degenerate) return c;  // a pole or an apex: once in its face's boundary, no border
  if (up.size() == 1) c.border = boundaryUses(up[0], tag) == 1;

  // Gmsh's 1D mesh is monotone in t, so sorting by t gives the chain.
  std::vector<std::size_t> order(nodes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return param[i] < param[j]; });
  if (first && first->node) {
    c.nodes.push_back(first->node);
    c.t.push_back(tmin[0]);
    c.x.push_back(first->x);
  }
  for (std::size_t i : order) {
    c.nodes.push_back(nodes[i]);
    c.t.push_back(param[i]);
    c.x.push_back(at(xyz, i));
  }
  if (last && last->node) {
    c.nodes.push_back(last->node);
    c.t.push_back(tmax[0]);
    c.x.push_back(last->x);
  }
  return c;
}

// Seam curves of a surface (a curve used twice by its boundary) and the periodic
// directions they reveal: the two uv images of a seam point differ by a period.
void detectPeriodicity(CadPatch& patch, std::unordered_set<int>& seams) {
  gmsh::vectorpair boundary;
  gmsh::model::getBoundary({{2, patch.tag}}, boundary, false, false, false);
  std::map<int, int> uses;
  for (const auto& dt : boundary) ++uses[std::abs(dt.second)];
  for (const auto& [curve, count] : uses) {
    patch.curves.push_back(curve);
    if (count < 2) continue;
    seams.insert(curve);
    std::vector<double> tmin, tmax, uv0, uv1;
    gmsh::model::getParametrizationBounds(1, curve, tmin, tmax);
    const std::vector<double> t{0.5 * (tmin[0] + tmax[0])};
    try {
      gmsh::model::reparametrizeOnSurface(1, curve, t, patch.tag, uv0, 0);
      gmsh::model::reparametrizeOnSurface(1, curve, t, patch.tag, uv1, 1);
    } catch (const std::string&) {
      continue;
    }
    const double du = std::abs(uv0[0] - uv1[0]), dv = std::abs(uv0[1] - uv1[1]);
    const Vec2 span = patch.uvMax - patch.uvMin;
    if (du > 0.5 * span.x() && du > dv) patch.periodicU = true;
    if (dv > 0.5 * span.y() && dv > du) patch.periodicV = true;
  }
}

// Shifts an ambiguous (seam) corner by whole periods to lie next to `ref`.
Vec2 nearestImage(Vec2 uv, const Vec2& ref, const CadPatch& patch) {
  const Vec2 period = patch.uvMax - patch.uvMin;
  if (patch.periodicU && period.x() > 0)
    uv.x() -= period.x() * std::round((uv.x() - ref.x()) / period.x());
  if (patch.periodicV && period.y() > 0)
    uv.y() -= period.y() * std::round((uv.y() - ref.y()) / period.y());
  return uv;
}

void reverse(CadPatch& patch) {
  for (auto& t : patch.triangles) std::swap(t[1], t[2]);
  for (auto& c : patch.cornerUV) std::swap(c[1], c[2]);
}

CadPatch extractPatch(int tag,
                      const std::unordered_map<std::size_t, std::pair<int, int>>& nodeEntity,
                      const std::unordered_map<std::size_t, double>& nodeParam) {
  CadPatch patch;
  patch.tag = tag;
  std::vector<double> mn, mx;
  gmsh::model::getParametrizationBounds(2, tag, mn, mx);
  patch.uvMin = Vec2(mn[0], mn[1]);
  patch.uvMax = Vec2(mx[0], mx[1]);
  std::unordered_set<int> seams;
  detectPeriodicity(patch, seams);
  std::vector<int> up, down;
  gmsh::model::getAdjacencies(2, tag, up, down);
  patch.volumes = up;

  std::vector<std::size_t> ids;
  std::vector<double> xyz, uv;
  // Boundary nodes come reparametrized on this surface by Gmsh. (Mapping them
  // ourselves with reparametrizeOnSurface was tried: it silences Gmsh's
  // "Failed to compute parameters of node" warnings on seams, but gave worse uv
  // on the filleted box, and conformChain then kept 101 nodes it could not
  // collapse. Left for later, see the report.)
  gmsh::model::mesh::getNodes(ids, xyz, uv, 2, tag, true, true);
  (void)nodeParam;
  std::unordered_map<std::size_t, int> local;
  local.reserve(ids.size());
  std::vector<char> ambiguous;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (local.count(ids[i])) continue;
    CadPatch::Node n;
    n.id = ids[i];
    n.x = at(xyz, i);
    if (uv.size() >= 2 * (i + 1)) n.uv = Vec2(uv[2 * i], uv[2 * i + 1]);
    char seam = 0;
    if (auto it = nodeEntity.find(ids[i]); it != nodeEntity.end()) {
      n.dim = it->second.first;
      n.entity = it->second.second;
      // Points are ambiguous on any periodic patch (they may end a seam).
      seam = (n.dim == 1 && seams.count(n.entity)) || (n.dim == 0 && !seams.empty());
    } else {
      n.dim = 2;
      n.entity = tag;
    }
    local[ids[i]] = static_cast<int>(patch.nodes.size());
    patch.nodes.push_back(n);
    ambiguous.push_back(seam);
  }

  std::vector<std::size_t> elements, corners;
  gmsh::model::mesh::getElementsByType(2, elements, corners, tag);
  patch.triangles.reserve(elements.size());
  std::vector<double> centroids;
  centroids.reserve(2 * elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) {
    std::array<int, 3> tri;
    for (int k = 0; k < 3; ++k) tri[k] = local.at(corners[3 * e + k]);
    int ref = 0;
    while (ref < 3 && ambiguous[tri[ref]]) ++ref;
    const Vec2 refUV = patch.nodes[tri[ref < 3 ? ref : 0]].uv;
    std::array<Vec2, 3> cuv;
    for (int k = 0; k < 3; ++k)
      cuv[k] = ambiguous[tri[k]] ? nearestImage(patch.nodes[tri[k]].uv, refUV, patch)
                                 : patch.nodes[tri[k]].uv;
    const Vec2 c = (cuv[0] + cuv[1] + cuv[2]) / 3.0;
    centroids.insert(centroids.end(), {c.x(), c.y()});
    patch.triangles.push_back(tri);
    patch.cornerUV.push_back(cuv);
  }

  // Area-weighted vote against getNormal: near a pole a few triangles may see a
  // meaningless normal, the bulk of the patch decides.
  std::vector<double> normals;
  if (!centroids.empty()) gmsh::model::getNormal(tag, centroids, normals);
  double vote = 0.0;
  for (std::size_t e = 0; e < patch.triangles.size() && 3 * e + 2 < normals.size(); ++e) {
    const auto& t = patch.triangles[e];
    const Vec3 area = (patch.nodes[t[1]].x - patch.nodes[t[0]].x)
                          .cross(patch.nodes[t[2]].x - patch.nodes[t[0]].x);
    const Vec3 n = at(normals, e);
    if (n.allFinite()) vote += area.dot(n);
  }
  if (vote < 0) reverse(patch);
  return patch;
}

// Makes each volume's shell consistent across shared edges, then outward.
void orientVolumes(CadModelData& model) {
  std::unordered_map<int, std::size_t> patchIndex;
  for (std::size_t i = 0; i < model.patches.size(); ++i) patchIndex[model.patches[i].tag] = i;
  std::vector<char> decided(model.patches.size(), 0);

  for (int volume : model.volumes) {
    std::vector<std::size_t> shell;
    for (std::size_t i = 0; i < model.patches.size(); ++i) {
      const auto& v = model.patches[i].volumes;
      if (std::find(v.begin(), v.end(), volume) != v.end()) shell.push_back(i);
    }
    if (shell.empty()) continue;
    // Directed edges (node ids) of each patch; key: unordered node pair.
    struct Use {
      std::size_t patch;
      bool forward;  // runs from the smaller node id to the larger
    };
    std::map<std::pair<std::size_t, std::size_t>, std::vector<Use>> edges;
    for (std::size_t i : shell) {
      const CadPatch& p = model.patches[i];
      for (const auto& t : p.triangles)
        for (int k = 0; k < 3; ++k) {
          const std::size_t a = p.nodes[t[k]].id, b = p.nodes[t[(k + 1) % 3]].id;
          if (p.nodes[t[k]].dim == 2 || p.nodes[t[(k + 1) % 3]].dim == 2) continue;
          edges[{std::min(a, b), std::max(a, b)}].push_back({i, a < b});
        }
    }
    std::unordered_map<std::size_t, std::vector<std::pair<std::size_t, bool>>> links;
    for (const auto& [key, uses] : edges) {
      if (uses.size() != 2 || uses[0].patch == uses[1].patch) continue;
      // Consistent when the edge runs opposite ways: flip relation = same direction.
      const bool differ = uses[0].forward == uses[1].forward;
      links[uses[0].patch].push_back({uses[1].patch, differ});
      links[uses[1].patch].push_back({uses[0].patch, differ});
    }
    std::unordered_map<std::size_t, bool> flip;
    for (std::size_t seed : shell) {
      if (flip.count(seed)) continue;
      flip[seed] = false;
      std::queue<std::size_t> queue;
      queue.push(seed);
      while (!queue.empty()) {
        const std::size_t p = queue.front();
        queue.pop();
        for (const auto& [q, differ] : links[p])
          if (!flip.count(q)) {
            flip[q] = flip[p] != differ;
            queue.push(q);
          }
      }
    }
    double signedVolume = 0.0;
    for (std::size_t i : shell) {
      const CadPatch& p = model.patches[i];
      double v = 0.0;
      for (const auto& t : p.triangles)
        v += p.nodes[t[0]].x.dot(p.nodes[t[1]].x.cross(p.nodes[t[2]].x));
      signedVolume += flip[i] ? -v : v;
    }
    const bool inward = signedVolume < 0;
    for (std::size_t i : shell) {
      if (decided[i]) continue;
      decided[i] = 1;
      if (flip[i] != inward) {
        reverse(model.patches[i]);
        model.patches[i].normalSign = -model.patches[i].normalSign;
      }
    }
  }
}

}  // namespace

CadModelData extractModel() {
  CadModelData model;
  double xmin, ymin, zmin, xmax, ymax, zmax;
  gmsh::model::getBoundingBox(-1, -1, xmin, ymin, zmin, xmax, ymax, zmax);
  model.box.extend(Vec3(xmin, ymin, zmin));
  model.box.extend(Vec3(xmax, ymax, zmax));

  model.points = extractPoints();
  std::map<int, const CadPoint*> pointByTag;
  for (const auto& p : model.points) pointByTag[p.tag] = &p;
  std::unordered_map<std::size_t, std::pair<int, int>> nodeEntity;
  std::unordered_map<std::size_t, double> nodeParam;  // t of curve nodes
  for (const auto& p : model.points)
    if (p.node) nodeEntity[p.node] = {0, p.tag};

  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities, 1);
  for (const auto& [dim, tag] : entities) {
    model.curves.push_back(extractCurve(tag, pointByTag));
    const CadCurve& c = model.curves.back();
    for (std::size_t k = 0; k < c.nodes.size(); ++k) {
      nodeEntity.emplace(c.nodes[k], std::make_pair(1, tag));
      nodeParam.emplace(c.nodes[k], c.t[k]);
    }
  }
  gmsh::model::getEntities(entities, 3);
  for (const auto& dt : entities) model.volumes.push_back(dt.second);
  gmsh::model::getEntities(entities, 2);
  for (const auto& [dim, tag] : entities)
    model.patches.push_back(extractPatch(tag, nodeEntity, nodeParam));
  orientVolumes(model);
  return model;
}

}  // namespace remesh6d
