// After the patch stage: where a curve meets a finer one at a CAD point (a
// wedge between a curve that its other side samples finely and a coarse one,
// block.stp's plane 411: 0.25 against 0.04), the triangles at the corner are
// needles whose long side is a locked curve edge, which no patch operation
// shortens. The curve stage's floor (L / 8) stops its grading short of such
// spacings. The repair splits those curve edges on their curves and remeshes
// the patches along them again, round after round.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "cad/CadModelData.hpp"
#include "cad/CornerRepairCounts.hpp"
#include "cad/PatchStage.hpp"

namespace remesh6d {

// Rounds of the repair: each halves the curve edges it finds, and the new
// nodes can make needles at the far corners of the patches along the curve.
// On block.stp (default options) 856 curve edges are split in 8 rounds, and
// one more round is undone (measured, `-v 1`).
inline constexpr int kCornerRepairRounds = 8;

// Splits, on patches below the quality asked, the curve edges that
// PatchJob::needleCurveEdges finds, and calls `rerun` (conform, then remesh)
// on every patch along a split curve. A round that folds a patch (more
// inverted triangles or more crossing pairs than before it), that changes a
// curve no one split, or that throws is undone (meshes, targets, `stats` and
// `kept` restored), and that patch's curves are split no more. At most
// kCornerRepairRounds rounds kept and as many undone. Deterministic whatever
// `threads`.
CornerRepairCounts repairCornerNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun);

// At narrow CAD corners (cusps, wedges; PatchJob::narrowCornerNodes) of the
// patches below the quality asked, takes the first curve node off both curves
// (within the curve stage's 1.5 L), so that the
// excused corner triangle spans the needles beside it, and remeshes the
// patches along them again. A round is kept only when those patches have, in
// all, fewer triangles below theta_min / 2 outside narrow corners, none of
// them more, and no new folds; otherwise undone as in repairCornerNeedles
// (same rounds, same counts; `splits` counts the nodes taken off).
CornerRepairCounts widenNarrowCorners(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun);

// After the curve node slides, on the patches below the quality asked: halves
// the curve edges that PatchJob::strandedNeedleEdges finds (needles across a
// strip narrower than its curve edges, every corner on a curve). `rerun` puts
// the new nodes into every patch along the split curves (CadRemesher: the
// strip flipped, the others remeshed); the curve node slides then run on the
// split curves. The verdicts are per group of patches joined by the curves
// split in a round: a group is kept when it has, in all, fewer triangles below
// theta_min / 2, no new folds, and no patch with more of them unless that
// patch stays at the quality asked; otherwise undone as in
// repairCornerNeedles. At most kCornerRepairRounds rounds kept, twice as many
// in all. Deterministic whatever `threads`.
CornerRepairCounts splitStrandedNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun);

}  // namespace remesh6d
