// The curve stage: feature curves are sampled once, before the patches, so that
// patches sharing a curve share its nodes (conformity by construction).
#include <algorithm>
#include <cmath>

#include "metric/Metric6D.hpp"
#include "remesh/Remesher.hpp"

namespace remesh6d {

namespace {

// 6D length of a curve edge: the largest over the patches along the curve.
class CurveMetric {
 public:
  CurveMetric(const Curve& curve, const std::vector<const CurveSide*>& sides, double weight)
      : curve_(curve), sides_(sides), metric_(weight) {}

  // Normals of every side at a node, appended to `out`.
  void normals(const CurveNode& node, std::vector<Vec3>& out) const {
    CurvePoint p = curve_.evaluate(node.t);
    p.x = node.x;
    for (const CurveSide* side : sides_) out.push_back(side->normalAt(p));
  }
  double length(const CurveNode& a, const Vec3* na, const CurveNode& b, const Vec3* nb) const {
    if (sides_.empty()) return (a.x - b.x).norm();
    double l = 0.0;
    for (std::size_t s = 0; s < sides_.size(); ++s)
      l = std::max(l, metric_.length(a.x, na[s], b.x, nb[s]));
    return l;
  }
  std::size_t numSides() const { return std::max<std::size_t>(1, sides_.size()); }

 private:
  const Curve& curve_;
  const std::vector<const CurveSide*>& sides_;
  Metric6D metric_;
};

}  // namespace

std::vector<CurveNode> resampleCurve(const Curve& curve, const std::vector<const CurveSide*>& sides,
                                     std::vector<CurveNode> nodes, const RemeshOptions& options) {
  const double longLength = 1.5 * options.targetLength;
  const double shortLength = 0.5 * options.targetLength;
  const CurveMetric metric(curve, sides, options.normalWeight());
  const std::size_t ns = metric.numSides();
  auto normalsOf = [&](const std::vector<CurveNode>& list) {
    std::vector<Vec3> n;
    n.reserve(list.size() * ns);
    for (const CurveNode& node : list) {
      metric.normals(node, n);
      if (sides.empty()) n.push_back(Vec3::Zero());
    }
    return n;
  };

  // Split: every edge longer than 1.5 L at the curve point closest to its midpoint.
  std::vector<Vec3> normals = normalsOf(nodes);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<CurveNode> out{nodes.front()};
    std::vector<Vec3> outNormals(normals.begin(), normals.begin() + ns);
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
      if (metric.length(nodes[i], &normals[i * ns], nodes[i + 1], &normals[(i + 1) * ns]) >
          longLength) {
        const double hint = 0.5 * (nodes[i].t + nodes[i + 1].t);
        const CurvePoint p = curve.closestPoint(0.5 * (nodes[i].x + nodes[i + 1].x), &hint);
        // Keep the parameter strictly between its neighbours (a closest point can
        // jump on a curve that nearly touches itself).
        const double lo = std::min(nodes[i].t, nodes[i + 1].t);
        const double hi = std::max(nodes[i].t, nodes[i + 1].t);
        const CurveNode mid =
            p.t > lo && p.t < hi ? CurveNode{p.x, p.t} : CurveNode{curve.evaluate(hint).x, hint};
        out.push_back(mid);
        metric.normals(mid, outNormals);
        if (sides.empty()) outNormals.push_back(Vec3::Zero());
        changed = true;
      }
      out.push_back(nodes[i + 1]);
      outNormals.insert(outNormals.end(), normals.begin() + (i + 1) * ns,
                        normals.begin() + (i + 2) * ns);
    }
    nodes.swap(out);
    normals.swap(outNormals);
  }

  // Merge: drop an interior node next to a short edge when the merged edge is
  // not long. Greedy left to right, repeated until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
      const Vec3* nPrev = &normals[(i - 1) * ns];
      const Vec3* nHere = &normals[i * ns];
      const Vec3* nNext = &normals[(i + 1) * ns];
      const bool shortSide = metric.length(nodes[i - 1], nPrev, nodes[i], nHere) < shortLength ||
                             metric.length(nodes[i], nHere, nodes[i + 1], nNext) < shortLength;
      if (!shortSide || metric.length(nodes[i - 1], nPrev, nodes[i + 1], nNext) > longLength)
        continue;
      nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(i));
      normals.erase(normals.begin() + static_cast<std::ptrdiff_t>(i * ns),
                    normals.begin() + static_cast<std::ptrdiff_t>((i + 1) * ns));
      changed = true;
    }
  }
  return nodes;
}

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

  // 1. Insert the target nodes that the chain lacks.
  for (std::size_t k = 1; k + 1 < target.size(); ++k) {
    const double t = target[k].t;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const double lo = std::min(chainT[i], chainT[i + 1]);
      const double hi = std::max(chainT[i], chainT[i + 1]);
      if (std::abs(t - chainT[i]) <= tol || std::abs(t - chainT[i + 1]) <= tol) break;
      if (!(t > lo && t < hi)) continue;
      const TriMesh::Index h = edgeBetween(chain[i], chain[i + 1]);
      if (h == TriMesh::kInvalid) break;
      const auto& va = mesh.vertex(chain[i]);
      const auto& vb = mesh.vertex(chain[i + 1]);
      const double w = (t - chainT[i]) / (chainT[i + 1] - chainT[i]);
      const Vec2 hint = surface.blendParameters(va.uv, vb.uv, w);
      const SurfacePoint q = surface.closestPoint(target[k].x, &hint);
      const TriMesh::Index v =
          mesh.split(h, TriMesh::makeVertex(target[k].x, q.n, q.uv), /*onFeature=*/true);
      chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(i + 1), v);
      chainT.insert(chainT.begin() + static_cast<std::ptrdiff_t>(i + 1), t);
      break;
    }
  }

  // 2. Remove the old nodes that are not targets, onto a chain neighbour.
  auto isTarget = [&](double t) {
    return std::any_of(target.begin(), target.end(),
                       [&](const CurveNode& n) { return std::abs(n.t - t) <= tol; });
  };
  for (std::size_t i = 1; i + 1 < chain.size();) {
    if (isTarget(chainT[i])) {
      ++i;
      continue;
    }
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
