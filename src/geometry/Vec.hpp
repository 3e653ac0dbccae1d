// Small vector types shared by every module (Eigen fixed-size, no heap).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace remesh6d {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

struct BoundingBox {
  Vec3 min = Vec3::Constant(1e300);
  Vec3 max = Vec3::Constant(-1e300);

  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  Vec3 size() const { return max - min; }
  // h of Section 4.1: (dx + dy + dz) / 3, the scale that makes s dimensionless.
  double meanDimension() const { return size().sum() / 3.0; }
  double diagonal() const { return size().norm(); }
};

}  // namespace remesh6d
