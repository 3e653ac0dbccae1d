// Graph patches z = f(x, y) over the square [-1, 1]^2 (the paper's f2, f3, f4) and
// their four border curves.
#pragma once

#include <memory>
#include <vector>

#include "geometry/Surface.hpp"
#include "geometry/analytic/HeightFunction.hpp"

namespace remesh6d {

// uv = (x, y); normal (-fx, -fy, 1) / |.|, towards +z. The patch is trimmed to the
// square, so the closest point may lie on its border.
class GraphSurface : public Surface {
 public:
  explicit GraphSurface(std::shared_ptr<const HeightFunction> f);

  SurfacePoint closestPoint(const Vec3& p, const Vec2* hint) const override;
  BoundingBox boundingBox() const override { return box_; }

  SurfacePoint evaluate(const Vec2& uv) const;
  // A local optimum closer than this is the global one (see the .cpp).
  double acceptRadius() const { return acceptRadius_; }

 private:
  SurfacePoint localSolve(const Vec3& p, const Vec2& start, double* dist2) const;
  // Improves `best` (at squared distance *bestD2 from p) by Newton from the best
  // sampled local minima in the blocks that may hold a closer point.
  void globalSolve(const Vec3& p, SurfacePoint* best, double* bestD2) const;

  std::shared_ptr<const HeightFunction> f_;
  std::vector<double> gridHeights_;  // kGrid x kGrid samples, row-major in y
  // Per block of the grid: a sure range of the height over the block (not just over
  // its samples), to skip the blocks farther from p than the best point so far.
  std::vector<double> blockZmin_, blockZmax_;
  double acceptRadius_ = 0.0;
  BoundingBox box_;
};

// The border of the square through mid, running along the unit axis dir:
// (mid + t dir, f(mid + t dir)), t in [-1, 1].
class GraphBorderCurve : public Curve {
 public:
  GraphBorderCurve(std::shared_ptr<const HeightFunction> f, const Vec2& mid, const Vec2& dir);

  CurvePoint closestPoint(const Vec3& p, const double* hint) const override;
  CurvePoint evaluate(double t) const override;
  double firstParameter() const override { return -1.0; }
  double lastParameter() const override { return 1.0; }

  double acceptRadius() const { return acceptRadius_; }

 private:
  CurvePoint localSolve(const Vec3& p, double start, double* dist2) const;

  std::shared_ptr<const HeightFunction> f_;
  Vec2 mid_, dir_;
  std::vector<double> samples_;  // heights at kCurveSamples evenly spaced t
  double acceptRadius_ = 0.0;
};

// The four border curves in the order of AnalyticModel (y = -1, x = 1, y = 1,
// x = -1), counter-clockwise seen from +z; curve k starts at corner k.
std::vector<std::unique_ptr<Curve>> makeGraphBorderCurves(
    const std::shared_ptr<const HeightFunction>& f);

}  // namespace remesh6d
