// The analytic test surfaces of the paper (f1..f4) plus a sphere and a torus,
// with exact normals and exact closest-point projections.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "geometry/Surface.hpp"

namespace remesh6d {

// One analytic model: a single patch, and for the open graph surfaces its four
// border curves (feature curves) and four corners.
struct AnalyticModel {
  std::string name;  // "f1", "f2", "f3", "f4", "sphere", "torus"
  std::unique_ptr<Surface> surface;
  bool closed = false;
  // Closed surfaces: implicit function, negative inside, zero on the surface
  // (used by marching tetrahedra for the initial mesh).
  std::function<double(const Vec3&)> implicit;
  // Graph surfaces z = height(x, y) over [-1, 1]^2 (used for the initial grid).
  std::function<double(double, double)> height;
  // Border curves of the graph surfaces in the order y = -1, x = 1, y = 1, x = -1,
  // each running counter-clockwise seen from +z, and the corners
  // (-1,-1), (1,-1), (1,1), (-1,1) (with their z); empty for closed surfaces.
  std::vector<std::unique_ptr<Curve>> curves;
  std::vector<Vec3> corners;
};

// Throws std::invalid_argument naming `name` when it is not one of the above.
AnalyticModel makeAnalyticModel(const std::string& name);

// Names accepted by makeAnalyticModel, for --help and error messages.
const std::vector<std::string>& analyticModelNames();

}  // namespace remesh6d
