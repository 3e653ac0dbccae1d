// Angle helpers shared by the periodic analytic patches.
#pragma once

#include <cmath>

#include "geometry/Vec.hpp"

namespace remesh6d {

constexpr double kTwoPi = 2.0 * kPi;

// Representative of `a` in (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, kTwoPi);
  return a <= -kPi ? a + kTwoPi : a;
}

// Fraction w of the way from angle a to angle b along the shorter arc, so that a
// blend across the seam does not sweep the whole circle.
inline double blendAngle(double a, double b, double w) {
  return a + w * wrapAngle(b - a);
}

}  // namespace remesh6d
