// Between the two passes of the curve stage: per patch, the graded sizes its
// boundary curves set (GradedSizes), from the curve edges of the first pass
// that are shorter than L / 2 with that patch's normals, the rule by which
// SizeField grades the patch. The second pass samples each curve no coarser
// than these sizes, so that a curve and the patch interior beside it agree.
#pragma once

#include <map>
#include <vector>

#include "cad/CadModelData.hpp"
#include "cad/PatchStage.hpp"
#include "remesh/CurveStage.hpp"
#include "remesh/GradedSizes.hpp"

namespace remesh6d {

// `resampled[i]`: the first pass's nodes of model.curves[i] (empty when it has
// none). Keyed by surface tag.
std::map<int, GradedSizes> curveGrading(const CadModelData& model,
                                        const std::map<int, const PatchJob*>& jobs,
                                        const std::vector<std::vector<CurveNode>>& resampled,
                                        const RemeshOptions& options, int threads);

}  // namespace remesh6d
