#include "report/MeshQuality.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "metric/Metric6D.hpp"
#include "remesh/RemeshOptions.hpp"

namespace remesh6d {

std::vector<double> faceMinAngles(const TriMesh& mesh, double normalWeight) {
  const Metric6D metric(normalWeight);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(mesh.numFaces()));
  for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto t = mesh.faceVertices(f);
    out.push_back(metric.minAngle(mesh.position(t[0]), mesh.normal(t[0]), mesh.position(t[1]),
                                  mesh.normal(t[1]), mesh.position(t[2]), mesh.normal(t[2])) /
                  kDegree);
  }
  return out;
}

QualitySummary summarizeQuality(const TriMesh& mesh, double normalWeight, double targetLength,
                                const Surface* surface, double inversionAngleDeg,
                                std::vector<double>* minAngles) {
  QualitySummary q;
  q.triangles = mesh.numFaces();
  q.vertices = mesh.numVertices();
  std::vector<double> own;
  std::vector<double>& angles = minAngles ? *minAngles : own;
  angles = faceMinAngles(mesh, normalWeight);
  if (!angles.empty()) {
    q.minAngleDeg = *std::min_element(angles.begin(), angles.end());
    double sum = 0.0;
    for (double a : angles) sum += a;
    q.meanMinAngleDeg = sum / static_cast<double>(angles.size());
  }

  const Metric6D metric(normalWeight);
  std::vector<double> lengths;
  lengths.reserve(static_cast<std::size_t>(3 * mesh.numFaces() / 2 + 16));
  for (TriMesh::Index h = 0; h < 3 * mesh.faceSlots(); ++h) {
    if (!mesh.faceAlive(TriMesh::face(h))) continue;
    const TriMesh::Index o = mesh.opposite(h);
    if (o != TriMesh::kInvalid && o < h) continue;  // each edge once
    const TriMesh::Index a = mesh.from(h), b = mesh.to(h);
    lengths.push_back(
        metric.length(mesh.position(a), mesh.normal(a), mesh.position(b), mesh.normal(b)) /
        targetLength);
  }
  q.edges = static_cast<long>(lengths.size());
  if (!lengths.empty()) {
    std::sort(lengths.begin(), lengths.end());
    auto at = [&](double p) {
      return lengths[static_cast<std::size_t>(p * static_cast<double>(lengths.size() - 1))];
    };
    q.lengthMin = lengths.front();
    q.lengthP05 = at(0.05);
    q.lengthMedian = at(0.5);
    q.lengthP95 = at(0.95);
    q.lengthMax = lengths.back();
    const auto inRange = std::count_if(lengths.begin(), lengths.end(),
                                       [](double l) { return l >= kShortEdge && l <= kLongEdge; });
    q.lengthFractionInRange = static_cast<double>(inRange) / static_cast<double>(lengths.size());
    q.edgesTooLong =
        std::count_if(lengths.begin(), lengths.end(), [](double l) { return l > kLongEdge; });
  }

  if (surface) {
    const double cosLimit = std::cos(inversionAngleDeg * kDegree);
    q.inverted = 0;
    for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f) {
      if (!mesh.faceAlive(f)) continue;
      const auto t = mesh.faceVertices(f);
      const Vec2 hint = surface->blendParameters(
          surface->blendParameters(mesh.vertex(t[0]).uv, mesh.vertex(t[1]).uv, 0.5),
          mesh.vertex(t[2]).uv, 1.0 / 3.0);
      const SurfacePoint p = surface->closestPoint(mesh.centroid(f), &hint);
      const Vec3 n = mesh.faceNormal(f);
      if (n.isZero() || n.dot(p.n) < cosLimit) ++q.inverted;
    }
  }
  return q;
}

namespace {

// The share of good triangles the quality asked needs (qualityReached, anglesReached).
constexpr double kGoodShareAsked = 0.99;

double shareOf(long good, long total, long forced) {
  const long counted = total - forced;
  if (counted <= 0) return 1.0;
  return std::min(1.0, static_cast<double>(good) / static_cast<double>(counted));
}

}  // namespace

double goodShare(const std::vector<double>& minAngles, double minAngleDeg, long forced) {
  const auto good = std::count_if(minAngles.begin(), minAngles.end(),
                                  [&](double a) { return a >= 0.5 * minAngleDeg; });
  return shareOf(static_cast<long>(good), static_cast<long>(minAngles.size()), forced);
}

bool anglesReached(long good, long total, long forced) {
  return shareOf(good, total, forced) >= kGoodShareAsked;
}

bool qualityReached(const QualitySummary& q, const std::vector<double>& minAngles,
                    double minAngleDeg, long forced) {
  return q.inverted <= 0 && goodShare(minAngles, minAngleDeg, forced) >= kGoodShareAsked;
}

Stretch triangleStretch(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 centroid = (a + b + c) / 3.0;
  const Vec3 normal = (b - a).cross(c - a);
  const Vec3 e1 = (b - a).normalized();
  const Vec3 e2 = normal.cross(e1).normalized();
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (const Vec3* p : {&a, &b, &c}) {
    const Vec2 d((*p - centroid).dot(e1), (*p - centroid).dot(e2));
    m += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);
  const double lmin = std::max(eig.eigenvalues()(0), 0.0);
  const double lmax = eig.eigenvalues()(1);
  const Vec2 v = eig.eigenvectors().col(1);
  return {lmin > 0.0 ? std::sqrt(lmax / lmin) : INFINITY, (v(0) * e1 + v(1) * e2).normalized()};
}

}  // namespace remesh6d
