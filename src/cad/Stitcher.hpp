// Writes the remeshed model back on the Gmsh entities it came from (points,
// curves with t, surfaces with uv), so entity tags and physical groups survive.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "cad/CadModelData.hpp"
#include "cad/CurveTargets.hpp"

namespace remesh6d {

// One remeshed patch, in plain data: interior nodes and triangles whose corners
// are either curve/point nodes (by position, resolved by the stitcher) or
// interior nodes.
struct StitchPatch {
  int tag = 0;
  std::vector<Vec3> interiorX;
  std::vector<Vec2> interiorUV;
  // corner >= 0: interior node index; corner < 0: -(k + 1), k into boundaryX.
  std::vector<std::array<long, 3>> triangles;
  std::vector<Vec3> boundaryX;
  std::vector<double> faceValues;  // one per triangle
};

struct StitchResult {
  long nodes = 0;
  long unresolved = 0;  // boundary corners matching no curve node (should be 0)
};

// Clears the mesh of the current model and writes points, curves (`targets`)
// and patches back. Node and element tags are assigned in entity order.
StitchResult stitch(const CadModelData& model, const CurveTargets& targets,
                    const std::vector<StitchPatch>& patches);

// The patches' per-triangle values (faceValues) on the triangles the current
// model has, found by their corners' positions: element tags in the model's
// surface order and their values. Gmsh's generate(3) renumbers the surface's
// nodes and elements (cube_cylinder.step: 828 of 838 triangles change tag), so
// the tags the write-back gave are no guide after it. A triangle that matches
// none gets NaN.
struct TriangleValues {
  std::vector<std::size_t> tags;
  std::vector<double> values;
};
TriangleValues valuesOnModelTriangles(const std::vector<StitchPatch>& patches);

}  // namespace remesh6d
