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
  std::vector<std::size_t> triangleTags;  // element tags of all triangles, patch order
  std::vector<double> triangleValues;
  long nodes = 0;
  long unresolved = 0;  // boundary corners matching no curve node (should be 0)
};

// Clears the mesh of the current model and writes points, curves (`targets`)
// and patches back. Node and element tags are assigned in entity order.
StitchResult stitch(const CadModelData& model, const CurveTargets& targets,
                    const std::vector<StitchPatch>& patches);

}  // namespace remesh6d
