// The judge: figures of any triangle mesh against an exact reference surface —
// counts, topology, two-sided distance, normal deviation, 3D and 6D quality.
// Works on a plain triangle soup so that meshes of other tools are judged by the
// same code as ours.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "geometry/Surface.hpp"
#include "initial/TriangleSoup.hpp"
#include "mesh/TriMesh.hpp"

namespace remesh6d {

// A point of the reference surface with the area it stands for (for the RMS).
struct WeightedPoint {
  Vec3 x = Vec3::Zero();
  double weight = 0.0;
};

// Dense samples of the reference surface, about `count` of them, spread evenly
// over its area (the surface-to-mesh direction of the Hausdorff distance).
using SurfaceSampler = std::function<std::vector<WeightedPoint>(std::size_t count)>;

struct JudgeReference {
  std::string name;
  const Surface* surface = nullptr;  // exact closest point and normal (required)
  SurfaceSampler sample;             // empty: the surface-to-mesh direction is skipped
  BoundingBox box;                   // of the whole reference: relative errors and h
  // Single-patch parametric surfaces: pass the uv of the vertices' closest points
  // as hints for the samples inside their triangles. Off for multi-patch
  // references, where a uv means nothing outside its own patch.
  bool parameterHints = true;
  // Optional, for the normal deviation: the closest point, and where several
  // patches are as close (two solids touching face to face: coincident sheets
  // with opposite normals), the one whose normal is nearest `facing`.
  std::function<SurfacePoint(const Vec3& x, const Vec3& facing)> closestFacing;
  // Optional, for the 6D figures: the exact normals at a triangle's corners a, b, c
  // on the one patch the triangle lies on. The remesher lifts each triangle with
  // its own patch's normals, so a corner on a sharp curve must take this patch's
  // normal and not the neighbour's; without it each vertex takes the normal of its
  // closest point (right on smooth references only).
  std::function<std::array<Vec3, 3>(const Vec3& a, const Vec3& b, const Vec3& c)> cornerNormals;
};

struct JudgeOptions {
  // Each triangle is cut into k x k similar sub-triangles, one sample at each
  // centroid (equal-area quadrature for the RMS): spacing ~ 1/k of the triangle.
  int subdivisions = 8;
  // The largest per-triangle distances are refined by a local search in the
  // triangle from the best sample, so the one-sided Hausdorff distance is not
  // limited by the sample spacing.
  bool refineMaximum = true;
  std::size_t surfaceSamples = 0;  // 0: 16 per triangle, clamped to [2e5, 4e6]
  double anisotropy = -1.0;        // s for the 6D figures; < 0: no 6D figures
  double scale = 0.0;              // h of the 6D figures; <= 0: the reference's meanDimension
  double targetLength = 0.0;       // L (6D) for the 6D edge lengths; <= 0: none
  double inversionAngleDeg = 90.0;
  int threads = 0;  // 0: all cores
};

struct TopologyFigures {
  long vertices = 0;        // points used by at least one triangle
  long unusedVertices = 0;  // points no triangle uses
  long triangles = 0;
  long degenerateTriangles = 0;  // a repeated vertex index or zero area
  long edges = 0;
  long boundaryEdges = 0;        // used by one triangle
  long nonManifoldEdges = 0;     // used by three or more triangles
  long misorientedEdges = 0;     // two triangles traverse it the same way
  long duplicateNodes = 0;       // points within 1e-12 * diagonal of an earlier one
  long components = 0;           // edge-connected sets of triangles
  long selfIntersections = 0;    // pairs of triangles without a common vertex that cross
  long eulerCharacteristic = 0;  // V - E + F over the used vertices
};

struct DistanceFigures {
  double max = 0.0;
  double rms = 0.0;  // area-weighted
  double mean = 0.0;
  Vec3 where = Vec3::Zero();  // the sample at the maximum
  long samples = 0;
  bool measured = false;
};

struct JudgeFigures {
  std::string reference;
  double diagonal = 0.0;       // of the reference's bounding box
  double meanDimension = 0.0;  // of the reference's bounding box: h of Section 4.1
  double meshArea = 0.0;
  double referenceArea = 0.0;  // sum of the surface samples' weights
  TopologyFigures topology;

  DistanceFigures meshToSurface;  // samples on the triangles -> closest surface point
  DistanceFigures surfaceToMesh;  // surface samples -> closest mesh point (AABB tree)
  double hausdorff = 0.0;         // max of both directions (one side when one is missing)

  // Triangle normal against the exact normal at the closest point of its centroid.
  double normalMaxDeg = 0.0, normalMeanDeg = 0.0;
  long inverted = 0;                    // deviation above inversionAngleDeg (or zero area)
  double normalMaxUnorientedDeg = 0.0;  // min(a, 180 - a): for tools orienting otherwise

  double angleMinDeg = 0.0, angleMeanMinDeg = 0.0, angleMaxDeg = 0.0;  // 3D
  double stretchMax = 0.0, stretchMean = 0.0, stretchMedian = 0.0;     // finite ones only

  bool has6D = false;
  double anisotropy = 0.0, normalWeight = 0.0;  // s and h s (h: options.scale or meanDimension)
  double angle6DMinDeg = 0.0, angle6DMeanMinDeg = 0.0;
  std::vector<double> angle6DPerTriangle;  // smallest 6D angle of each triangle, soup order
  std::vector<long> angle6DHistogram;      // smallest 6D angle, bins of 5 deg over [0, 60]
  bool hasLengths = false;
  double targetLength = 0.0;
  double lengthMin = 0.0, lengthP05 = 0.0, lengthMedian = 0.0, lengthP95 = 0.0, lengthMax = 0.0;
  double lengthFractionInRange = 0.0;  // in [0.5, 1.5] L

  double seconds = 0.0;
};

// Topology alone (no reference needed).
TopologyFigures meshTopology(const TriangleSoup& mesh);

// The pairs of triangles that cross (indices into mesh.triangles, first < second),
// and their count alone (meshTopology's selfIntersections).
std::vector<std::array<int, 2>> crossingPairs(const TriangleSoup& mesh);
long countSelfIntersections(const TriangleSoup& mesh);

// Throws std::invalid_argument when the reference has no surface or the mesh
// has a triangle index out of range.
JudgeFigures judgeMesh(const TriangleSoup& mesh, const JudgeReference& reference,
                       const JudgeOptions& options = {});

// The alive faces of a remeshed patch as a soup (alive vertices renumbered in
// slot order): how a remesh run's --report judges its own result.
TriangleSoup soupOf(const TriMesh& mesh);

// Area-uniform samples of a triangle soup (sub-triangle centroids): a sampler for
// a mesh used as the reference of itself or of another mesh.
std::vector<WeightedPoint> sampleTriangles(const TriangleSoup& mesh, std::size_t count);

}  // namespace remesh6d
