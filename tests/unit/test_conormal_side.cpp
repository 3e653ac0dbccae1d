// ConormalSide: an open shell's border follows its own turning in the tangent
// plane. On a plane the normal never turns, so the border of a disk is sampled
// at L in 3D whatever its radius; measured with its conormal too, the chords of
// a circle of radius R come down to h s |db| = h s l / R <= 1.5 L.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "remesh/ConormalSide.hpp"

using namespace remesh6d;

namespace {

// The unit circle in the plane z = 0, t the angle.
class UnitCircle final : public Curve {
 public:
  CurvePoint closestPoint(const Vec3& p, const double*) const override {
    return evaluate(std::atan2(p.y(), p.x()));
  }
  CurvePoint evaluate(double t) const override {
    CurvePoint q;
    q.x = Vec3(std::cos(t), std::sin(t), 0.0);
    q.tangent = Vec3(-std::sin(t), std::cos(t), 0.0);
    q.t = t;
    return q;
  }
  double firstParameter() const override { return 0.0; }
  double lastParameter() const override { return kPi; }
};

class PlaneSide final : public CurveSide {
 public:
  Vec3 normalAt(const CurvePoint&) const override { return Vec3::UnitZ(); }
};

// Largest chord and largest distance of a chord's midpoint to the circle.
struct Chords {
  double longest = 0.0, sagitta = 0.0;
  std::size_t count = 0;
};

Chords chordsOf(const std::vector<CurveNode>& nodes) {
  Chords c;
  c.count = nodes.size() - 1;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    c.longest = std::max(c.longest, (nodes[i + 1].x - nodes[i].x).norm());
    c.sagitta = std::max(c.sagitta, 1.0 - (0.5 * (nodes[i].x + nodes[i + 1].x)).norm());
  }
  return c;
}

std::vector<CurveNode> halfCircle(const UnitCircle& circle) {
  std::vector<CurveNode> nodes;
  for (double t : {0.0, 0.5 * kPi, kPi}) nodes.push_back(CurveNode{circle.evaluate(t).x, t});
  return nodes;
}

}  // namespace

TEST_CASE("conormal side: a border curve on a plane follows its turning, not just L") {
  const UnitCircle circle;
  const PlaneSide plane;
  const ConormalSide wall(plane);
  RemeshOptions o;
  o.targetLength = 0.1;
  o.scale = 10.0;  // h s = 10: a radian of turning is 100 L

  const Chords alone = chordsOf(resampleCurve(circle, {&plane}, halfCircle(circle), o));
  const Chords bordered = chordsOf(resampleCurve(circle, {&plane, &wall}, halfCircle(circle), o));

  // Alone the plane's normal sees nothing: chords near L, sagitta l^2 / 8.
  CHECK(alone.longest > 0.5 * o.targetLength);
  // With the wall: 6D length sqrt(l^2 + (h s l)^2) <= 1.5 L, so l <= 1.5 L / sqrt(101).
  const double bound = 1.5 * o.targetLength / std::sqrt(1.0 + o.scale * o.scale);
  CHECK(bordered.longest <= bound * (1.0 + 1e-9));
  CHECK(bordered.sagitta <= bound * bound / 8.0 * (1.0 + 1e-6));
  CHECK(bordered.sagitta < alone.sagitta / 50.0);
  CHECK(bordered.count > 5 * alone.count);
}

TEST_CASE("conormal side: the conormal is t x n, zero where the side has no normal") {
  const UnitCircle circle;
  const PlaneSide plane;
  const ConormalSide wall(plane);
  const CurvePoint p = circle.evaluate(0.0);  // (1, 0, 0), tangent +y
  CHECK((wall.normalAt(p) - Vec3(1, 0, 0)).norm() < 1e-15);

  class NoNormal final : public CurveSide {
   public:
    Vec3 normalAt(const CurvePoint&) const override { return Vec3::Zero(); }
  } apex;
  CHECK(ConormalSide(apex).normalAt(p).norm() == 0.0);
}
