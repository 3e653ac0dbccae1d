// A CAD curve behind the core's Curve interface (Newton in t from the hint), and
// the CurveSide that gives one adjacent patch's normal along it.
#pragma once

#include <vector>

#include "cad/CadModelData.hpp"
#include "geometry/Surface.hpp"
#include "remesh/CurveStage.hpp"
#include "remesh/GradedSizes.hpp"

namespace remesh6d {

class PatchClearance;

class GmshCurve : public Curve {
 public:
  explicit GmshCurve(const CadCurve& curve);

  CurvePoint closestPoint(const Vec3& p, const double* hint) const override;
  CurvePoint evaluate(double t) const override;
  // The point at parameter t of curve `tag`, for a caller that needs no more
  // (the constructor copies the curve's initial chain and asks for its bounds).
  static Vec3 pointAt(int tag, double t);
  double firstParameter() const override { return t0_; }
  double lastParameter() const override { return t1_; }
  int tag() const { return tag_; }

 private:
  bool newton(const Vec3& p, double& t) const;

  int tag_;
  double t0_, t1_;
  std::vector<double> chainT_;
  std::vector<Vec3> chainX_;
};

// The normal of patch `surfaceTag` (times its orientation sign) at a curve point,
// through the curve's uv image on that patch (reparametrizeOnSurface), and the
// patch's width across from the curve when `clearance` is given.
class GmshCurveSide : public CurveSide {
 public:
  GmshCurveSide(int curveTag, int surfaceTag, int normalSign,
                const PatchClearance* clearance = nullptr, const GradedSizes* graded = nullptr);
  Vec3 normalAt(const CurvePoint& p) const override;
  double clearance(const Vec3& x, const Vec3& n) const override;
  double gradedSize(const Vec3& x, const Vec3& n, double upper) const override;

 private:
  int curve_, surface_, sign_;
  const PatchClearance* clearance_;
  const GradedSizes* graded_;
  double middle_;  // the curve's middle parameter: where a pole's limit is sought
};

}  // namespace remesh6d
