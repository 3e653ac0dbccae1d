// The whole method on one analytic model: initial mesh -> curve stage -> patch
// stage. No Gmsh here: this is what the core's tests and benchmarks run.
#pragma once

#include <string>

#include "geometry/analytic/AnalyticModel.hpp"
#include "mesh/TriMesh.hpp"
#include "remesh/RemeshOptions.hpp"
#include "remesh/RemeshStats.hpp"

namespace remesh6d {

enum class InitialMeshKind { Automatic, MarchingTetrahedra, Grid, Octahedron };

// Parses "auto", "marching", "grid", "octahedron"; throws std::invalid_argument.
InitialMeshKind parseInitialMeshKind(const std::string& name);

struct AnalyticRunOptions {
  RemeshOptions remesh;      // targetLength may be 0 when targetTriangles is set
  long targetTriangles = 0;  // > 0: choose L from the initial mesh's 6D area
  InitialMeshKind initial = InitialMeshKind::Automatic;
  int initialResolution = 0;  // grid cells per axis; 0 picks the default
};

struct AnalyticRunResult {
  TriMesh mesh;
  RemeshOptions used;  // with L and h filled in
  RemeshStats stats;
  long initialTriangles = 0;
  double initialArea6 = 0.0;
  double initialSeconds = 0.0;
  double curveSeconds = 0.0;
};

// The crude start: marching tetrahedra (closed surfaces; default 10 cells per
// axis), a grid (graph surfaces; default 64 x 64 quads, which just resolves the
// tanh fronts of f3 and f4: 32 x 32 does not) or an octahedron, with every
// vertex projected onto the surface.
TriMesh makeInitialMesh(const AnalyticModel& model, InitialMeshKind kind, int resolution);

// 6D area of a mesh: the sum of its lifted triangles' areas.
double area6(const TriMesh& mesh, double normalWeight);

// L such that a mesh of equilateral 6D triangles of side L covers area A6 with
// about n triangles: n = A6 / (sqrt(3)/4 L^2).
double lengthForTriangleCount(double area6, long n);

AnalyticRunResult remeshAnalytic(const AnalyticModel& model, const AnalyticRunOptions& options);

}  // namespace remesh6d
