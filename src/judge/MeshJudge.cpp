#include "judge/MeshJudge.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "judge/TriangleTree.hpp"
#include "metric/Metric6D.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {
namespace {

int threadCount(int asked) {
  if (asked > 0) return asked;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Runs fn(i, worker) for i in [0, n) on `threads` workers, in chunks taken from a
// shared counter (triangle costs vary a lot: Newton iterations, trimming).
template <class Fn>
void parallelFor(std::size_t n, int threads, Fn&& fn) {
  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(n / 64 + 1)));
  std::atomic<std::size_t> next{0};
  auto run = [&](int worker) {
    constexpr std::size_t kChunk = 64;
    for (std::size_t begin; (begin = next.fetch_add(kChunk)) < n;)
      for (std::size_t i = begin; i < std::min(n, begin + kChunk); ++i) fn(i, worker);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[std::max(a, b)] = std::min(a, b);
    return true;
  }
};

// Accumulates a distance distribution; one per worker, merged at the end.
struct DistanceSum {
  double max = -1.0, sumW = 0.0, sumWD = 0.0, sumWD2 = 0.0;
  Vec3 where = Vec3::Zero();
  long samples = 0;
  void add(double d, double w, const Vec3& x) {
    ++samples;
    sumW += w;
    sumWD += w * d;
    sumWD2 += w * d * d;
    if (d > max) {
      max = d;
      where = x;
    }
  }
  void merge(const DistanceSum& o) {
    samples += o.samples;
    sumW += o.sumW;
    sumWD += o.sumWD;
    sumWD2 += o.sumWD2;
    if (o.max > max) {
      max = o.max;
      where = o.where;
    }
  }
  DistanceFigures figures() const {
    DistanceFigures f;
    f.measured = samples > 0;
    f.max = std::max(0.0, max);
    f.where = where;
    f.samples = samples;
    if (sumW > 0.0) {
      f.rms = std::sqrt(sumWD2 / sumW);
      f.mean = sumWD / sumW;
    }
    return f;
  }
};

double quantile(const std::vector<double>& sorted, double p) {
  return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
}

// The mesh-to-surface part: per-vertex closest points (the hints and the 6D
// normals), the distance from samples inside every triangle, and the normal test.
class MeshToSurface {
 public:
  MeshToSurface(const TriangleSoup& mesh, const JudgeReference& ref, int subdivisions)
      : mesh_(mesh), ref_(ref), k_(std::max(1, subdivisions)) {}

  void projectVertices(const std::vector<char>& used, int threads) {
    vertex_.resize(mesh_.points.size());
    parallelFor(mesh_.points.size(), threads, [&](std::size_t i, int) {
      if (used[i]) vertex_[i] = ref_.surface->closestPoint(mesh_.points[i], nullptr);
    });
  }
  const std::vector<SurfacePoint>& vertices() const { return vertex_; }

  // Closest surface point to the point at barycentric (1 - b - c, b, c) of t.
  SurfacePoint project(std::size_t t, double b, double c, Vec3* x) const {
    const auto& tri = mesh_.triangles[t];
    const double a = 1.0 - b - c;
    *x = a * mesh_.points[tri[0]] + b * mesh_.points[tri[1]] + c * mesh_.points[tri[2]];
    if (!ref_.parameterHints) return ref_.surface->closestPoint(*x, nullptr);
    const Surface& s = *ref_.surface;
    const Vec2 ab =
        s.blendParameters(vertex_[tri[0]].uv, vertex_[tri[1]].uv, a + b > 0.0 ? b / (a + b) : 0.0);
    const Vec2 hint = s.blendParameters(ab, vertex_[tri[2]].uv, c);
    return s.closestPoint(*x, &hint);
  }
  double distance(std::size_t t, double b, double c) const {
    Vec3 x;
    const SurfacePoint p = project(t, b, c, &x);
    return (p.x - x).norm();
  }

  // Sub-triangle centroids: (b, c) = ((i + 1/3) / k, (j + 1/3) / k) for the k(k+1)/2
  // upright ones and ((i + 2/3) / k, (j + 2/3) / k) for the k(k-1)/2 inverted ones;
  // all k^2 have the area A / k^2.
  template <class Fn>
  void forEachSample(Fn&& fn) const {
    const double k = k_;
    for (int i = 0; i < k_; ++i)
      for (int j = 0; i + j < k_; ++j) {
        fn((i + 1.0 / 3.0) / k, (j + 1.0 / 3.0) / k);
        if (i + j <= k_ - 2) fn((i + 2.0 / 3.0) / k, (j + 2.0 / 3.0) / k);
      }
  }

  // Compass search in (b, c) from the best sample, clamped to the triangle: the
  // distance is smooth inside a triangle, so this finds its local maximum to a
  // tiny fraction of the triangle size.
  double refine(std::size_t t, double* b, double* c, double d) const {
    static const double dirs[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, -1}, {-1, 1}};
    // Stop at 1e-4 of the triangle: the distance is flat to second order at its
    // maximum, so the error left is ~1e-8 of the triangle's curvature term.
    double step = 0.5 / k_;
    for (int evals = 0; step > 1e-4 && evals < 200;) {
      bool improved = false;
      for (const auto& dir : dirs) {
        double nb = std::max(0.0, *b + step * dir[0]), nc = std::max(0.0, *c + step * dir[1]);
        if (nb + nc > 1.0) {
          const double s = nb + nc;
          nb /= s;
          nc /= s;
        }
        const double nd = distance(t, nb, nc);
        ++evals;
        if (nd > d) {
          d = nd;
          *b = nb;
          *c = nc;
          improved = true;
          break;
        }
      }
      if (!improved) step *= 0.5;
    }
    return d;
  }

 private:
  const TriangleSoup& mesh_;
  const JudgeReference& ref_;
  int k_;
  std::vector<SurfacePoint> vertex_;
};

double angleDeg(const Vec3& u, const Vec3& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) / kDegree;
}

}  // namespace

namespace {

// Does the segment pq cross the inside of triangle abc? Strictly: touching
// (an end on the plane, a crossing on an edge) does not count, so that meshes
// that only meet at their seams are not flagged.
bool pierces(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (!(dp * dq < 0.0)) return false;
  const Vec3 x = p + dp / (dp - dq) * (q - p);
  const double s1 = n.dot((b - a).cross(x - a)), s2 = n.dot((c - b).cross(x - b)),
               s3 = n.dot((a - c).cross(x - c));
  return (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
}

// Pairs of triangles whose insides cross: what Gmsh's volume mesher rejects as
// "a segment and a facet intersect". Two triangles with one common vertex v
// meet in a segment from v; it reaches past v only if the edge of one opposite
// v pierces the other. Edge neighbours and coplanar overlaps are folds, which
// the normal deviation counts, not crossings.
}  // namespace

std::vector<std::array<int, 2>> crossingPairs(const TriangleSoup& mesh) {
  const TriangleTree tree(mesh.points, mesh.triangles);
  std::vector<int> candidates;
  std::vector<std::array<int, 2>> pairs;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& T = mesh.triangles[t];
    const Vec3 &a = mesh.points[T[0]], &b = mesh.points[T[1]], &c = mesh.points[T[2]];
    tree.overlapping(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), candidates);
    for (const int u : candidates) {
      if (u <= static_cast<int>(t)) continue;
      const auto& U = mesh.triangles[u];
      int shared = 0, i0 = -1, j0 = -1;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (T[i] == U[j]) ++shared, i0 = i, j0 = j;
      const Vec3 &d = mesh.points[U[0]], &e = mesh.points[U[1]], &f = mesh.points[U[2]];
      if (shared == 0) {
        if (pierces(a, b, d, e, f) || pierces(b, c, d, e, f) || pierces(c, a, d, e, f) ||
            pierces(d, e, a, b, c) || pierces(e, f, a, b, c) || pierces(f, d, a, b, c))
          pairs.push_back({static_cast<int>(t), u});
      } else if (shared == 1) {
        const Vec3 &t1 = mesh.points[T[(i0 + 1) % 3]], &t2 = mesh.points[T[(i0 + 2) % 3]];
        const Vec3 &u1 = mesh.points[U[(j0 + 1) % 3]], &u2 = mesh.points[U[(j0 + 2) % 3]];
        if (pierces(t1, t2, d, e, f) || pierces(u1, u2, a, b, c))
          pairs.push_back({static_cast<int>(t), u});
      }
    }
  }
  return pairs;
}

long countSelfIntersections(const TriangleSoup& mesh) {
  return static_cast<long>(crossingPairs(mesh).size());
}

TopologyFigures meshTopology(const TriangleSoup& mesh) {
  TopologyFigures f;
  const std::size_t n = mesh.points.size();
  f.triangles = static_cast<long>(mesh.triangles.size());
  std::vector<char> used(n, 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;
  f.vertices = std::count(used.begin(), used.end(), 1);
  f.unusedVertices = static_cast<long>(n) - f.vertices;

  BoundingBox box;
  for (std::size_t i = 0; i < n; ++i)
    if (used[i]) box.extend(mesh.points[i]);

  // Edges as (low, high, direction, triangle), sorted: equal keys are adjacent.
  struct HalfEdge {
    int lo, hi, forward, tri;
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const bool repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0];
    const Vec3 cross = (mesh.points[tri[1]] - mesh.points[tri[0]])
                           .cross(mesh.points[tri[2]] - mesh.points[tri[0]]);
    if (repeated || cross.squaredNorm() == 0.0) ++f.degenerateTriangles;
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      if (a == b) continue;  // a collapsed edge is no edge
      half.push_back({std::min(a, b), std::max(a, b), a < b ? 1 : 0, static_cast<int>(t)});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi;
  });
  UnionFind faces(mesh.triangles.size());
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    const std::size_t count = j - i;
    ++f.edges;
    if (count == 1) ++f.boundaryEdges;
    if (count >= 3) ++f.nonManifoldEdges;
    if (count == 2 && half[i].forward == half[i + 1].forward) ++f.misorientedEdges;
    for (std::size_t k = i + 1; k < j; ++k) faces.unite(half[i].tri, half[k].tri);
    i = j;
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (faces.find(static_cast<int>(t)) == static_cast<int>(t)) ++f.components;

  // Duplicate nodes: sweep along x, compare within the tolerance window only.
  const double tol = 1e-12 * std::max(box.diagonal(), 1e-300);
  std::vector<int> order;
  for (std::size_t i = 0; i < n; ++i)
    if (used[i]) order.push_back(static_cast<int>(i));
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return mesh.points[a].x() < mesh.points[b].x(); });
  UnionFind nodes(n);
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t j = i + 1;
         j < order.size() && mesh.points[order[j]].x() - mesh.points[order[i]].x() <= tol; ++j)
      if ((mesh.points[order[j]] - mesh.points[order[i]]).norm() <= tol &&
          nodes.unite(order[i], order[j]))
        ++f.duplicateNodes;
  f.eulerCharacteristic = f.vertices - f.edges + f.triangles;
  f.selfIntersections = countSelfIntersections(mesh);
  return f;
}

TriangleSoup soupOf(const TriMesh& mesh) {
  TriangleSoup soup;
  std::vector<int> index(static_cast<std::size_t>(mesh.vertexSlots()), -1);
  for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v)
    if (mesh.vertexAlive(v)) {
      index[v] = static_cast<int>(soup.points.size());
      soup.points.push_back(mesh.position(v));
    }
  for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f)
    if (mesh.faceAlive(f)) {
      const auto t = mesh.faceVertices(f);
      soup.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
    }
  return soup;
}

std::vector<WeightedPoint> sampleTriangles(const TriangleSoup& mesh, std::size_t count) {
  double area = 0.0;
  for (const auto& t : mesh.triangles)
    area +=
        0.5 *
        (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]).norm();
  std::vector<WeightedPoint> out;
  if (area <= 0.0) return out;
  out.reserve(count + 4 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    const double ta = 0.5 * (b - a).cross(c - a).norm();
    // k^2 sub-triangles with k from the triangle's share of the count.
    const int k =
        std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) * ta / area))));
    const double w = ta / (k * k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        for (int up = 0; up < (i + j <= k - 2 ? 2 : 1); ++up) {
          const double s = up ? 2.0 / 3.0 : 1.0 / 3.0;
          const double u = (i + s) / k, v = (j + s) / k;
          out.push_back({(1 - u - v) * a + u * b + v * c, w});
        }
      }
  }
  return out;
}

JudgeFigures judgeMesh(const TriangleSoup& mesh, const JudgeReference& reference,
                       const JudgeOptions& options) {
  if (!reference.surface) throw std::invalid_argument("judge: no reference surface");
  for (const auto& t : mesh.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw std::invalid_argument("judge: triangle index " + std::to_string(v) + " out of range");
  const auto start = std::chrono::steady_clock::now();
  const int threads = threadCount(options.threads);
  JudgeFigures f;
  f.reference = reference.name;
  f.diagonal = reference.box.diagonal();
  f.meanDimension = reference.box.meanDimension();
  f.topology = meshTopology(mesh);

  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) used[v] = 1;

  const std::size_t nt = mesh.triangles.size();
  std::vector<double> area(nt), triMax(nt, -1.0);
  std::vector<Vec2> triWhere(nt, Vec2::Zero());
  std::vector<double> normalDev(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    area[t] = 0.5 * (mesh.points[tri[1]] - mesh.points[tri[0]])
                        .cross(mesh.points[tri[2]] - mesh.points[tri[0]])
                        .norm();
    f.meshArea += area[t];
  }

  // ---- Mesh to surface ----
  MeshToSurface m2s(mesh, reference, options.subdivisions);
  m2s.projectVertices(used, threads);
  std::vector<DistanceSum> sums(threads);
  const int k = std::max(1, options.subdivisions);
  const double cosLimit = std::cos(options.inversionAngleDeg * kDegree);
  std::vector<char> inverted(nt, 0);
  parallelFor(nt, threads, [&](std::size_t t, int w) {
    const double weight = area[t] / (k * k);
    m2s.forEachSample([&](double b, double c) {
      Vec3 x;
      const SurfacePoint p = m2s.project(t, b, c, &x);
      const double d = (p.x - x).norm();
      sums[w].add(d, weight, x);
      if (d > triMax[t]) {
        triMax[t] = d;
        triWhere[t] = Vec2(b, c);
      }
    });
    const auto& tri = mesh.triangles[t];
    const Vec3 n = (mesh.points[tri[1]] - mesh.points[tri[0]])
                       .cross(mesh.points[tri[2]] - mesh.points[tri[0]]);
    Vec3 centroid;
    // One projection of the centroid: the facing one where the reference has it.
    const SurfacePoint p =
        reference.closestFacing && n.squaredNorm() > 0.0
            ? reference.closestFacing(
                  (mesh.points[tri[0]] + mesh.points[tri[1]] + mesh.points[tri[2]]) / 3.0,
                  n.normalized())
            : m2s.project(t, 1.0 / 3.0, 1.0 / 3.0, &centroid);
    normalDev[t] = n.squaredNorm() > 0.0 ? angleDeg(n, p.n) : 180.0;
    inverted[t] = n.squaredNorm() == 0.0 || n.normalized().dot(p.n) < cosLimit;
  });
  // The vertices are points of the mesh too (weight 0: they are in no sub-triangle).
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    if (used[i]) sums[0].add((m2s.vertices()[i].x - mesh.points[i]).norm(), 0.0, mesh.points[i]);
  if (options.refineMaximum && nt > 0) {
    const double gridMax = *std::max_element(triMax.begin(), triMax.end());
    std::vector<std::size_t> candidates;
    for (std::size_t t = 0; t < nt; ++t)
      if (gridMax > 0.0 && triMax[t] >= 0.9 * gridMax) candidates.push_back(t);
    // Grid maxima are within a few 1/k^2 of the true ones: the true maximum lies
    // in one of the triangles with the largest grid maxima, whatever the mesh size.
    constexpr std::size_t kMaxRefined = 512;
    if (candidates.size() > kMaxRefined) {
      std::nth_element(candidates.begin(), candidates.begin() + kMaxRefined, candidates.end(),
                       [&](std::size_t a, std::size_t b) { return triMax[a] > triMax[b]; });
      candidates.resize(kMaxRefined);
    }
    std::vector<DistanceSum> refined(threads);
    parallelFor(candidates.size(), threads, [&](std::size_t i, int w) {
      const std::size_t t = candidates[i];
      double b = triWhere[t][0], c = triWhere[t][1];
      const double d = m2s.refine(t, &b, &c, triMax[t]);
      const auto& tri = mesh.triangles[t];
      const Vec3 x =
          (1 - b - c) * mesh.points[tri[0]] + b * mesh.points[tri[1]] + c * mesh.points[tri[2]];
      if (d > refined[w].max) {
        refined[w].max = d;
        refined[w].where = x;
      }
    });
    // Only the maximum improves: the RMS stays the equal-area quadrature.
    for (const DistanceSum& r : refined)
      if (r.max > sums[0].max) {
        sums[0].max = r.max;
        sums[0].where = r.where;
      }
  }
  for (int w = 1; w < threads; ++w) sums[0].merge(sums[w]);
  f.meshToSurface = sums[0].figures();

  // ---- Normals ----
  if (nt > 0) {
    double sum = 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      f.normalMaxDeg = std::max(f.normalMaxDeg, normalDev[t]);
      f.normalMaxUnorientedDeg =
          std::max(f.normalMaxUnorientedDeg, std::min(normalDev[t], 180.0 - normalDev[t]));
      sum += normalDev[t];
      f.inverted += inverted[t];
    }
    f.normalMeanDeg = sum / static_cast<double>(nt);
  }

  // ---- Surface to mesh ----
  if (reference.sample && nt > 0) {
    const std::size_t count = options.surfaceSamples > 0
                                  ? options.surfaceSamples
                                  : std::clamp<std::size_t>(16 * nt, 200000, 4000000);
    const std::vector<WeightedPoint> samples = reference.sample(count);
    const TriangleTree tree(mesh.points, mesh.triangles);
    std::vector<DistanceSum> back(threads);
    parallelFor(samples.size(), threads, [&](std::size_t i, int w) {
      const TriangleTree::Hit hit = tree.closest(samples[i].x);
      back[w].add(std::sqrt(hit.squaredDistance), samples[i].weight, samples[i].x);
    });
    for (int w = 1; w < threads; ++w) back[0].merge(back[w]);
    f.surfaceToMesh = back[0].figures();
    f.referenceArea = back[0].sumW;
  }
  f.hausdorff = std::max(f.meshToSurface.max, f.surfaceToMesh.max);

  // ---- 3D angles and stretch ----
  {
    double minSum = 0.0;
    long good = 0;
    std::vector<double> stretch;
    f.angleMinDeg = nt > 0 ? 180.0 : 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.points[tri[0]], &b = mesh.points[tri[1]], &c = mesh.points[tri[2]];
      if (area[t] <= 0.0) {
        f.angleMinDeg = 0.0;
        f.angleMaxDeg = 180.0;
        continue;
      }
      const double aa = angleDeg(b - a, c - a), ab = angleDeg(c - b, a - b);
      const double ac = 180.0 - aa - ab;
      const double mn = std::min({aa, ab, ac});
      f.angleMinDeg = std::min(f.angleMinDeg, mn);
      f.angleMaxDeg = std::max({f.angleMaxDeg, aa, ab, ac});
      minSum += mn;
      ++good;
      const double s = triangleStretch(a, b, c).ratio;
      if (std::isfinite(s)) stretch.push_back(s);
    }
    if (good > 0) f.angleMeanMinDeg = minSum / static_cast<double>(good);
    if (!stretch.empty()) {
      std::sort(stretch.begin(), stretch.end());
      f.stretchMax = stretch.back();
      f.stretchMedian = quantile(stretch, 0.5);
      f.stretchMean = std::accumulate(stretch.begin(), stretch.end(), 0.0) /
                      static_cast<double>(stretch.size());
    }
  }

  // ---- 6D figures: vertices lifted with the exact normal at their closest point ----
  if (options.anisotropy >= 0.0) {
    f.has6D = true;
    f.anisotropy = options.anisotropy;
    f.normalWeight = (options.scale > 0.0 ? options.scale : f.meanDimension) * options.anisotropy;
    const Metric6D metric(f.normalWeight);
    const auto& v = m2s.vertices();
    f.angle6DPerTriangle.assign(nt, 0.0);
    parallelFor(nt, threads, [&](std::size_t t, int) {
      const auto& tri = mesh.triangles[t];
      const Vec3 &a = mesh.points[tri[0]], &b = mesh.points[tri[1]], &c = mesh.points[tri[2]];
      const std::array<Vec3, 3> n =
          reference.cornerNormals ? reference.cornerNormals(a, b, c)
                                  : std::array<Vec3, 3>{v[tri[0]].n, v[tri[1]].n, v[tri[2]].n};
      f.angle6DPerTriangle[t] = metric.minAngle(a, n[0], b, n[1], c, n[2]) / kDegree;
    });
    f.angle6DHistogram.assign(12, 0);
    double sum = 0.0;
    f.angle6DMinDeg = nt > 0 ? 180.0 : 0.0;
    for (const double a : f.angle6DPerTriangle) {
      f.angle6DMinDeg = std::min(f.angle6DMinDeg, a);
      sum += a;
      ++f.angle6DHistogram[std::clamp(static_cast<int>(a / 5.0), 0, 11)];
    }
    if (nt > 0) f.angle6DMeanMinDeg = sum / static_cast<double>(nt);
    if (options.targetLength > 0.0) {
      f.hasLengths = true;
      f.targetLength = options.targetLength;
      std::vector<std::pair<int, int>> edges;
      for (const auto& tri : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
          const int a = tri[e], b = tri[(e + 1) % 3];
          if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
        }
      std::sort(edges.begin(), edges.end());
      edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
      std::vector<double> lengths;
      lengths.reserve(edges.size());
      for (const auto& [a, b] : edges)
        lengths.push_back(metric.length(mesh.points[a], v[a].n, mesh.points[b], v[b].n) /
                          options.targetLength);
      if (!lengths.empty()) {
        std::sort(lengths.begin(), lengths.end());
        f.lengthMin = lengths.front();
        f.lengthP05 = quantile(lengths, 0.05);
        f.lengthMedian = quantile(lengths, 0.5);
        f.lengthP95 = quantile(lengths, 0.95);
        f.lengthMax = lengths.back();
        f.lengthFractionInRange =
            static_cast<double>(std::count_if(lengths.begin(), lengths.end(),
                                              [](double l) { return l >= 0.5 && l <= 1.5; })) /
            static_cast<double>(lengths.size());
      }
    }
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

}  // namespace remesh6d
