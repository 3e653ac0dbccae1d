// The L of --target-triangles: TriangleEstimate fed with every patch's initial
// triangles (their 6D areas, with the patch's normals) and its curves' samples
// (PatchClearance), each curve spaced as its narrowest and its 6D-longest side
// need.
#pragma once

#include <memory>
#include <vector>

#include "cad/PatchClearance.hpp"
#include "cad/PatchStage.hpp"
#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

// `used` gives h s and the floor; the result is the L whose foreseen count is
// about `targetTriangles`.
double targetLengthForCount(const std::vector<std::unique_ptr<PatchJob>>& jobs,
                            const std::vector<std::unique_ptr<PatchClearance>>& clearances,
                            const RemeshOptions& used, long targetTriangles, int threads);

}  // namespace remesh6d
