// Where a patch's triangles below theta_min / 2 are: what keeps the patch below
// the quality asked (PatchJob::badTriangles).
#pragma once

namespace remesh6d {

// atSharpCorners: the triangle's smallest angle is at a CAD point between two
// curve edges of the patch, so the corner has that triangle alone, and the
// curves leave the point at less than theta_min / 2 (6D, PatchJob::cornerCosine):
// once the first curve edges are short, no sampling avoids it, and the quality
// asked does not count it (qualityReached). onCurves: its three corners are curve nodes
// (faces narrower than the curve stage's floor, cusps; an inner edge may still
// be flipped). inside: at least one free vertex.
struct BadTriangles {
  long atSharpCorners = 0, onCurves = 0, inside = 0;
};

}  // namespace remesh6d
