// Closest point on a triangle soup: an AABB tree over the triangles (median split,
// exact point-triangle distance, pruning by the best distance so far). The judge
// measures the surface-to-mesh distance with it, and a mesh can serve as the
// reference surface of another mesh through TriangleMeshSurface.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "geometry/Surface.hpp"
#include "initial/TriangleSoup.hpp"

namespace remesh6d {

// Closest point of triangle abc to p, with its barycentric coordinates (w.r.t.
// a, b, c). Exact for any triangle, degenerate ones included (Ericson's
// region test, which never divides by a vanishing area).
struct TrianglePoint {
  Vec3 x = Vec3::Zero();
  Vec3 barycentric = Vec3(1.0, 0.0, 0.0);
};
TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class TriangleTree {
 public:
  struct Hit {
    int triangle = -1;  // -1: no triangle within the bound (or an empty tree)
    Vec3 x = Vec3::Zero();
    Vec3 barycentric = Vec3::Zero();
    double squaredDistance = std::numeric_limits<double>::infinity();
  };

  // Keeps references to `points` and `triangles`: they must outlive the tree.
  TriangleTree(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles);

  // Closest triangle point to p among those closer than sqrt(bound2).
  Hit closest(const Vec3& p, double bound2 = std::numeric_limits<double>::infinity()) const;

  // Every triangle whose box overlaps [lo, hi] goes to `out` (cleared first).
  void overlapping(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const;

  BoundingBox box() const;
  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    Vec3 min, max;
    int first = 0, count = 0;  // leaf: range in order_; inner: count = 0
    int left = -1, right = -1;
  };
  int build(int first, int count, std::vector<Vec3>& centroids);
  static double boxDistance2(const Node& n, const Vec3& p);

  const std::vector<Vec3>& points_;
  const std::vector<std::array<int, 3>>& triangles_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// A triangle soup as a Surface: closest point on the mesh, with the normal of the
// triangle it lies on (uv = the triangle index and 0, no use as a hint). Lets a
// fine mesh be the reference of another, and a mesh the reference of itself.
class TriangleMeshSurface : public Surface {
 public:
  explicit TriangleMeshSurface(TriangleSoup soup);
  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  BoundingBox boundingBox() const override { return box_; }
  const TriangleSoup& soup() const { return soup_; }

 private:
  TriangleSoup soup_;
  TriangleTree tree_;
  BoundingBox box_;
};

}  // namespace remesh6d
