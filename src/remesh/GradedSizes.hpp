// A size field given by sources: the size at x is the least, over sources y,
// of size(y) + kSizeGradation |Phi(x) - Phi(y)| (6D distance), capped by an
// upper bound. The curve stage grades a patch's boundary curves by it from the
// short curve edges of that patch (a long curve edge beside a hole sampled 10x
// finer makes needles that no patch operation can remove: the edge is locked),
// and TriangleEstimate foresees the patch stage's grading with it. Straight-line
// 6D distances are shorter than the ones across the patch: the sizes are at
// most those SizeField grades along the patch's edges.
#pragma once

#include <vector>

#include "geometry/Vec.hpp"
#include "metric/Metric6D.hpp"

namespace remesh6d {

// SizeField's gradation, as MMG's hgrad or Gmsh's boundary extension: sizes
// grow by this much per unit of 6D distance from a finer zone.
inline constexpr double kSizeGradation = 0.3;

class GradedSizes {
 public:
  explicit GradedSizes(double normalWeight) : metric_(normalWeight) {}

  void add(const Vec3& x, const Vec3& n, double size) { sources_.push_back(Source{x, n, size}); }
  bool empty() const { return sources_.empty(); }
  std::size_t size() const { return sources_.size(); }

  // The graded size at x (normal n), at most `upper`.
  double sizeAt(const Vec3& x, const Vec3& n, double upper) const;

 private:
  struct Source {
    Vec3 x, n;
    double size;
  };
  std::vector<Source> sources_;
  Metric6D metric_;
};

}  // namespace remesh6d
