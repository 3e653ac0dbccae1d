// The curve stage: feature curves are sampled once, before the patches, so that
// patches sharing a curve share its nodes (conformity by construction).
#include "remesh/CurveStage.hpp"

#include <algorithm>
#include <cmath>

#include "metric/Metric6D.hpp"

namespace remesh6d {

namespace {

// The 6D lengths of a curve edge, one per patch along the curve (each side has
// its own normal), and each side's local target at a node.
class CurveMetric {
 public:
  CurveMetric(const Curve& curve, const std::vector<const CurveSide*>& sides,
              const RemeshOptions& options)
      : curve_(curve),
        sides_(sides),
        metric_(options.normalWeight()),
        targetLength_(options.targetLength),
        floor_(options.sizeFloor()) {}

  std::size_t numSides() const { return std::max<std::size_t>(1, sides_.size()); }

  // Appends, per side, the normal and the local target at `node`: L, or twice
  // that side's clearance. Across a strip of width w, curve edges of length d
  // make triangles whose smallest angle is about atan(2 w / d): d <= 1.5 * 2 w
  // (the longest edge the split rule leaves) keeps it above 33 degrees, above
  // theta_min. Or the side's graded size, where its other curves are finer.
  void describe(const CurveNode& node, std::vector<Vec3>& normals,
                std::vector<double>& targets) const {
    if (sides_.empty()) {
      normals.push_back(Vec3::Zero());
      targets.push_back(targetLength_);
      return;
    }
    CurvePoint p = curve_.evaluate(node.t);
    p.x = node.x;
    for (const CurveSide* side : sides_) {
      const Vec3 n = side->normalAt(p);
      normals.push_back(n);
      targets.push_back(
          side->gradedSize(node.x, n, std::min(targetLength_, 2.0 * side->clearance(node.x, n))));
    }
  }

  // How long the edge a-b is for the side that finds it longest: its 6D length
  // with that side's normals over that side's target (the smaller of the ends',
  // not below the floor: a gap much narrower than L between two curves is a
  // modelling detail, fridge_opened's hinges are curves 0.005 apart against
  // L = 5.2, and following it costs hundreds of thousands of triangles; like
  // Gmsh's Mesh.MeshSizeMin, the spacing stops there). A side's own ratio: a
  // plane beside a small cylinder needs its edges short for the cylinder's
  // normals, not for its own target, which would make them shorter still.
  double ratio(const CurveNode& a, const Vec3* na, const double* ta, const CurveNode& b,
               const Vec3* nb, const double* tb) const {
    if (sides_.empty()) return (a.x - b.x).norm() / std::max(std::min(ta[0], tb[0]), floor_);
    double r = 0.0;
    for (std::size_t s = 0; s < sides_.size(); ++s)
      r = std::max(
          r, metric_.length(a.x, na[s], b.x, nb[s]) / std::max(std::min(ta[s], tb[s]), floor_));
    return r;
  }

 private:
  const Curve& curve_;
  const std::vector<const CurveSide*>& sides_;
  Metric6D metric_;
  double targetLength_, floor_;
};

}  // namespace

std::vector<CurveNode> resampleCurve(const Curve& curve, const std::vector<const CurveSide*>& sides,
                                     std::vector<CurveNode> nodes, const RemeshOptions& options) {
  const CurveMetric metric(curve, sides, options);
  const std::size_t ns = metric.numSides();
  // Per node and side: the normal, and the local target.
  std::vector<Vec3> normals;
  std::vector<double> targets;
  for (const CurveNode& node : nodes) metric.describe(node, normals, targets);
  const auto ratio = [&](const std::vector<CurveNode>& at, const std::vector<Vec3>& n,
                         const std::vector<double>& t, std::size_t i, std::size_t j) {
    return metric.ratio(at[i], &n[i * ns], &t[i * ns], at[j], &n[j * ns], &t[j * ns]);
  };

  // Split: every edge longer than 1.5 times its target at the curve point
  // closest to its midpoint.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<CurveNode> out{nodes.front()};
    std::vector<Vec3> outNormals(normals.begin(), normals.begin() + ns);
    std::vector<double> outTargets(targets.begin(), targets.begin() + ns);
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      const double lo = std::min(nodes[i].t, nodes[i + 1].t);
      const double hi = std::max(nodes[i].t, nodes[i + 1].t);
      const Vec3 chordMid = 0.5 * (nodes[i].x + nodes[i + 1].x);
      // Parameters as close as roundoff allows: no midpoint left to add. Nor
      // below the smallest edge the patches may make: where the normal jumps
      // the 6D length never falls below the jump.
      if (ratio(nodes, normals, targets, i, i + 1) > kLongEdge &&
          hi - lo > 1e-14 * std::max(1.0, std::abs(hi)) &&
          (nodes[i + 1].x - nodes[i].x).norm() >= 2.0 * options.minEdgeLengthAt(chordMid)) {
        const double hint = 0.5 * (nodes[i].t + nodes[i + 1].t);
        const CurvePoint p = curve.closestPoint(chordMid, &hint);
        // Keep the parameter strictly between its neighbours (a closest point can
        // jump on a curve that nearly touches itself).
        const CurveNode mid =
            p.t > lo && p.t < hi ? CurveNode{p.x, p.t} : CurveNode{curve.evaluate(hint).x, hint};
        out.push_back(mid);
        metric.describe(mid, outNormals, outTargets);
        changed = true;
      }
      out.push_back(nodes[i + 1]);
      outNormals.insert(outNormals.end(), normals.begin() + (i + 1) * ns,
                        normals.begin() + (i + 2) * ns);
      outTargets.insert(outTargets.end(), targets.begin() + (i + 1) * ns,
                        targets.begin() + (i + 2) * ns);
    }
    nodes.swap(out);
    normals.swap(outNormals);
    targets.swap(outTargets);
  }

  // Merge: drop an interior node next to a short edge when the merged edge is
  // not long. Greedy left to right, repeated until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
      const bool shortSide = ratio(nodes, normals, targets, i - 1, i) < kShortEdge ||
                             ratio(nodes, normals, targets, i, i + 1) < kShortEdge;
      if (!shortSide || ratio(nodes, normals, targets, i - 1, i + 1) > kLongEdge) continue;
      nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(i));
      normals.erase(normals.begin() + static_cast<std::ptrdiff_t>(i * ns),
                    normals.begin() + static_cast<std::ptrdiff_t>((i + 1) * ns));
      targets.erase(targets.begin() + static_cast<std::ptrdiff_t>(i * ns),
                    targets.begin() + static_cast<std::ptrdiff_t>((i + 1) * ns));
      changed = true;
    }
  }
  return nodes;
}

namespace {

// A curve node on a concave arc (a hole's rim seen from the face around it)
// can lie past the apex of the coarse boundary face it splits, and the two new
// faces fold (as1_tu_203, block.stp: hundreds of inverted faces on planes).
// Flipping the side of the face that the node lies beyond brings a farther
// apex, as a point location walk would. Returns the edge to split (same ends).
TriMesh::Index clearWayForSplit(TriMesh& mesh, TriMesh::Index h, const Vec3& x, Vec3 normal) {
  const TriMesh::Index a = mesh.from(h), b = mesh.to(h);
  constexpr int kMaxFlips = 32;
  for (int flips = 0; flips < kMaxFlips; ++flips) {
    if (mesh.opposite(h) != TriMesh::kInvalid) return h;  // an inner curve: both sides
    const TriMesh::Index p = mesh.from(h), r = mesh.to(h);
    const TriMesh::Index c = mesh.from(TriMesh::prev(h));
    const Vec3 n = normal.squaredNorm() > 0 ? normal : mesh.faceNormal(TriMesh::face(h));
    const auto orient = [&](const Vec3& u, const Vec3& v, const Vec3& w) {
      return (v - u).cross(w - u).dot(n);
    };
    const Vec3 &pp = mesh.position(p), &pr = mesh.position(r), &pc = mesh.position(c);
    TriMesh::Index side = TriMesh::kInvalid;
    if (orient(pp, x, pc) <= 0)
      side = TriMesh::prev(h);  // x beyond c -> p
    else if (orient(x, pr, pc) <= 0)
      side = TriMesh::next(h);  // x beyond r -> c
    if (side == TriMesh::kInvalid || !mesh.flip(side)) return h;
    h = mesh.findHalfedge(a, b);
    if (h == TriMesh::kInvalid) h = mesh.findHalfedge(b, a);
  }
  return h;
}

}  // namespace

std::vector<TriMesh::Index> conformChain(TriMesh& mesh, const Surface& surface,
                                         const std::vector<TriMesh::Index>& chainIn,
                                         const std::vector<double>& chainTIn,
                                         const std::vector<CurveNode>& target) {
  std::vector<TriMesh::Index> chain = chainIn;
  std::vector<double> chainT = chainTIn;
  const double span = std::abs(chainT.back() - chainT.front());
  const double tol = 1e-12 * std::max(1.0, span);
  auto edgeBetween = [&](TriMesh::Index a, TriMesh::Index b) {
    const TriMesh::Index h = mesh.findHalfedge(a, b);
    return h != TriMesh::kInvalid ? h : mesh.findHalfedge(b, a);
  };
  auto isTarget = [&](double t) {
    return std::any_of(target.begin(), target.end(),
                       [&](const CurveNode& n) { return std::abs(n.t - t) <= tol; });
  };
  // A target a hair from an old chain node (CadRemesher keeps a node one patch
  // could not remove in place of a resampled one nearby, and the other patch
  // has that resampled one): the old node moves there. Splitting beside it and
  // collapsing it over a hair-thin edge can both be refused, and two patches
  // would then trade their nodes forever (block.stp, curve 438).
  double chainLength = 0.0;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    chainLength += (mesh.position(chain[i + 1]) - mesh.position(chain[i])).norm();
  const double hair = 1e-7 * chainLength;

  // 1. Insert the target nodes that the chain lacks.
  for (std::size_t k = 1; k + 1 < target.size(); ++k) {
    const double t = target[k].t;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const double lo = std::min(chainT[i], chainT[i + 1]);
      const double hi = std::max(chainT[i], chainT[i + 1]);
      if (std::abs(t - chainT[i]) <= tol || std::abs(t - chainT[i + 1]) <= tol) break;
      if (!(t > lo && t < hi)) continue;
      bool moved = false;
      for (const std::size_t j : {i, i + 1}) {
        if (j == 0 || j + 1 == chain.size() || isTarget(chainT[j]) ||
            (mesh.position(chain[j]) - target[k].x).norm() > hair)
          continue;
        const Vec2 hint = mesh.vertex(chain[j]).uv;
        const SurfacePoint q = surface.closestPoint(target[k].x, &hint);
        mesh.move(chain[j], target[k].x, q.n, q.uv);
        chainT[j] = t;
        moved = true;
        break;
      }
      if (moved) break;
      TriMesh::Index h = edgeBetween(chain[i], chain[i + 1]);
      if (h == TriMesh::kInvalid) break;
      const auto& va = mesh.vertex(chain[i]);
      const auto& vb = mesh.vertex(chain[i + 1]);
      const double w = (t - chainT[i]) / (chainT[i + 1] - chainT[i]);
      const Vec2 hint = surface.blendParameters(va.uv, vb.uv, w);
      const SurfacePoint q = surface.closestPoint(target[k].x, &hint);
      h = clearWayForSplit(mesh, h, target[k].x, q.n);
      const TriMesh::Index v =
          mesh.split(h, TriMesh::makeVertex(target[k].x, q.n, q.uv), /*onFeature=*/true);
      chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(i + 1), v);
      chainT.insert(chainT.begin() + static_cast<std::ptrdiff_t>(i + 1), t);
      break;
    }
  }

  // 2. Remove the old nodes that are not targets, onto a chain neighbour.
  for (std::size_t i = 1; i + 1 < chain.size();) {
    if (isTarget(chainT[i])) {
      ++i;
      continue;
    }
    // Locked by an earlier round (the CAD path conforms again when another patch
    // had to keep a node): an interior chain node belongs to this curve alone,
    // and the lock is put back below on whatever stays.
    mesh.unlockVertex(chain[i]);
    bool removed = false;
    for (const std::size_t j : {i + 1, i - 1}) {
      const TriMesh::Index h = mesh.findHalfedge(chain[i], chain[j]);
      if (h != TriMesh::kInvalid && mesh.collapse(h) != TriMesh::kInvalid) {
        removed = true;
        break;
      }
    }
    if (removed) {
      chain.erase(chain.begin() + static_cast<std::ptrdiff_t>(i));
      chainT.erase(chainT.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }

  // 3. Lock it: the patch stage never touches feature curves.
  for (std::size_t i = 0; i < chain.size(); ++i) {
    mesh.lockVertex(chain[i]);
    if (i + 1 < chain.size()) {
      const TriMesh::Index h = edgeBetween(chain[i], chain[i + 1]);
      if (h != TriMesh::kInvalid) mesh.lockEdge(h);
    }
  }
  return chain;
}

}  // namespace remesh6d
