// How wide a CAD patch is between its boundary curves, seen from a point of one
// of them: the local target of the curve stage on thin faces (a strip of a
// fridge's door, a band of height 3 around a cylinder of radius 7.5), where
// curve edges of length L leave the patch only needles.
#pragma once

#include <vector>

#include "cad/CadModelData.hpp"
#include "cad/GmshSurface.hpp"
#include "metric/Metric6D.hpp"

namespace remesh6d {

class PatchClearance {
 public:
  // Samples every boundary curve of `patch` (positions on the curve, normals of
  // the patch at their projections from the blended uv of the initial curve
  // nodes around them). `weight` is h s.
  PatchClearance(const CadPatch& patch, const CadModelData& model, const GmshSurface& surface,
                 double weight);

  // 6D distance from x (with the patch normal n) to the nearest boundary curve
  // of the patch that neither is `curveTag` nor shares a CAD point with it;
  // infinite when there is none.
  double distance(int curveTag, const Vec3& x, const Vec3& n) const;

  // The samples of every boundary curve with their clearance, and the curve's
  // 6D length along the samples: what the triangle count estimate needs.
  struct Sample {
    int curve = 0, index = 0;  // curve tag, sample number along it (same t on every patch)
    Vec3 x = Vec3::Zero(), n = Vec3::Zero();
    double clearance = 0.0, curveLength = 0.0;
    double step = 0.0;  // 6D length to the next sample of the curve (0 at its end)
  };
  std::vector<Sample> samples() const;

 private:
  struct Polyline {
    int tag = 0, begin = -1, end = -1;
    std::vector<Vec3> x, n;
    BoundingBox box;
  };
  const Polyline* find(int tag) const;

  std::vector<Polyline> curves_;
  Metric6D metric_;
};

}  // namespace remesh6d
