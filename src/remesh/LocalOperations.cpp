// Local operations of Section 4.3 with their geometric checks: vertex insertion
// on an edge and edge collapse, each followed by FLIPEDGES on the link edges; the
// inverted-face test of Section 4.1 and the 6D quality measures they rely on.
#include <algorithm>
#include <cmath>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
// Flat up to rounding: heights below 1e-6 of the edge lengths.
constexpr double kFlatTolerance = 1e-12;
// Within this many degrees of the inversion threshold a face stands almost across
// the surface (FlipEdges.cpp); at most half the threshold, so that a face nearly
// inverted is never an inverted one.
constexpr double kNearlyInvertedMarginDeg = 3.0;
// Below the cosine of every threshold, 180 degrees included.
constexpr double kDegenerateCos = -2.0;
// A face whose height is below this fraction of its longest edge is flat up to
// rounding: its normal is noise (normalCos).
constexpr double kFlatFaceHeight = 1e-12;

Vec3 arcMidpoint(const Vec3& a, const Vec3& na, const Vec3& b, const Vec3& nb) {
  const Vec3 chord = b - a;
  const Vec3 mean = na + nb;
  const double cosTurn = std::clamp(na.dot(nb), -1.0, 1.0);
  if (!(mean.squaredNorm() > 1e-12) || cosTurn >= 1.0) return 0.5 * (a + b);
  // A circular arc turning by theta over the chord c bulges by |c| tan(theta/4) / 2,
  // outwards where the normals open along the edge (convex), inwards otherwise.
  const double bulge = 0.5 * chord.norm() * std::tan(0.25 * std::acos(cosTurn));
  const double side = (nb - na).dot(chord) >= 0.0 ? 1.0 : -1.0;
  return 0.5 * (a + b) + side * bulge * mean.normalized();
}

}  // namespace

PatchRemesher::PatchRemesher(TriMesh& mesh, const Surface& surface, const RemeshOptions& options)
    : mesh_(mesh),
      surface_(surface),
      options_(options),
      metric_(options.normalWeight()),
      cosInversion_(std::cos(options.inversionAngleDeg * kDegree)),
      cosSplitGuard_(
          std::cos(std::max(0.0, options.inversionAngleDeg - options.splitGuardDeg) * kDegree)),
      cosNearlyInverted_(
          std::cos((options.inversionAngleDeg -
                    std::min(kNearlyInvertedMarginDeg, 0.5 * options.inversionAngleDeg)) *
                   kDegree)),
      longLength_(kLongEdge * options.targetLength),
      shortLength_(kShortEdge * options.targetLength),
      minAngle_(options.minAngleDeg * kDegree),
      cosHalfMinAngle_(options.badAngleCosine()),
      maxAngle_((180.0 - 2.0 * options.minAngleDeg) * kDegree) {}

bool PatchRemesher::guardsSplitAt(const Vec3& x) const {
  if (options_.splitGuardBoxes.empty()) return true;
  for (const GuardBox& b : options_.splitGuardBoxes)
    if ((x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all()) return true;
  return false;
}

double PatchRemesher::normalCos(const Vec3& pa, const Vec2& uva, const Vec3& pb, const Vec2& uvb,
                                const Vec3& pc, const Vec2& uvc) const {
  const Vec3 n = (pb - pa).cross(pc - pa);
  const double len = n.norm();
  // A face flat up to rounding has a normal made of rounding errors, which can
  // pass the inversion test either way: block.stp's plane 204 had a node 7e-16
  // off a curve chord, and the moves that followed folded its ring across the
  // chord (crossing the cylinder below).
  const double longest =
      std::max({(pb - pa).squaredNorm(), (pc - pa).squaredNorm(), (pc - pb).squaredNorm()});
  if (!(len > kFlatFaceHeight * longest)) return kDegenerateCos;
  const Vec2 hint =
      surface_.blendParameters(surface_.blendParameters(uva, uvb, 0.5), uvc, 1.0 / 3.0);
  const SurfacePoint q = surface_.closestPoint((pa + pb + pc) / 3.0, &hint);
  return n.dot(q.n) / len;
}

double PatchRemesher::normalCos(Index a, Index b, Index c) const {
  const auto& va = mesh_.vertex(a);
  const auto& vb = mesh_.vertex(b);
  const auto& vc = mesh_.vertex(c);
  return normalCos(va.x, va.uv, vb.x, vb.uv, vc.x, vc.uv);
}

double PatchRemesher::faceNormalCos(Index f) {
  if (static_cast<std::size_t>(f) < faceNormalCos_.size() && !std::isnan(faceNormalCos_[f]))
    return faceNormalCos_[f];
  const auto t = mesh_.faceVertices(f);
  const double cosine = normalCos(t[0], t[1], t[2]);
  rememberFace(f, cosine);
  return cosine;
}

bool PatchRemesher::isFaceInverted(Index f) {
  return faceNormalCos(f) < cosInversion_;
}

double PatchRemesher::minAngleCosine(Index a, Index b, Index c) const {
  return metric_.minAngleCosine(mesh_.position(a), mesh_.normal(a), mesh_.position(b),
                                mesh_.normal(b), mesh_.position(c), mesh_.normal(c));
}

bool PatchRemesher::isFlatQuad(Index a, Index b, Index c, Index d) const {
  // The Gram determinant of b - a, c - a, d - a in R^6 is the squared volume of the
  // tetrahedron; relative to the three squared lengths it is a squared height ratio.
  const Vec3 &pa = mesh_.position(a), &na = mesh_.normal(a);
  const Vec3 &pb = mesh_.position(b), &nb = mesh_.normal(b);
  const Vec3 &pc = mesh_.position(c), &nc = mesh_.normal(c);
  const Vec3 &pd = mesh_.position(d), &nd = mesh_.normal(d);
  const double g11 = metric_.squaredLength(pa, na, pb, nb);
  const double g22 = metric_.squaredLength(pa, na, pc, nc);
  const double g33 = metric_.squaredLength(pa, na, pd, nd);
  const double g12 = metric_.dot(pa, na, pb, nb, pc, nc);
  const double g13 = metric_.dot(pa, na, pb, nb, pd, nd);
  const double g23 = metric_.dot(pa, na, pc, nc, pd, nd);
  const double gram =
      g11 * (g22 * g33 - g23 * g23) - g12 * (g12 * g33 - g23 * g13) + g13 * (g12 * g23 - g22 * g13);
  return gram <= kFlatTolerance * g11 * g22 * g33;
}

double PatchRemesher::length(Index a, Index b) const {
  return metric_.length(mesh_.position(a), mesh_.normal(a), mesh_.position(b), mesh_.normal(b));
}

bool PatchRemesher::landsOnNeighbour(Index v, const Vec3& x) const {
  bool near = false;
  mesh_.forEachOutgoing(v, [&](Index h) {
    near = near || (mesh_.position(mesh_.to(h)) - x).squaredNorm() <
                       options_.minEdgeLength * options_.minEdgeLength;
  });
  return near;
}

PatchRemesher::Index PatchRemesher::splitEdge(Index h) {
  if (mesh_.isLockedEdge(h)) return TriMesh::kInvalid;
  const auto& va = mesh_.vertex(mesh_.from(h));
  const auto& vb = mesh_.vertex(mesh_.to(h));
  const Vec3 chordMid = 0.5 * (va.x + vb.x);
  const double hmin = options_.minEdgeLengthAt(chordMid);
  if ((va.x - vb.x).squaredNorm() < 4.0 * hmin * hmin) return TriMesh::kInvalid;
  const Vec2 hint = surface_.blendParameters(va.uv, vb.uv, 0.5);
  SurfacePoint q = surface_.closestPoint(chordMid, &hint);
  // A long edge around a narrow fillet: the chord's midpoint lies inside the arc
  // by more than the fillet's width, and its closest point falls past the trim
  // line. The midpoint of the arc through a and b with their normals does not.
  if (q.trimmed) q = surface_.closestPoint(arcMidpoint(va.x, va.n, vb.x, vb.n), &hint);
  // A midpoint off the trimmed face would become an interior vertex on its
  // boundary (cylinder_small_fillet: interior vertices piled onto the fillet's
  // trim circle, zero-length edges).
  if (q.trimmed) {
    ++stats_.splitRefusedTrimmed;
    return TriMesh::kInvalid;
  }
  // The snapped midpoint on top of a vertex of the two faces: a cap (a, b, c)
  // with c at ab's surface midpoint (left by FLIPEDGES on a thin fillet), or a
  // projection clamped onto a degenerate bound (a cone's apex at the end of its
  // parameter range, crankarm). A second vertex there is a zero-length edge.
  const double tooClose = options_.minEdgeLength * options_.minEdgeLength;
  for (const Index e : {h, mesh_.opposite(h)}) {
    if (e == TriMesh::kInvalid) continue;
    for (const Index corner : {e, TriMesh::next(e), TriMesh::prev(e)})
      if ((mesh_.position(mesh_.from(corner)) - q.x).squaredNorm() < tooClose) {
        ++stats_.splitRefusedTrimmed;
        return TriMesh::kInvalid;
      }
  }
  // On a crude mesh the snapped point can turn a new face over; FLIPEDGES would
  // then flip the edge back and the split would repeat forever. Refuse such a
  // split; refining the neighbours first usually makes it possible later. An old
  // face inverted already may be split into inverted faces, but not into worse
  // ones: splitting inverted faces at will spread them (m6_screw.step's thread,
  // surface 9: 850 inverted faces at the end, 3 with this rule). With
  // options.splitGuardDeg the threshold is that much stricter, within
  // options.splitGuardBoxes when there are any.
  // The new faces' normal cosines, kept for the cache: face (p, v, c) seen from
  // v is (v, c, p), face (v, r, c) is (v, r, c); stored as (to, after-to, cos).
  struct NewFace {
    Index to, next;
    double cos;
  } newFaces[4];
  int newCount = 0;
  const double cosRefused =
      cosSplitGuard_ > cosInversion_ && guardsSplitAt(q.x) ? cosSplitGuard_ : cosInversion_;
  bool guardRefuses = false;  // the paper's rule takes the split, the guard does not
  const Index g = mesh_.opposite(h);
  for (const Index e : {h, g}) {
    if (e == TriMesh::kInvalid) continue;
    const double before = faceNormalCos(TriMesh::face(e));
    const Index ip = mesh_.from(e), ir = mesh_.to(e), ic = mesh_.from(TriMesh::prev(e));
    const auto& p = mesh_.vertex(ip);
    const auto& r = mesh_.vertex(ir);
    const auto& c = mesh_.vertex(ic);
    const double cosPqc = normalCos(p.x, p.uv, q.x, q.uv, c.x, c.uv);
    const double cosQrc = normalCos(q.x, q.uv, r.x, r.uv, c.x, c.uv);
    const double after = std::min(cosPqc, cosQrc);
    if (after < cosInversion_ && after < std::min(before, cosInversion_)) {
      ++stats_.splitRefusedInverted;
      return TriMesh::kInvalid;
    }
    // The other face may still be one the paper's rule refuses: counted as such.
    guardRefuses = guardRefuses || (after < cosRefused && after < std::min(before, cosRefused));
    newFaces[newCount++] = {ic, ip, cosPqc};
    newFaces[newCount++] = {ir, ic, cosQrc};
  }
  if (guardRefuses) {
    ++stats_.splitRefusedFoldGuard;
    return TriMesh::kInvalid;
  }
  const Index v = mesh_.split(h, TriMesh::makeVertex(q.x, q.n, q.uv));
  if (v == TriMesh::kInvalid) return v;
  setSizeOfSplit(v);
  ++stats_.splits;
  mesh_.forEachOutgoing(v, [&](Index e) {
    const Index to = mesh_.to(e), next = mesh_.from(TriMesh::prev(e));
    forgetFace(TriMesh::face(e));
    for (int k = 0; k < newCount; ++k)
      if (newFaces[k].to == to && newFaces[k].next == next)
        rememberFace(TriMesh::face(e), newFaces[k].cos);
  });
  pushLinkEdges(v);
  flipEdges();
  return v;
}

double PatchRemesher::collapseQuality(Index h, double maxLength, double targetFactor) {
  const Index a = mesh_.from(h), b = mesh_.to(h);
  if (mesh_.isLocked(a) || !mesh_.canCollapse(h)) {
    ++stats_.collapseRefusedTopology;
    return -1.0;
  }
  const Index f = TriMesh::face(h);
  const Index g = mesh_.opposite(h);
  const Index gf = g == TriMesh::kInvalid ? TriMesh::kInvalid : TriMesh::face(g);
  const auto& vb = mesh_.vertex(b);
  // The faces of a that survive, with a replaced by b: no long edge; their worst angle.
  double worst = kPi;
  bool tooLong = false;
  mesh_.forEachOutgoing(a, [&](Index e) {
    const Index fe = TriMesh::face(e);
    if (tooLong || fe == f || fe == gf) return;
    const Index p = mesh_.to(e), r = mesh_.from(TriMesh::prev(e));
    const Vec3 &pp = mesh_.position(p), &pr = mesh_.position(r);
    const Vec3 &np = mesh_.normal(p), &nr = mesh_.normal(r);
    if (metric_.length(vb.x, vb.n, pp, np) > std::min(maxLength, targetFactor * targetOf(b, p)) ||
        metric_.length(vb.x, vb.n, pr, nr) > std::min(maxLength, targetFactor * targetOf(b, r))) {
      tooLong = true;
      return;
    }
    worst = std::min(worst, metric_.minAngle(vb.x, vb.n, pp, np, pr, nr));
  });
  if (tooLong) {
    ++stats_.collapseRefusedLength;
    return -1.0;
  }
  return worst;
}

bool PatchRemesher::collapseOnto(Index h) {
  const Index a = mesh_.from(h), b = mesh_.to(h);
  const Index f = TriMesh::face(h);
  const Index g = mesh_.opposite(h);
  const Index gf = g == TriMesh::kInvalid ? TriMesh::kInvalid : TriMesh::face(g);
  const auto& vb = mesh_.vertex(b);

  // The faces of a that survive, with a replaced by b, must not be inverted.
  ring_.clear();
  mesh_.forEachOutgoing(a, [&](Index e) { ring_.push_back(e); });
  ringCos_.resize(ring_.size());
  for (std::size_t i = 0; i < ring_.size(); ++i) {
    const Index e = ring_[i];
    const Index fe = TriMesh::face(e);
    if (fe == f || fe == gf) continue;
    const auto& vp = mesh_.vertex(mesh_.to(e));
    const auto& vr = mesh_.vertex(mesh_.from(TriMesh::prev(e)));
    ringCos_[i] = normalCos(vb.x, vb.uv, vp.x, vp.uv, vr.x, vr.uv);
    if (ringCos_[i] < cosInversion_) {
      ++stats_.collapseRefusedInverted;
      return false;
    }
  }
  if (mesh_.collapse(h) == TriMesh::kInvalid) {
    ++stats_.collapseRefusedFold;
    return false;
  }
  ++stats_.collapses;
  // a's surviving faces (now b's) were just measured; b's own are unchanged.
  for (std::size_t i = 0; i < ring_.size(); ++i)
    if (TriMesh::face(ring_[i]) != f && TriMesh::face(ring_[i]) != gf)
      rememberFace(TriMesh::face(ring_[i]), ringCos_[i]);
  // The paper pushes b's link edges. Where a stood between b and two curve
  // nodes, the collapse leaves an ear, three consecutive nodes of one curve,
  // whose inner edge is a spoke of b: pushed too (screw.step's cone strip kept
  // two ears of 0.6 degrees). Pushing every spoke flips more and, measured on
  // the models of cad_inputs, leaves more patches below the quality asked.
  pushLinkEdges(b);
  pushEarEdges(b);
  flipEdges();
  return true;
}

bool PatchRemesher::collapseEdge(Index h, double maxLength) {
  if (mesh_.isLockedEdge(h)) return false;
  // The first endpoint for which no face inverts stays (Section 4.3). Keeping the
  // one with the better surviving faces instead was measured: no better overall
  // (f3 and f4 at s = 5 worse, f4 at s = 1 better), so the paper's rule stays.
  for (const Index e : {h, mesh_.opposite(h)})
    if (collapseQuality(e, maxLength) >= 0.0 && collapseOnto(e)) return true;
  return false;
}

}  // namespace remesh6d
