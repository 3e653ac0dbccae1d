// The resampled nodes of every curve, as the curve stage hands them to the patch
// stage, the corner repair and the stitcher.
#pragma once

#include <map>
#include <vector>

#include "remesh/CurveStage.hpp"

namespace remesh6d {

// Resampled nodes of every curve, by curve tag (ends: the CAD points).
using CurveTargets = std::map<int, std::vector<CurveNode>>;

}  // namespace remesh6d
