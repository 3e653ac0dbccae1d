// After the repairs: a triangle below theta_min / 2 whose three corners are
// curve nodes (across a strip or wedge narrower than its curve edges, crankarm's
// wedge strips) has nothing a patch operation may move. Its curve nodes may
// still slide along their curves, in every patch along them at once, so that
// the nodes of the strip's two sides stagger instead of facing each other.
#pragma once

#include <memory>
#include <set>
#include <vector>

#include "cad/CornerRepairCounts.hpp"
#include "cad/CurveTargets.hpp"
#include "cad/PatchStage.hpp"

namespace remesh6d {

// Each curve node of PatchJob::strandedCurveNodes walks along its curve (a
// compass search on t between its neighbours, every trial projected onto every
// patch along the curve from the node's (u, v) there). A step is kept when the
// faces around the node, in all those patches, have no more triangles below
// theta_min / 2, no smaller smallest 6D angle, and no face standing worse on
// its surface (the smallest cosine between a face's normal and the surface's),
// with the count or the angle strictly better; when no face comes within a few
// degrees of inverting; and when no curve edge at the node grows past the
// curve stage's bound (1.5 L, 6D, each patch's normals) unless it was longer
// already. Moves `targets` and the patches' chain vertices alike: the curve
// stays conforming. Rounds (FLIPEDGES on the patches moved in between) while a
// node moves. One node after the other, in the order of the curves and of
// their nodes: the same result whatever the thread count.
// With `curves`, only the nodes on those curves walk.
CurveSlideCounts slideCurveNodes(std::vector<std::unique_ptr<PatchJob>>& jobs,
                                 CurveTargets& targets, const RemeshOptions& options,
                                 const std::set<int>* curves = nullptr);

}  // namespace remesh6d
