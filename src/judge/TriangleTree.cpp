#include "judge/TriangleTree.hpp"

#include <algorithm>
#include <numeric>

namespace remesh6d {

TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: find the Voronoi region of p
  // among the vertices, edges and face, from signs of dot products only.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Vec3(1, 0, 0)};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Vec3(0, 1, 0)};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, Vec3(1 - v, v, 0)};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Vec3(0, 0, 1)};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, Vec3(1 - w, 0, w)};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), Vec3(0, 1 - w, w)};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) {
    // Only reachable for a degenerate triangle in rounding: the nearest of its
    // three edges is then the exact answer.
    TrianglePoint best{a, Vec3(1, 0, 0)};
    double bestD = (p - a).squaredNorm();
    const Vec3* v[3] = {&a, &b, &c};
    for (int e = 0; e < 3; ++e) {
      const Vec3& s = *v[e];
      const Vec3 d = *v[(e + 1) % 3] - s;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((p - s).dot(d) / l2, 0.0, 1.0) : 0.0;
      const Vec3 x = s + t * d;
      if ((p - x).squaredNorm() < bestD) {
        bestD = (p - x).squaredNorm();
        best.x = x;
        best.barycentric = Vec3::Zero();
        best.barycentric[e] = 1 - t;
        best.barycentric[(e + 1) % 3] = t;
      }
    }
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  return {a + ab * v + ac * w, Vec3(1 - v - w, v, w)};
}

TriangleTree::TriangleTree(const std::vector<Vec3>& points,
                           const std::vector<std::array<int, 3>>& triangles)
    : points_(points), triangles_(triangles) {
  if (triangles.empty()) return;
  order_.resize(triangles.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Vec3> centroids(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    centroids[t] =
        (points[triangles[t][0]] + points[triangles[t][1]] + points[triangles[t][2]]) / 3.0;
  nodes_.reserve(2 * triangles.size() / 4 + 8);
  build(0, static_cast<int>(triangles.size()), centroids);
}

int TriangleTree::build(int first, int count, std::vector<Vec3>& centroids) {
  constexpr int kLeafSize = 4;
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  Vec3 clo = lo, chi = hi;
  for (int i = first; i < first + count; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(points_[triangles_[order_[i]][k]]);
      hi = hi.cwiseMax(points_[triangles_[order_[i]][k]]);
    }
    clo = clo.cwiseMin(centroids[order_[i]]);
    chi = chi.cwiseMax(centroids[order_[i]]);
  }
  nodes_[index].min = lo;
  nodes_[index].max = hi;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split of the centroids along the longest axis of their box: a
  // balanced tree whatever the triangle sizes (anisotropic meshes mix scales).
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half,
                   order_.begin() + first + count,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double TriangleTree::boxDistance2(const Node& n, const Vec3& p) {
  const Vec3 d = (n.min - p).cwiseMax(p - n.max).cwiseMax(0.0);
  return d.squaredNorm();
}

void TriangleTree::overlapping(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const {
  out.clear();
  if (nodes_.empty()) return;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  const auto disjoint = [&](const Vec3& a, const Vec3& b) {
    return (b.array() < lo.array()).any() || (a.array() > hi.array()).any();
  };
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (disjoint(n.min, n.max)) continue;
    if (n.count == 0) {
      stack[top++] = n.left;
      stack[top++] = n.right;
      continue;
    }
    for (int i = n.first; i < n.first + n.count; ++i) {
      const auto& t = triangles_[order_[i]];
      const Vec3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
      if (!disjoint(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c))) out.push_back(order_[i]);
    }
  }
}

TriangleTree::Hit TriangleTree::closest(const Vec3& p, double bound2) const {
  Hit hit;
  hit.squaredDistance = bound2;
  if (nodes_.empty()) return hit;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (boxDistance2(n, p) >= hit.squaredDistance) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const auto& t = triangles_[order_[i]];
        const TrianglePoint q =
            closestPointOnTriangle(p, points_[t[0]], points_[t[1]], points_[t[2]]);
        const double d2 = (q.x - p).squaredNorm();
        if (d2 < hit.squaredDistance) {
          hit.squaredDistance = d2;
          hit.triangle = order_[i];
          hit.x = q.x;
          hit.barycentric = q.barycentric;
        }
      }
      continue;
    }
    // Nearer child last on the stack, so visited first: it tightens the bound.
    const double dl = boxDistance2(nodes_[n.left], p), dr = boxDistance2(nodes_[n.right], p);
    if (dl < dr) {
      stack[top++] = n.right;
      stack[top++] = n.left;
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  if (hit.triangle < 0) hit.squaredDistance = std::numeric_limits<double>::infinity();
  return hit;
}

BoundingBox TriangleTree::box() const {
  BoundingBox b;
  if (!nodes_.empty()) {
    b.extend(nodes_[0].min);
    b.extend(nodes_[0].max);
  }
  return b;
}

TriangleMeshSurface::TriangleMeshSurface(TriangleSoup soup)
    : soup_(std::move(soup)), tree_(soup_.points, soup_.triangles) {
  for (const auto& t : soup_.triangles)
    for (int k = 0; k < 3; ++k) box_.extend(soup_.points[t[k]]);
}

SurfacePoint TriangleMeshSurface::closestPoint(const Vec3& p, const Vec2* /*hint*/) const {
  const TriangleTree::Hit hit = tree_.closest(p);
  SurfacePoint s;
  if (hit.triangle < 0) return s;
  const auto& t = soup_.triangles[hit.triangle];
  s.x = hit.x;
  const Vec3 n =
      (soup_.points[t[1]] - soup_.points[t[0]]).cross(soup_.points[t[2]] - soup_.points[t[0]]);
  if (n.squaredNorm() > 0.0) s.n = n.normalized();
  s.uv = Vec2(hit.triangle, 0.0);
  return s;
}

}  // namespace remesh6d
