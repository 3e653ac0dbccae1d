#include "geometry/analytic/HeightFunction.hpp"

#include <cmath>

#include "geometry/analytic/Angles.hpp"

namespace remesh6d {
namespace {

struct TanhJet {
  double t, d1, d2;  // tanh, tanh', tanh''
};

// From one exp (half the cost of expm1, which the projections feel): tanh' to
// rounding also on the plateaus, where 1 - tanh^2 would cancel (and 1 + expm1
// did: 6e-4 relative at |s| = 15). Near 0, 1 - e loses tanh's relative accuracy
// but not its absolute one (1.7e-16 at most, against a long double reference),
// which is all a height next to values of order 1 needs.
inline TanhJet tanhJet(double s) {
  const double e = std::exp(-2.0 * std::abs(s));
  const double t = (1.0 - e) / (1.0 + e);
  const double d1 = 4.0 * e / ((1.0 + e) * (1.0 + e));
  const double ts = std::signbit(s) ? -t : t;
  return {ts, d1, -2.0 * ts * d1};
}

class SinSin : public HeightFunction {
 public:
  HeightJet jet(double x, double y) const override {
    const double sx = std::sin(kPi * x), cx = std::cos(kPi * x);
    const double sy = std::sin(kPi * y), cy = std::cos(kPi * y);
    HeightJet h;
    h.f = sx * sy;
    h.fx = kPi * cx * sy;
    h.fy = kPi * sx * cy;
    h.fxx = -kPi * kPi * sx * sy;
    h.fxy = kPi * kPi * cx * cy;
    h.fyy = h.fxx;
    return h;
  }
  double value(double x, double y) const override { return std::sin(kPi * x) * std::sin(kPi * y); }
};

// tanh(20 w) - tanh(20 (x - y) - 10) with w = x (f3) or w = y (f4).
class TwoFronts : public HeightFunction {
 public:
  explicit TwoFronts(bool frontInY) : frontInY_(frontInY) {}
  HeightJet jet(double x, double y) const override {
    const TanhJet a = tanhJet(20.0 * (frontInY_ ? y : x));
    const TanhJet b = tanhJet(20.0 * (x - y) - 10.0);
    HeightJet h;
    h.f = a.t - b.t;
    // Second term: d/dx = -20 b', d/dy = +20 b'.
    h.fx = -20.0 * b.d1;
    h.fy = 20.0 * b.d1;
    h.fxx = -400.0 * b.d2;
    h.fxy = 400.0 * b.d2;
    h.fyy = -400.0 * b.d2;
    if (frontInY_) {
      h.fy += 20.0 * a.d1;
      h.fyy += 400.0 * a.d2;
    } else {
      h.fx += 20.0 * a.d1;
      h.fxx += 400.0 * a.d2;
    }
    return h;
  }
  double value(double x, double y) const override {
    return std::tanh(20.0 * (frontInY_ ? y : x)) - std::tanh(20.0 * (x - y) - 10.0);
  }

 private:
  bool frontInY_;
};

}  // namespace

std::shared_ptr<const HeightFunction> makeHeightFunction(const std::string& name) {
  if (name == "f2") return std::make_shared<SinSin>();
  if (name == "f3") return std::make_shared<TwoFronts>(false);
  if (name == "f4") return std::make_shared<TwoFronts>(true);
  return nullptr;
}

}  // namespace remesh6d
