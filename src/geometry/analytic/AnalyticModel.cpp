#include "geometry/analytic/AnalyticModel.hpp"

#include <stdexcept>

#include "geometry/analytic/Ellipsoid.hpp"
#include "geometry/analytic/GraphSurface.hpp"
#include "geometry/analytic/HeightFunction.hpp"
#include "geometry/analytic/Sphere.hpp"
#include "geometry/analytic/Torus.hpp"

namespace remesh6d {
namespace {

// Closed surfaces share the implicit function with the patch, kept alive by the
// std::function so that it outlives a moved-from model.
template <class S>
void setClosed(AnalyticModel& m, std::shared_ptr<const S> shape) {
  m.closed = true;
  m.implicit = [shape](const Vec3& p) { return shape->implicit(p); };
  m.surface = std::make_unique<S>(*shape);
}

}  // namespace

const std::vector<std::string>& analyticModelNames() {
  static const std::vector<std::string> names = {"f1", "f2", "f3", "f4", "sphere", "torus"};
  return names;
}

AnalyticModel makeAnalyticModel(const std::string& name) {
  AnalyticModel m;
  m.name = name;
  if (name == "f1") {
    setClosed(m, std::make_shared<const Ellipsoid>(0.8, 0.4));
  } else if (name == "sphere") {
    setClosed(m, std::make_shared<const Sphere>(1.0));
  } else if (name == "torus") {
    setClosed(m, std::make_shared<const Torus>(1.0, 0.3));
  } else if (auto f = makeHeightFunction(name)) {
    m.closed = false;
    m.height = [f](double x, double y) { return f->value(x, y); };
    m.surface = std::make_unique<GraphSurface>(f);
    m.curves = makeGraphBorderCurves(f);
    for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
      m.corners.emplace_back(c[0], c[1], f->value(c[0], c[1]));
  } else {
    std::string expected;
    for (const std::string& n : analyticModelNames())
      expected += (expected.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown surface '" + name + "' (expected one of " + expected +
                                ")");
  }
  return m;
}

}  // namespace remesh6d
