#include "remesh/GradedSizes.hpp"

#include <algorithm>

namespace remesh6d {

double GradedSizes::sizeAt(const Vec3& x, const Vec3& n, double upper) const {
  double best = upper;
  for (const Source& s : sources_) {
    // The 3D distance is a lower bound of the 6D one: most sources stop here.
    if (s.size + kSizeGradation * (s.x - x).norm() >= best) continue;
    best = std::min(best, s.size + kSizeGradation * metric_.length(s.x, s.n, x, n));
  }
  return best;
}

}  // namespace remesh6d
