// The parameters of the method (Sections 4.1-4.5), in one place.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/Vec.hpp"

namespace remesh6d {

struct GuardBox {
  Vec3 lo, hi;  // 3D, axis-aligned
};

// A ball within which no edge shorter than 2 minEdgeLength is split (3D).
struct CoarseBall {
  Vec3 center;
  double radius, minEdgeLength;
};

// The length band of the paper (Figs. 7 and 8), in units of an edge's local
// target: SAMPLING splits an edge longer than kLongEdge, OPTIMIZING collapses
// one shorter than kShortEdge; the curve stage resamples by the same band.
inline constexpr double kLongEdge = 1.5;
inline constexpr double kShortEdge = 0.5;

struct RemeshOptions {
  double targetLength = 0.0;        // L (L_min of the paper), a 6D length; must be > 0
  double anisotropy = 1.0;          // s >= 0; 0 gives a plain isotropic remesher
  double scale = 1.0;               // h: mean bounding-box dimension of the whole model
  double minAngleDeg = 30.0;        // theta_min; theta_max = 180 - 2 theta_min
  int outerIterations = 2;          // I of Fig. 8
  int collapseIterations = 2;       // J of Fig. 8
  int smoothIterations = 3;         // K of Fig. 8
  double inversionAngleDeg = 90.0;  // Section 4.1 inverted-face threshold
  // SAMPLING refuses a split whose new faces stand more than inversionAngleDeg
  // - splitGuardDeg off the surface normal (and worse than the face split). 0
  // is the paper's rule; the CAD patch stage retries a patch whose triangles
  // cross each other with a guard (PatchJob::remeshUncrossed): first only in boxes
  // around the crossings, then everywhere (an empty splitGuardBoxes).
  double splitGuardDeg = 0.0;
  std::vector<GuardBox> splitGuardBoxes;
  double relaxation = 0.5;  // smoothing step towards the barycentre
  // hmin (3D, as MMG's -hmin): edges shorter than 2 hmin are never split, so the
  // mesh stops refining at singular points (a cone's apex, a pole), where the
  // normal turns fully around within any distance and 6D lengths never shrink.
  double minEdgeLength = 0.0;
  // Where a larger hmin holds, for every patch and curve: around the CAD points
  // where a patch's parametrization folds (PatchJob::foldedCorners, gathered by
  // remeshCadFile).
  std::vector<CoarseBall> coarseBalls;
  double minEdgeLengthAt(const Vec3& x) const {
    double h = minEdgeLength;
    for (const CoarseBall& b : coarseBalls)
      if ((x - b.center).squaredNorm() <= b.radius * b.radius) h = std::max(h, b.minEdgeLength);
    return h;
  }
  // FLIPEDGES guard: at most this many flips per call per edge on its input stack
  // (plus a constant), since the paper leaves its termination unproven.
  int flipBudgetPerEdge = 8;

  double normalWeight() const { return scale * anisotropy; }  // h * s
  // cos(theta_min / 2): a triangle whose smallest 6D angle is below theta_min / 2
  // is bad (the quality asked counts them).
  double badAngleCosine() const { return std::cos(0.5 * minAngleDeg * kDegree); }
  // The smallest local target of the curve stage: L / 8 (as Gmsh's
  // Mesh.MeshSizeMin), never below hmin. Features narrower than that are
  // modelling details; following them costs triangles by the hundred thousand
  // (fridge_opened's hinges, block.stp).
  double sizeFloor() const {
    return targetLength / 8.0 > minEdgeLength ? targetLength / 8.0 : minEdgeLength;
  }
};

}  // namespace remesh6d
