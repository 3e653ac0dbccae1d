// Quality measures of a remeshed patch: 6D angles and lengths, inverted faces,
// triangle stretch. Used by the CLI summary, the reports and the tests.
#pragma once

#include <vector>

#include "geometry/Surface.hpp"
#include "mesh/TriMesh.hpp"

namespace remesh6d {

struct QualitySummary {
  long triangles = 0;
  long vertices = 0;
  double minAngleDeg = 0.0;      // smallest 6D angle over all triangles
  double meanMinAngleDeg = 0.0;  // mean over triangles of their smallest 6D angle
  // 6D edge lengths relative to L: min, 5%, median, 95%, max, and the fraction in
  // [L/2, 1.5 L].
  double lengthMin = 0.0, lengthP05 = 0.0, lengthMedian = 0.0, lengthP95 = 0.0, lengthMax = 0.0;
  double lengthFractionInRange = 0.0;
  long edges = 0;
  long edgesTooLong = 0;  // 6D length > 1.5 L: what SAMPLING splits, if it can
  long inverted = -1;     // -1 when no surface was given
};

// Smallest 6D angle (degrees) of every alive face, in face-slot order.
std::vector<double> faceMinAngles(const TriMesh& mesh, double normalWeight);

// `surface` may be null (then inverted faces are not counted). `minAngles`, when
// given, receives faceMinAngles (computed here anyway).
QualitySummary summarizeQuality(const TriMesh& mesh, double normalWeight, double targetLength,
                                const Surface* surface, double inversionAngleDeg = 90.0,
                                std::vector<double>* minAngles = nullptr);

// The share of triangles with a smallest 6D angle >= theta_min / 2 among those
// not `forced` (1 for none). A forced triangle is below whatever the mesh: the
// one triangle in a CAD corner narrower than theta_min / 2 (BadTriangles).
// `minAngles` as returned by faceMinAngles.
double goodShare(const std::vector<double>& minAngles, double minAngleDeg, long forced = 0);

// The angles' half of the quality asked, from counts: `good` of `total`
// triangles have a smallest 6D angle >= theta_min / 2, `forced` of the others
// are forced (for callers that meet every triangle anyway).
bool anglesReached(long good, long total, long forced = 0);

// The quality asked of a patch (the CLI's exit status 1 when a patch misses it):
// no inverted face, and at least 99% of the triangles not forced with a
// smallest 6D angle >= theta_min / 2. `minAngles` as returned by faceMinAngles.
// An inverted count below 0 (not measured) passes: CornerRepair asks for the
// angles' verdict alone that way.
bool qualityReached(const QualitySummary& quality, const std::vector<double>& minAngles,
                    double minAngleDeg, long forced = 0);

// In-plane second-moment tensor of a triangle's vertices: stretch is
// sqrt(lambda_max / lambda_min) (1 for an equilateral triangle, k when stretched k
// times along one axis) and `axis` the unit main direction.
struct Stretch {
  double ratio;
  Vec3 axis;
};
Stretch triangleStretch(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace remesh6d
