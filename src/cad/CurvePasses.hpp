// The curve stage on a CAD model: every curve resampled once for all the patches
// along it (remesh/CurveStage.hpp, each side with its own normals and clearance),
// then once more with each patch's sizes graded from its short curve edges
// (cad/CurveGrading); nodes a hair apart are merged.
#pragma once

#include <map>

#include "cad/CadModelData.hpp"
#include "cad/CurveTargets.hpp"
#include "cad/PatchClearance.hpp"
#include "cad/PatchStage.hpp"
#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

CurveTargets resampleModelCurves(const CadModelData& model,
                                 const std::map<int, const PatchJob*>& jobByTag,
                                 const std::map<int, const PatchClearance*>& clearanceByTag,
                                 const RemeshOptions& used);

}  // namespace remesh6d
