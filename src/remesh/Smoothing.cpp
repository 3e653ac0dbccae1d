// Vertex smoothing (Section 4.3): move v towards the barycentre of its faces with
// a relaxation factor, snap it onto the surface, and keep the move only when the
// smallest 6D angle around v improves and no face inverts; then FLIPEDGES on its
// link edges.
//
// The barycentres are weighted by the faces' 6D areas: the 3D part of the 6D
// centroid of v's cell, as a centroidal Voronoi step in R^6 would move it, so the
// smoothing pulls towards 6D, not 3D, isotropy.
#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

void PatchRemesher::smoothAllVertices() {
  dirty_.resize(static_cast<std::size_t>(mesh_.vertexSlots()), 1);
  for (Index v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!dirty_[v] || !mesh_.vertexAlive(v) || mesh_.isLocked(v) || mesh_.isBoundaryVertex(v))
      continue;
    dirty_[v] = 0;
    smoothVertex(v);
  }
}

bool PatchRemesher::smoothVertex(Index v) {
  const TriMesh::Vertex& vv = mesh_.vertex(v);
  Vec3 target = Vec3::Zero();
  double weight = 0.0;
  double before = -1.0;  // largest cosine of a smallest angle: compared, never acos'd
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
    const Vec3 &pb = mesh_.position(b), &pc = mesh_.position(c);
    const double area = metric_.area(vv.x, vv.n, pb, mesh_.normal(b), pc, mesh_.normal(c));
    target += area * (vv.x + pb + pc) / 3.0;
    weight += area;
    before = std::max(before, minAngleCosine(v, b, c));
  });
  if (!(weight > 0.0)) return false;
  target /= weight;

  const Vec3 goal = vv.x + options_.relaxation * (target - vv.x);
  const Vec2 hint = vv.uv;
  const SurfacePoint q = surface_.closestPoint(goal, &hint);

  // The cheap test first: the smallest 6D angle must improve.
  double after = -1.0;
  mesh_.forEachOutgoing(v, [&](Index h) {
    const Index b = mesh_.to(h), c = mesh_.from(TriMesh::prev(h));
    after = std::max(after, metric_.minAngleCosine(q.x, q.n, mesh_.position(b), mesh_.normal(b),
                                                   mesh_.position(c), mesh_.normal(c)));
  });
  if (!(after < before)) return false;
  bool inverted = false;
  mesh_.forEachOutgoing(v, [&](Index h) {
    if (inverted) return;
    const auto& vb = mesh_.vertex(mesh_.to(h));
    const auto& vc = mesh_.vertex(mesh_.from(TriMesh::prev(h)));
    inverted = isInvertedAt(q.x, q.uv, vb.x, vb.uv, vc.x, vc.uv);
  });
  if (inverted) return false;

  mesh_.move(v, q.x, q.n, q.uv);
  ++stats_.moves;
  // Every face around v was just found not inverted at the new position.
  mesh_.forEachOutgoing(v, [&](Index h) { rememberFace(TriMesh::face(h), false); });
  pushLinkEdges(v);
  flipEdges();
  return true;
}

}  // namespace remesh6d
