// The border of an open shell: a curve with its patch on one side only.
#pragma once

#include "remesh/CurveStage.hpp"

namespace remesh6d {

// A border curve measured with its conormal b = t x n, as if a wall stood on it.
// The patch's normal makes the curve stage follow the surface's bend across the
// curve; the conormal turns with the curve's bend inside the tangent plane, which
// no patch normal sees. Where a second face meets the curve it is that face's
// normal that sees it; on a border nothing does, and its chords would cut
// corners off the face: capot.brep's open border, 19.7-long chords 0.28 off the
// face with the mesh 0.05 from it everywhere else. With b the curve follows its
// own turning by the rule the patches use for the surface's: h s |db| <= L.
class ConormalSide final : public CurveSide {
 public:
  explicit ConormalSide(const CurveSide& patchSide) : patchSide_(patchSide) {}

  // Zero (Metric6D's conical point, lifted along each edge) where the patch
  // side has no normal or the curve no tangent.
  Vec3 normalAt(const CurvePoint& p) const override {
    const Vec3 b = p.tangent.cross(patchSide_.normalAt(p));
    const double length = b.norm();
    return length > 0.0 ? Vec3(b / length) : Vec3::Zero();
  }

 private:
  const CurveSide& patchSide_;
};

}  // namespace remesh6d
