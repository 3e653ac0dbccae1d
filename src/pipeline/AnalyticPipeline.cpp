#include "pipeline/AnalyticPipeline.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "initial/InitialMesh.hpp"
#include "metric/Metric6D.hpp"
#include "remesh/CurveStage.hpp"
#include "remesh/Remesher.hpp"

namespace remesh6d {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// An analytic patch's normal along its border: the surface's own normal there.
class ProjectingSide final : public CurveSide {
 public:
  explicit ProjectingSide(const Surface& surface) : surface_(surface) {}
  Vec3 normalAt(const CurvePoint& p) const override {
    return surface_.closestPoint(p.x, nullptr).n;
  }

 private:
  const Surface& surface_;
};

// Index of the curve of `model` passing through x (the nearest one).
std::size_t curveThrough(const AnalyticModel& model, const Vec3& x) {
  std::size_t best = 0;
  double bestDistance = INFINITY;
  for (std::size_t k = 0; k < model.curves.size(); ++k) {
    const double d = (model.curves[k]->closestPoint(x, nullptr).x - x).norm();
    if (d < bestDistance) {
      bestDistance = d;
      best = k;
    }
  }
  return best;
}

// Curve stage on an open analytic patch: cut the boundary loop at the corners,
// resample each border curve, make the mesh conform to it and lock it.
void sampleBorderCurves(TriMesh& mesh, const AnalyticModel& model, const RemeshOptions& options) {
  const double tol = 1e-9 * model.surface->boundingBox().diagonal();
  std::vector<TriMesh::Index> corners;
  for (const Vec3& c : model.corners)
    for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v)
      if (mesh.vertexAlive(v) && (mesh.position(v) - c).norm() <= tol) {
        corners.push_back(v);
        mesh.lockVertex(v);
        break;
      }
  if (corners.size() != model.corners.size())
    throw std::runtime_error(model.name + ": the initial mesh misses a corner of the patch");

  const ProjectingSide side(*model.surface);
  const std::vector<const CurveSide*> sides{&side};
  for (TriMesh::Index start : corners) {
    // Walk the boundary from this corner to the next one.
    std::vector<TriMesh::Index> chain{start};
    TriMesh::Index v = start;
    do {
      v = mesh.to(mesh.vertex(v).halfedge);  // the boundary half-edge out of v
      chain.push_back(v);
    } while (!mesh.isLocked(v));
    const Vec3 probe = chain.size() > 2
                           ? mesh.position(chain[chain.size() / 2])
                           : Vec3(0.5 * (mesh.position(chain[0]) + mesh.position(chain[1])));
    const Curve& curve = *model.curves[curveThrough(model, probe)];
    std::vector<double> chainT;
    std::vector<CurveNode> nodes;
    for (TriMesh::Index c : chain) {
      // The chain runs along the curve: the previous node's t is the hint.
      const double t =
          curve.closestPoint(mesh.position(c), chainT.empty() ? nullptr : &chainT.back()).t;
      chainT.push_back(t);
      nodes.push_back({mesh.position(c), t});
    }
    const std::vector<CurveNode> target = resampleCurve(curve, sides, nodes, options);
    conformChain(mesh, *model.surface, chain, chainT, target);
  }
}

}  // namespace

InitialMeshKind parseInitialMeshKind(const std::string& name) {
  if (name == "auto") return InitialMeshKind::Automatic;
  if (name == "marching") return InitialMeshKind::MarchingTetrahedra;
  if (name == "grid") return InitialMeshKind::Grid;
  if (name == "octahedron") return InitialMeshKind::Octahedron;
  throw std::invalid_argument("--initial: unknown initial mesh '" + name +
                              "' (expected auto, marching, grid or octahedron)");
}

TriMesh makeInitialMesh(const AnalyticModel& model, InitialMeshKind kind, int resolution) {
  if (kind == InitialMeshKind::Automatic)
    kind = model.closed ? InitialMeshKind::MarchingTetrahedra : InitialMeshKind::Grid;
  const BoundingBox box = model.surface->boundingBox();
  TriangleSoup soup;
  switch (kind) {
    case InitialMeshKind::Grid:
      if (!model.height) throw std::invalid_argument(model.name + " is not a graph surface");
      soup = gridOverSquare(model.height, resolution > 0 ? resolution : 64);
      break;
    case InitialMeshKind::Octahedron:
      if (!model.closed) throw std::invalid_argument(model.name + " is not a closed surface");
      soup = octahedron(0.5 * box.size());
      for (Vec3& p : soup.points) p += 0.5 * (box.min + box.max);
      break;
    default:
      if (!model.implicit) throw std::invalid_argument(model.name + " is not a closed surface");
      soup = marchingTetrahedra(model.implicit, box, resolution > 0 ? resolution : 10);
  }
  std::vector<TriMesh::Vertex> vertices;
  vertices.reserve(soup.points.size());
  for (const Vec3& p : soup.points) {
    const SurfacePoint q = model.surface->closestPoint(p, nullptr);
    vertices.push_back(TriMesh::makeVertex(q.x, q.n, q.uv));
  }
  std::vector<std::array<TriMesh::Index, 3>> triangles(soup.triangles.begin(),
                                                       soup.triangles.end());
  TriMesh mesh;
  mesh.build(std::move(vertices), triangles);
  return mesh;
}

double area6(const TriMesh& mesh, double normalWeight) {
  const Metric6D metric(normalWeight);
  double sum = 0.0;
  for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto t = mesh.faceVertices(f);
    sum += metric.area(mesh.position(t[0]), mesh.normal(t[0]), mesh.position(t[1]),
                       mesh.normal(t[1]), mesh.position(t[2]), mesh.normal(t[2]));
  }
  return sum;
}

double lengthForTriangleCount(double area, long n) {
  return std::sqrt(area / (static_cast<double>(n) * std::sqrt(3.0) / 4.0));
}

AnalyticRunResult remeshAnalytic(const AnalyticModel& model, const AnalyticRunOptions& options) {
  AnalyticRunResult result;
  result.used = options.remesh;
  result.used.scale = model.surface->boundingBox().meanDimension();
  // Same floor as the CAD path: no two vertices closer than 1e-5 of the size.
  if (result.used.minEdgeLength <= 0.0)
    result.used.minEdgeLength = 1e-5 * model.surface->boundingBox().diagonal();

  auto start = std::chrono::steady_clock::now();
  result.mesh = makeInitialMesh(model, options.initial, options.initialResolution);
  result.initialTriangles = result.mesh.numFaces();
  result.initialArea6 = area6(result.mesh, result.used.normalWeight());
  if (options.targetTriangles > 0)
    result.used.targetLength = lengthForTriangleCount(result.initialArea6, options.targetTriangles);
  result.initialSeconds = secondsSince(start);

  start = std::chrono::steady_clock::now();
  if (!model.curves.empty()) sampleBorderCurves(result.mesh, model, result.used);
  result.curveSeconds = secondsSince(start);

  result.stats = remeshPatch(result.mesh, *model.surface, result.used);
  return result;
}

}  // namespace remesh6d
