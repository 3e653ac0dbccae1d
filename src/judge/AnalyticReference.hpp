// The analytic models as judge references: exact closest points (the models'
// own projections) and dense, area-uniform samples from their parametrizations.
#pragma once

#include <functional>

#include "geometry/analytic/AnalyticModel.hpp"
#include "judge/MeshJudge.hpp"

namespace remesh6d {

// About `count` points of the parametric surface eval over the uv rectangle, at a
// near-uniform 3D spacing: each cell of a base grid is cut into sub-cells along u
// and v in proportion to its 3D side lengths, so steep walls (f3, f4) and
// degenerate rows (poles) get the density their area asks for. Each point is a
// sub-cell centre weighted by the sub-cell's area.
std::vector<WeightedPoint> sampleParametric(const std::function<Vec3(const Vec2&)>& eval,
                                            const Vec2& uvMin, const Vec2& uvMax,
                                            std::size_t count);

// The reference of an analytic model; keeps a pointer to model.surface, so the
// model must outlive it. Throws std::invalid_argument for a surface type it has
// no sampler for.
JudgeReference makeAnalyticReference(const AnalyticModel& model);

}  // namespace remesh6d
