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

  // Split every edge longer than `limit` at the curve point closest to its midpoint.
  std::vector<Vec3> normals = normalsOf(nodes);
  auto refine = [&](double limit) {
    for (bool changed = true; changed;) {
      changed = false;
      std::vector<CurveNode> out{nodes.front()};
      std::vector<Vec3> outNormals(normals.begin(), normals.begin() + ns);
      for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
        if (metric.length(nodes[i], &normals[i * ns], nodes[i + 1], &normals[(i + 1) * ns]) >
                limit &&
            (nodes[i].x - nodes[i + 1].x).norm() >= 2.0 * options.minEdgeLength) {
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
  };

  // Equal 6D spacing: on a polyline fine enough to measure the curve's 6D length
  // (edges below L / 4), place round(length / L) edges of equal 6D length. The
  // greedy merge we had (drop a node next to an edge shorter than L / 2) left
  // neighbouring border edges from 0.5 L to 1.35 L, and the triangles on them bad.
  refine(0.25 * options.targetLength);
  std::vector<double> arc(nodes.size(), 0.0);
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
    arc[i + 1] =
        arc[i] + metric.length(nodes[i], &normals[i * ns], nodes[i + 1], &normals[(i + 1) * ns]);
  const double total = arc.back();
  const long edges = std::max(1L, std::lround(total / options.targetLength));
  std::vector<CurveNode> sampled{nodes.front()};
  for (std::size_t k = 1, i = 0; k < static_cast<std::size_t>(edges); ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(edges);
    while (i + 2 < nodes.size() && arc[i + 1] < s) ++i;
    const double w = arc[i + 1] > arc[i] ? (s - arc[i]) / (arc[i + 1] - arc[i]) : 0.5;
    const double t = nodes[i].t + std::clamp(w, 0.0, 1.0) * (nodes[i + 1].t - nodes[i].t);
    sampled.push_back(CurveNode{curve.evaluate(t).x, t});
  }
  sampled.push_back(nodes.back());
  nodes.swap(sampled);
  normals = normalsOf(nodes);
  refine(longLength);  // a safeguard: equal spacing leaves every edge near L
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
