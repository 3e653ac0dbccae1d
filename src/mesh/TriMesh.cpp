#include "mesh/TriMesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace remesh6d {

namespace {

std::uint64_t edgeKey(TriMesh::Index a, TriMesh::Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

void TriMesh::build(std::vector<Vertex> vertices,
                    const std::vector<std::array<Index, 3>>& triangles) {
  vertices_ = std::move(vertices);
  for (Vertex& v : vertices_) {
    v.halfedge = kInvalid;
    v.flags &= static_cast<std::uint8_t>(~kDead);
  }
  const std::size_t nf = triangles.size();
  he_.assign(3 * nf, HalfedgeSlot{kInvalid, kInvalid});
  edgeLocked_.assign(3 * nf, 0);
  freeFaces_.clear();
  freeVertices_.clear();

  std::unordered_map<std::uint64_t, Index> directed;
  directed.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& t = triangles[f];
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 0 || t[i] >= static_cast<Index>(vertices_.size()))
        throw std::invalid_argument("triangle " + std::to_string(f) + " has a bad vertex index");
      if (t[i] == t[(i + 1) % 3])
        throw std::invalid_argument("triangle " + std::to_string(f) + " repeats a vertex");
      he_[3 * f + i].corner = t[i];
    }
    for (int i = 0; i < 3; ++i) {
      const Index h = static_cast<Index>(3 * f + i);
      if (!directed.emplace(edgeKey(t[i], t[(i + 1) % 3]), h).second)
        throw std::invalid_argument("edge " + std::to_string(t[i]) + "-" +
                                    std::to_string(t[(i + 1) % 3]) +
                                    " is used twice in the same direction (non-manifold or "
                                    "inconsistently oriented)");
      vertices_[t[i]].halfedge = h;
    }
  }
  for (const auto& [key, h] : directed) {
    const auto twin = directed.find(edgeKey(to(h), from(h)));
    if (twin != directed.end()) he_[h].opposite = twin->second;
  }
  numFaces_ = static_cast<Index>(nf);
  numVertices_ = 0;
  for (Index v = 0; v < vertexSlots(); ++v) {
    if (vertices_[v].halfedge == kInvalid) {  // unused vertex: recycle its slot
      vertices_[v].flags |= kDead;
      freeVertices_.push_back(v);
      continue;
    }
    ++numVertices_;
    fixOutgoing(v);
  }
  // A vertex whose faces form two fans is not a manifold vertex.
  std::vector<Index> incident(vertices_.size(), 0);
  for (const HalfedgeSlot& s : he_) ++incident[s.corner];
  for (Index v = 0; v < vertexSlots(); ++v) {
    if (!vertexAlive(v)) continue;
    Index fan = 0;
    forEachOutgoing(v, [&](Index) { ++fan; });
    if (fan != incident[v])
      throw std::invalid_argument("vertex " + std::to_string(v) + " is not manifold");
  }
}

void TriMesh::lockEdge(Index h) {
  edgeLocked_[h] = 1;
  if (he_[h].opposite != kInvalid) edgeLocked_[he_[h].opposite] = 1;
}

TriMesh::Index TriMesh::findHalfedge(Index a, Index b) const {
  const Index start = vertices_[a].halfedge;
  if (start == kInvalid) return kInvalid;
  Index h = start;
  do {
    if (to(h) == b) return h;
    h = he_[prev(h)].opposite;
  } while (h != kInvalid && h != start);
  return kInvalid;
}

TriMesh::Index TriMesh::valence(Index v) const {
  Index n = 0;
  forEachNeighbour(v, [&](Index) { ++n; });
  return n;
}

Vec3 TriMesh::faceNormal(Index f) const {
  const Vec3& a = vertices_[he_[3 * f].corner].x;
  const Vec3& b = vertices_[he_[3 * f + 1].corner].x;
  const Vec3& c = vertices_[he_[3 * f + 2].corner].x;
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

Vec3 TriMesh::centroid(Index f) const {
  return (vertices_[he_[3 * f].corner].x + vertices_[he_[3 * f + 1].corner].x +
          vertices_[he_[3 * f + 2].corner].x) /
         3.0;
}

void TriMesh::setCorners(Index f, Index a, Index b, Index c) {
  he_[3 * f].corner = a;
  he_[3 * f + 1].corner = b;
  he_[3 * f + 2].corner = c;
}

TriMesh::Index TriMesh::newFace(Index a, Index b, Index c) {
  Index f;
  if (!freeFaces_.empty()) {
    f = freeFaces_.back();
    freeFaces_.pop_back();
  } else {
    f = faceSlots();
    he_.resize(he_.size() + 3, HalfedgeSlot{kInvalid, kInvalid});
    edgeLocked_.resize(edgeLocked_.size() + 3);
  }
  setCorners(f, a, b, c);
  for (int i = 0; i < 3; ++i) {
    he_[3 * f + i].opposite = kInvalid;
    edgeLocked_[3 * f + i] = 0;
  }
  ++numFaces_;
  return f;
}

void TriMesh::deleteFace(Index f) {
  for (int i = 0; i < 3; ++i) {
    he_[3 * f + i].corner = kInvalid;
    he_[3 * f + i].opposite = kInvalid;
    edgeLocked_[3 * f + i] = 0;
  }
  freeFaces_.push_back(f);
  --numFaces_;
}

void TriMesh::link(Index h, Index g) {
  if (h != kInvalid) he_[h].opposite = g;
  if (g != kInvalid) he_[g].opposite = h;
}

void TriMesh::fixOutgoing(Index v) {
  // Rotate clockwise until the boundary; an interior vertex comes back to start.
  const Index start = vertices_[v].halfedge;
  Index h = start;
  while (he_[h].opposite != kInvalid) {
    h = next(he_[h].opposite);
    if (h == start) return;
  }
  vertices_[v].halfedge = h;
}

bool TriMesh::canFlip(Index h) const {
  if (isLockedEdge(h)) return false;
  const Index c = he_[prev(h)].corner;
  const Index d = he_[prev(he_[h].opposite)].corner;
  if (c == d) return false;
  // Is d a neighbour of c? One walk around c instead of a walk around each: on a
  // manifold mesh c's walk sees c->d, and d->c as the incoming edge at its end.
  bool adjacent = false;
  forEachNeighbour(c, [&](Index w) { adjacent = adjacent || w == d; });
  return !adjacent;
}

bool TriMesh::flip(Index h) {
  if (!canFlip(h)) return false;
  const Index g = he_[h].opposite;
  const Index h1 = next(h), h2 = prev(h), g1 = next(g), g2 = prev(g);
  const Index a = from(h), b = to(h), c = he_[h2].corner, d = he_[g2].corner;
  const Index oBC = he_[h1].opposite, oCA = he_[h2].opposite, oAD = he_[g1].opposite,
              oDB = he_[g2].opposite;
  const std::uint8_t lBC = edgeLocked_[h1], lCA = edgeLocked_[h2], lAD = edgeLocked_[g1],
                     lDB = edgeLocked_[g2];
  const bool boundary[4] = {isBoundaryVertex(a), isBoundaryVertex(b), isBoundaryVertex(c),
                            isBoundaryVertex(d)};

  // h becomes c->d in face (c, d, b); g becomes d->c in face (d, c, a).
  he_[h].corner = c;
  he_[h1].corner = d;
  he_[h2].corner = b;
  he_[g].corner = d;
  he_[g1].corner = c;
  he_[g2].corner = a;
  link(h1, oDB);
  link(h2, oBC);
  link(g1, oCA);
  link(g2, oAD);
  edgeLocked_[h1] = lDB;
  edgeLocked_[h2] = lBC;
  edgeLocked_[g1] = lCA;
  edgeLocked_[g2] = lAD;

  vertices_[a].halfedge = g2;
  vertices_[b].halfedge = h2;
  vertices_[c].halfedge = h;
  vertices_[d].halfedge = g;
  const Index quad[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i)
    if (boundary[i]) fixOutgoing(quad[i]);
  return true;
}

TriMesh::Index TriMesh::split(Index h, const Vertex& vertex, bool onFeature) {
  if (edgeLocked_[h] && !onFeature) return kInvalid;
  if (he_[h].opposite == kInvalid && !onFeature) return kInvalid;
  const Index g = he_[h].opposite;
  const Index h1 = next(h), h2 = prev(h);
  const Index a = from(h), b = to(h), c = he_[h2].corner;
  const bool locked = edgeLocked_[h] || g == kInvalid;

  Index v;
  if (!freeVertices_.empty()) {
    v = freeVertices_.back();
    freeVertices_.pop_back();
    vertices_[v] = vertex;
  } else {
    v = vertexSlots();
    vertices_.push_back(vertex);
  }
  vertices_[v].flags = static_cast<std::uint8_t>(vertex.flags & ~kDead);
  ++numVertices_;

  // Face (a, b, c) becomes (a, v, c) plus a new face (v, b, c).
  const Index oBC = he_[h1].opposite;
  const std::uint8_t lBC = edgeLocked_[h1];
  he_[h1].corner = v;
  edgeLocked_[h1] = 0;
  const Index f2 = newFace(v, b, c);
  link(3 * f2 + 1, oBC);
  edgeLocked_[3 * f2 + 1] = lBC;
  if (oBC != kInvalid) edgeLocked_[oBC] = lBC;
  link(3 * f2 + 2, h1);
  if (vertices_[b].halfedge == h1) vertices_[b].halfedge = 3 * f2 + 1;

  if (g != kInvalid) {
    // Face (b, a, d) becomes (b, v, d) plus a new face (v, a, d).
    const Index g1 = next(g), g2 = prev(g);
    const Index d = he_[g2].corner;
    const Index oAD = he_[g1].opposite;
    const std::uint8_t lAD = edgeLocked_[g1];
    he_[g1].corner = v;
    edgeLocked_[g1] = 0;
    const Index g3 = newFace(v, a, d);
    link(3 * g3 + 1, oAD);
    edgeLocked_[3 * g3 + 1] = lAD;
    link(3 * g3 + 2, g1);
    if (vertices_[a].halfedge == g1) vertices_[a].halfedge = 3 * g3 + 1;
    link(h, 3 * g3);  // a->v with v->a
    link(3 * f2, g);  // v->b with b->v
    edgeLocked_[h] = edgeLocked_[3 * g3] = edgeLocked_[3 * f2] = edgeLocked_[g] = locked;
  } else {
    he_[h].opposite = kInvalid;
    he_[3 * f2].opposite = kInvalid;
    edgeLocked_[h] = edgeLocked_[3 * f2] = 0;  // boundary edges are locked implicitly
  }
  vertices_[v].halfedge = 3 * f2;  // v->b: the boundary one when on the boundary
  return v;
}

bool TriMesh::canCollapse(Index h) const {
  const Index a = from(h), b = to(h);
  if (isLocked(a)) return false;
  const Index g = he_[h].opposite;
  const bool boundaryEdge = g == kInvalid;
  if (!boundaryEdge && isBoundaryVertex(a) && isBoundaryVertex(b)) return false;
  // Each face of the edge must keep a neighbour across one of its other edges,
  // or its third vertex would be left dangling.
  if (he_[next(h)].opposite == kInvalid && he_[prev(h)].opposite == kInvalid) return false;
  if (!boundaryEdge && he_[next(g)].opposite == kInvalid && he_[prev(g)].opposite == kInvalid)
    return false;
  if (!boundaryEdge && numVertices_ <= 4) return false;

  // Link condition: the common neighbours of a and b are exactly the third
  // vertices of the edge's faces.
  const Index c = he_[prev(h)].corner;
  const Index d = boundaryEdge ? kInvalid : he_[prev(g)].corner;
  bool ok = true;
  forEachNeighbour(a, [&](Index x) {
    if (!ok || x == b || x == c || x == d) return;
    if (findHalfedge(x, b) != kInvalid || findHalfedge(b, x) != kInvalid) ok = false;
  });
  return ok;
}

TriMesh::Index TriMesh::collapse(Index h) {
  if (!canCollapse(h)) return kInvalid;
  const Index a = from(h), b = to(h);
  const Index f = face(h);
  const Index g = he_[h].opposite;
  const Index gf = g == kInvalid ? kInvalid : face(g);

  // Fold test on the faces that survive: replacing a by b must not turn them over.
  const Vec3& pb = vertices_[b].x;
  bool folds = false;
  forEachOutgoing(a, [&](Index e) {
    const Index fe = face(e);
    if (folds || fe == f || fe == gf) return;
    const Vec3& p1 = vertices_[to(e)].x;
    const Vec3& p2 = vertices_[he_[prev(e)].corner].x;
    const Vec3 before = (p1 - vertices_[a].x).cross(p2 - vertices_[a].x);
    const Vec3 after = (p1 - pb).cross(p2 - pb);
    if (after.squaredNorm() <= 1e-30 * before.squaredNorm() || before.dot(after) <= 0.0)
      folds = true;
  });
  if (folds) return kInvalid;

  const Index c = he_[prev(h)].corner;
  const Index t1 = he_[next(h)].opposite, t2 = he_[prev(h)].opposite;
  const bool l1 = edgeLocked_[next(h)] || edgeLocked_[prev(h)];
  Index d = kInvalid, s1 = kInvalid, s2 = kInvalid;
  bool l2 = false;
  if (g != kInvalid) {
    d = he_[prev(g)].corner;
    s1 = he_[next(g)].opposite;
    s2 = he_[prev(g)].opposite;
    l2 = edgeLocked_[next(g)] || edgeLocked_[prev(g)];
  }

  forEachOutgoing(a, [&](Index e) { he_[e].corner = b; });
  link(t1, t2);
  if (t1 != kInvalid) edgeLocked_[t1] = l1;
  if (t2 != kInvalid) edgeLocked_[t2] = l1;
  if (g != kInvalid) {
    link(s1, s2);
    if (s1 != kInvalid) edgeLocked_[s1] = l2;
    if (s2 != kInvalid) edgeLocked_[s2] = l2;
  }

  vertices_[b].halfedge = t2 != kInvalid ? t2 : next(t1);
  vertices_[c].halfedge = t1 != kInvalid ? t1 : next(t2);
  if (g != kInvalid) vertices_[d].halfedge = s1 != kInvalid ? s1 : next(s2);
  deleteFace(f);
  if (gf != kInvalid) deleteFace(gf);
  vertices_[a].flags |= kDead;
  vertices_[a].halfedge = kInvalid;
  freeVertices_.push_back(a);
  --numVertices_;
  fixOutgoing(b);
  fixOutgoing(c);
  if (d != kInvalid) fixOutgoing(d);
  return b;
}

void TriMesh::move(Index v, const Vec3& x, const Vec3& n, const Vec2& uv) {
  vertices_[v].x = x;
  vertices_[v].n = n;
  vertices_[v].uv = uv;
}

std::vector<TriMesh::Index> TriMesh::compact() {
  std::vector<Index> vmap(vertices_.size(), kInvalid);
  Index nv = 0;
  for (Index v = 0; v < vertexSlots(); ++v)
    if (vertexAlive(v)) {
      vmap[v] = nv;
      vertices_[nv++] = vertices_[v];
    }
  vertices_.resize(nv);
  std::vector<Index> hmap(he_.size(), kInvalid);
  Index nf = 0;
  for (Index f = 0; f < faceSlots(); ++f)
    if (faceAlive(f)) {
      for (int i = 0; i < 3; ++i) hmap[3 * f + i] = 3 * nf + i;
      ++nf;
    }
  for (Index f = 0; f < faceSlots(); ++f) {
    if (!faceAlive(f)) continue;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i, nh = hmap[h];
      he_[nh].corner = vmap[he_[h].corner];
      he_[nh].opposite = he_[h].opposite == kInvalid ? kInvalid : hmap[he_[h].opposite];
      edgeLocked_[nh] = edgeLocked_[h];
    }
  }
  he_.resize(3 * nf);
  edgeLocked_.resize(3 * nf);
  for (Vertex& v : vertices_) v.halfedge = hmap[v.halfedge];
  freeFaces_.clear();
  freeVertices_.clear();
  return vmap;
}

namespace {
// Bits 3k, 3k+1, 3k+2 of the code are bit k of x, y, z (10 bits each).
std::uint32_t mortonCode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  const auto spread = [](std::uint32_t v) {
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    return (v | (v << 2)) & 0x09249249u;
  };
  return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}
}  // namespace

bool TriMesh::sortForLocality(double tolerance, std::vector<Index>* newVertex,
                              std::vector<Index>* newFace) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vertex& v : vertices_)
    if (!(v.flags & kDead)) {
      lo = lo.cwiseMin(v.x);
      hi = hi.cwiseMax(v.x);
    }
  if (!(lo.x() <= hi.x())) return false;  // no live vertex
  const Vec3 scale = (1023.0 / (hi - lo).cwiseMax(1e-300).array()).matrix();
  // Key: the code (dead slots past every code) above the slot.
  std::vector<std::uint64_t> keys(vertices_.size());
  Index outOfOrder = 0;
  std::uint64_t last = 0;
  for (Index v = 0; v < vertexSlots(); ++v) {
    std::uint64_t code = std::uint64_t{1} << 31;
    if (vertexAlive(v)) {
      const Vec3 c = (vertices_[v].x - lo).cwiseProduct(scale);
      code = mortonCode(static_cast<std::uint32_t>(c.x()), static_cast<std::uint32_t>(c.y()),
                        static_cast<std::uint32_t>(c.z()));
      if (code < last) ++outOfOrder;
      last = code;
    }
    keys[v] = (code << 32) | static_cast<std::uint32_t>(v);
  }
  if (outOfOrder <= tolerance * numVertices_) return false;
  std::sort(keys.begin(), keys.end());
  newVertex->assign(vertices_.size(), kInvalid);
  for (std::size_t i = 0; i < keys.size(); ++i)
    (*newVertex)[keys[i] & 0xFFFFFFFFu] = static_cast<Index>(i);
  std::vector<std::uint64_t>().swap(keys);

  // Faces in the order of the first new vertex around them.
  newFace->assign(static_cast<std::size_t>(faceSlots()), kInvalid);
  std::vector<Index> oldVertex(vertices_.size());
  for (Index v = 0; v < vertexSlots(); ++v) oldVertex[(*newVertex)[v]] = v;
  Index nf = 0;
  for (const Index v : oldVertex)
    forEachOutgoing(v, [&](Index h) {
      Index& f = (*newFace)[face(h)];
      if (f == kInvalid) f = nf++;
    });
  std::vector<Index>().swap(oldVertex);
  for (Index& f : *newFace)
    if (f == kInvalid) f = nf++;

  const auto mapH = [&](Index h) {
    return h == kInvalid ? kInvalid : 3 * (*newFace)[face(h)] + h % 3;
  };
  for (Vertex& v : vertices_) v.halfedge = mapH(v.halfedge);
  for (HalfedgeSlot& e : he_) {
    if (e.corner != kInvalid) e.corner = (*newVertex)[e.corner];
    e.opposite = mapH(e.opposite);
  }
  permuteSlots(vertices_, *newVertex);
  permuteSlots<HalfedgeSlot, 3>(he_, *newFace);
  permuteSlots<std::uint8_t, 3>(edgeLocked_, *newFace);
  for (Index& f : freeFaces_) f = (*newFace)[f];
  for (Index& v : freeVertices_) v = (*newVertex)[v];
  return true;
}

std::string TriMesh::validate() const {
  std::vector<Index> incident(vertices_.size(), 0);
  std::unordered_set<std::uint64_t> directed;
  Index faces = 0;
  for (Index f = 0; f < faceSlots(); ++f) {
    if (!faceAlive(f)) continue;
    ++faces;
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + i;
      const Index v = he_[h].corner;
      if (v < 0 || v >= vertexSlots() || !vertexAlive(v))
        return "face " + std::to_string(f) + " uses a dead or bad vertex";
      ++incident[v];
      if (v == to(h)) return "face " + std::to_string(f) + " is degenerate";
      if (!directed.insert(edgeKey(v, to(h))).second)
        return "edge " + std::to_string(v) + "-" + std::to_string(to(h)) + " appears twice";
      const Index o = he_[h].opposite;
      if (o == kInvalid) continue;
      if (!faceAlive(face(o))) return "half-edge " + std::to_string(h) + " twins a dead face";
      if (he_[o].opposite != h) return "twins of half-edge " + std::to_string(h) + " disagree";
      if (from(o) != to(h) || to(o) != from(h))
        return "half-edge " + std::to_string(h) + " and its twin are not opposite";
      if (edgeLocked_[o] != edgeLocked_[h])
        return "lock of half-edge " + std::to_string(h) + " not mirrored";
    }
  }
  if (faces != numFaces_) return "face count is wrong";
  Index verts = 0;
  for (Index v = 0; v < vertexSlots(); ++v) {
    if (!vertexAlive(v)) continue;
    ++verts;
    const Index h = vertices_[v].halfedge;
    if (h == kInvalid || !faceAlive(face(h)) || from(h) != v)
      return "vertex " + std::to_string(v) + " has a bad half-edge";
    Index fan = 0;
    forEachOutgoing(v, [&](Index) { ++fan; });
    if (fan != incident[v]) return "vertex " + std::to_string(v) + " is not manifold";
    if (he_[h].opposite != kInvalid) {  // then no incident boundary edge may exist
      bool boundary = false;
      forEachOutgoing(v, [&](Index e) { boundary |= he_[e].opposite == kInvalid; });
      if (boundary) return "vertex " + std::to_string(v) + " does not start at its boundary";
    }
  }
  if (verts != numVertices_) return "vertex count is wrong";
  return {};
}

TriMesh::Index TriMesh::numBoundaryEdges() const {
  Index n = 0;
  for (Index f = 0; f < faceSlots(); ++f)
    if (faceAlive(f))
      for (int i = 0; i < 3; ++i) n += he_[3 * f + i].opposite == kInvalid;
  return n;
}

int TriMesh::eulerCharacteristic() const {
  const Index edges = (3 * numFaces_ + numBoundaryEdges()) / 2;
  return numVertices_ - edges + numFaces_;
}

}  // namespace remesh6d
