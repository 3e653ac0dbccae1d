// Foresees how many triangles the curve and patch stages make at a given L, so
// that --target-triangles can choose L: the 6D area of each patch over the area
// of an equilateral triangle of the local target. The target is L, except near
// curves that the curve stage samples finer (twice a thin patch's clearance, not
// below the floor L / 8; a CAD curve shorter than its spacing is one short
// edge) and graded away from them as SizeField grades (kSizeGradation per unit of
// 6D distance). Without it, block.stp (533 faces, many of them thin) gave 152k
// triangles for 20k asked.
#pragma once

#include <vector>

#include "geometry/Vec.hpp"
#include "remesh/GradedSizes.hpp"
#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

class TriangleEstimate {
 public:
  // A sample of a boundary curve of the patch. The curve stage spaces a curve
  // by the longest 6D length over the patches sharing it and the narrowest
  // clearance: a plane next to a small cone sees the cone's spacing, 3D-short.
  struct Source {
    Vec3 x = Vec3::Zero(), n = Vec3::Zero();
    double clearance = 0.0;    // the narrowest over the patches sharing the curve
    double step = 0.0;         // 6D length to the next sample, with this patch's normals
    double longestStep = 0.0;  // the same, the longest over the patches sharing the curve
    double curveLength = 0.0;  // 6D length of the whole curve, the longest over them
  };
  struct Triangle {  // of Gmsh's initial mesh, with the patch normals
    Vec3 x[3], n[3];
    double area6 = 0.0;
  };
  struct Patch {
    std::vector<Triangle> triangles;
    std::vector<Source> sources;
  };

  // `options` gives h s, hmin and the floor of the curve stage's spacing
  // (RemeshOptions::sizeFloor, at the L to be tried).
  TriangleEstimate(std::vector<Patch> patches, const RemeshOptions& options);

  // Triangles expected at target length L: per patch, the area over the local
  // target, and at least one triangle on each curve edge (a strip narrower
  // than the floor has needles of the floor's length, whatever its area).
  double count(double targetLength) const;
  // The L at which count(L) is `triangles` (count falls as L grows), searched
  // up from `plain`, the L of the 6D area alone (count(plain) >= triangles).
  double targetLengthFor(double triangles, double plain) const;

 private:
  // `active`: the sources whose spacing is below L / 2 (SizeField's rule).
  double integrate(const GradedSizes& active, const Vec3 (&x)[3], const Vec3 (&n)[3], double area6,
                   double L, int depth) const;

  std::vector<Patch> patches_;
  RemeshOptions options_;
};

}  // namespace remesh6d
