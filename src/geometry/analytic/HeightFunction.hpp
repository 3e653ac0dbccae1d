// Heights z = f(x, y) of the paper's graph surfaces, with exact derivatives.
#pragma once

#include <memory>
#include <string>

namespace remesh6d {

struct HeightJet {
  double f = 0.0;
  double fx = 0.0, fy = 0.0;
  double fxx = 0.0, fxy = 0.0, fyy = 0.0;
};

class HeightFunction {
 public:
  virtual ~HeightFunction() = default;
  virtual HeightJet jet(double x, double y) const = 0;
  virtual double value(double x, double y) const { return jet(x, y).f; }
};

// "f2": sin(pi x) sin(pi y); "f3": tanh(20x) - tanh(20(x-y) - 10);
// "f4": tanh(20y) - tanh(20(x-y) - 10). Null for any other name.
std::shared_ptr<const HeightFunction> makeHeightFunction(const std::string& name);

}  // namespace remesh6d
