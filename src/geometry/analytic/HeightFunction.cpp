#include "geometry/analytic/HeightFunction.hpp"

#include <cmath>

#include "geometry/analytic/Angles.hpp"

namespace remesh6d {
namespace {

struct TanhJet {
  double t, d1, d2;  // tanh, tanh', tanh''
};

// From one expm1: exact to rounding on the plateaus (where 1 - tanh^2 would cancel)
// and near 0 (where exp would).
inline TanhJet tanhJet(double s) {
  const double em = std::expm1(-2.0 * std::abs(s));  // e - 1, e = exp(-2|s|)
  const double t = -em / (2.0 + em);
  const double d1 = 4.0 * (1.0 + em) / ((2.0 + em) * (2.0 + em));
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
