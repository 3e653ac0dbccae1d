#include "judge/AnalyticReference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/analytic/Ellipsoid.hpp"
#include "geometry/analytic/GraphSurface.hpp"
#include "geometry/analytic/Sphere.hpp"
#include "geometry/analytic/Torus.hpp"
#include "metric/Metric6D.hpp"

namespace remesh6d {

std::vector<WeightedPoint> sampleParametric(const std::function<Vec3(const Vec2&)>& eval,
                                            const Vec2& uvMin, const Vec2& uvMax,
                                            std::size_t count) {
  constexpr int kBase = 48;
  const Vec2 cell = (uvMax - uvMin) / kBase;
  std::vector<Vec3> corner((kBase + 1) * (kBase + 1));
  auto at = [&](int i, int j) -> Vec3& { return corner[j * (kBase + 1) + i]; };
  for (int j = 0; j <= kBase; ++j)
    for (int i = 0; i <= kBase; ++i) at(i, j) = eval(uvMin + Vec2(i * cell[0], j * cell[1]));
  // Area of a (near planar) quad = half the norm of its diagonals' cross product.
  double area = 0.0;
  for (int j = 0; j < kBase; ++j)
    for (int i = 0; i < kBase; ++i)
      area += 0.5 * (at(i + 1, j + 1) - at(i, j)).cross(at(i, j + 1) - at(i + 1, j)).norm();
  std::vector<WeightedPoint> out;
  if (!(area > 0.0) || count == 0) return out;
  // 3D side lengths of every cell along u and v (the longer of its two sides).
  std::vector<Vec2> sides(kBase * kBase);
  for (int j = 0; j < kBase; ++j)
    for (int i = 0; i < kBase; ++i)
      sides[j * kBase + i] = Vec2(
          std::max((at(i + 1, j) - at(i, j)).norm(), (at(i + 1, j + 1) - at(i, j + 1)).norm()),
          std::max((at(i, j + 1) - at(i, j)).norm(), (at(i + 1, j + 1) - at(i + 1, j)).norm()));
  auto divisions = [](double length, double spacing) {
    return std::clamp(static_cast<int>(std::ceil(length / spacing)), 1, 4096);
  };
  // Cells crossed obliquely by a wall (f3's x - y = 0.5) are long along both u and
  // v for a small area, so area / spacing^2 undercounts the samples the side
  // lengths ask for: widen the spacing until the total is near the request.
  double spacing = std::sqrt(area / static_cast<double>(count));
  for (int pass = 0; pass < 8; ++pass) {
    double total = 0.0;
    for (const Vec2& l : sides)
      total += double(divisions(l[0], spacing)) * divisions(l[1], spacing);
    if (total <= 1.25 * static_cast<double>(count)) break;
    spacing *= std::sqrt(total / static_cast<double>(count));
  }
  out.reserve(count + count / 2);
  std::vector<Vec3> sub;
  for (int j = 0; j < kBase; ++j)
    for (int i = 0; i < kBase; ++i) {
      const int nu = divisions(sides[j * kBase + i][0], spacing);
      const int nv = divisions(sides[j * kBase + i][1], spacing);
      const Vec2 o = uvMin + Vec2(i * cell[0], j * cell[1]);
      const Vec2 d(cell[0] / nu, cell[1] / nv);
      sub.resize(static_cast<std::size_t>((nu + 1) * (nv + 1)));
      for (int b = 0; b <= nv; ++b)
        for (int a = 0; a <= nu; ++a) sub[b * (nu + 1) + a] = eval(o + Vec2(a * d[0], b * d[1]));
      for (int b = 0; b < nv; ++b)
        for (int a = 0; a < nu; ++a) {
          const Vec3& p00 = sub[b * (nu + 1) + a];
          const Vec3& p10 = sub[b * (nu + 1) + a + 1];
          const Vec3& p01 = sub[(b + 1) * (nu + 1) + a];
          const Vec3& p11 = sub[(b + 1) * (nu + 1) + a + 1];
          out.push_back({eval(o + Vec2((a + 0.5) * d[0], (b + 0.5) * d[1])),
                         0.5 * (p11 - p00).cross(p01 - p10).norm()});
        }
    }
  return out;
}

JudgeReference makeAnalyticReference(const AnalyticModel& model) {
  JudgeReference r;
  r.name = "surface " + model.name;
  r.surface = model.surface.get();
  if (!r.surface) throw std::invalid_argument("analytic model '" + model.name + "' has no surface");
  r.box = r.surface->boundingBox();
  r.parameterHints = true;
  const Surface* s = r.surface;
  // uv ranges of each parametrization (see their headers): (azimuth, polar angle)
  // for the sphere and the ellipsoid, (phi, theta) for the torus, (x, y) for graphs.
  if (auto sphere = dynamic_cast<const Sphere*>(s)) {
    r.sample = [sphere](std::size_t n) {
      return sampleParametric([sphere](const Vec2& uv) { return sphere->evaluate(uv).x; },
                              Vec2(-kPi, 0.0), Vec2(kPi, kPi), n);
    };
  } else if (auto ellipsoid = dynamic_cast<const Ellipsoid*>(s)) {
    r.sample = [ellipsoid](std::size_t n) {
      return sampleParametric([ellipsoid](const Vec2& uv) { return ellipsoid->evaluate(uv).x; },
                              Vec2(-kPi, 0.0), Vec2(kPi, kPi), n);
    };
  } else if (auto torus = dynamic_cast<const Torus*>(s)) {
    r.sample = [torus](std::size_t n) {
      return sampleParametric([torus](const Vec2& uv) { return torus->evaluate(uv).x; },
                              Vec2(0.0, 0.0), Vec2(2 * kPi, 2 * kPi), n);
    };
  } else if (auto graph = dynamic_cast<const GraphSurface*>(s)) {
    r.sample = [graph](std::size_t n) {
      return sampleParametric([graph](const Vec2& uv) { return graph->evaluate(uv).x; },
                              Vec2(-1.0, -1.0), Vec2(1.0, 1.0), n);
    };
  } else {
    throw std::invalid_argument("analytic model '" + model.name + "': no sampler for its surface");
  }
  return r;
}

}  // namespace remesh6d
