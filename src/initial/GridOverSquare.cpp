#include <algorithm>

#include "initial/InitialMesh.hpp"

namespace remesh6d {

// Every quad is cut along the same diagonal, from (i, j) to (i + 1, j + 1): a
// predictable layout that tests can index, and the remesher reshapes it anyway.
TriangleSoup gridOverSquare(const std::function<double(double, double)>& height, int n) {
  n = std::max(n, 1);
  TriangleSoup soup;
  soup.points.reserve(static_cast<size_t>(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -1.0 + 2.0 * i / n;
      const double y = -1.0 + 2.0 * j / n;
      soup.points.emplace_back(x, y, height(x, y));
    }
  soup.triangles.reserve(static_cast<size_t>(2) * n * n);
  auto index = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = index(i, j), b = index(i + 1, j);
      const int c = index(i + 1, j + 1), d = index(i, j + 1);
      soup.triangles.push_back({a, b, c});
      soup.triangles.push_back({a, c, d});
    }
  return soup;
}

}  // namespace remesh6d
