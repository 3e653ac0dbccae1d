#include "cad/MeshReader.hpp"

#include <gmsh.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "cad/CadExtraction.hpp"
#include "cad/CadLoader.hpp"
#include "cad/GmshSession.hpp"
#include "cad/GmshSurface.hpp"
#include "judge/TriangleTree.hpp"

namespace remesh6d {
namespace {

// Two patches whose distances to a point differ by less than this (relative to the
// diagonal) are as close: coincident faces of solids that touch without being glued
// (fridge_opened.brep: a hinge plate 4.8e-6 off the body's face). The same bound as
// a node on its entity (issue 3).
constexpr double kCoincidentTolerance = 1e-7;

void requireReadable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error("'" + path + "': no such file");
}

int threadCount(int asked) {
  return asked > 0 ? asked : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

TriangleSoup readTriangleMesh(const std::string& path) {
  requireReadable(path);
  const std::string context = "'" + path + "'";
  gmshCall(context, [&] {
    gmsh::clear();
    gmsh::open(path);
  });
  TriangleSoup soup;
  gmshCall(context, [&] {
    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, false, false);
    std::unordered_map<std::size_t, int> index;
    index.reserve(tags.size());
    std::vector<std::size_t> order(tags.size());
    for (std::size_t i = 0; i < tags.size(); ++i) order[i] = i;
    // Tag order: the soup does not depend on how Gmsh stores its entities.
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return tags[a] < tags[b]; });
    for (std::size_t i : order) {
      if (index.count(tags[i])) continue;  // a node listed by two entities
      index.emplace(tags[i], static_cast<int>(soup.points.size()));
      soup.points.emplace_back(coord[3 * i], coord[3 * i + 1], coord[3 * i + 2]);
    }
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elementTags, nodeTags;
    gmsh::model::mesh::getElements(types, elementTags, nodeTags, 2, -1);
    for (std::size_t k = 0; k < types.size(); ++k) {
      std::string name;
      int dim = 0, order = 0, numNodes = 0, numPrimary = 0;
      std::vector<double> local;
      gmsh::model::mesh::getElementProperties(types[k], name, dim, order, numNodes, local,
                                              numPrimary);
      if (numPrimary != 3 && numPrimary != 4) continue;  // polygons etc.: not ours to judge
      const auto& nodes = nodeTags[k];
      auto at = [&](std::size_t e, int c) {
        const auto it = index.find(nodes[e * numNodes + c]);
        if (it == index.end()) throw std::runtime_error(context + ": element with an unknown node");
        return it->second;
      };
      for (std::size_t e = 0; e < elementTags[k].size(); ++e) {
        if (numPrimary == 3) {
          soup.triangles.push_back({at(e, 0), at(e, 1), at(e, 2)});
        } else {
          soup.triangles.push_back({at(e, 0), at(e, 1), at(e, 2)});
          soup.triangles.push_back({at(e, 0), at(e, 2), at(e, 3)});
        }
      }
    }
  });
  if (soup.triangles.empty()) throw std::runtime_error(context + ": no surface elements");
  return soup;
}

// One CAD patch: its exact surface and the fine mesh that guides the queries.
struct CadReference::Patch {
  const CadPatch* data = nullptr;
  std::unique_ptr<GmshSurface> surface;
  std::vector<Vec3> points;
  std::unique_ptr<TriangleTree> tree;
  BoundingBox box;
  // Bound on the fine mesh's distance to the patch (its chord error, measured):
  // the patch can hold a point closer than d only if its fine mesh is within
  // d + chord of the query.
  double chord = 0.0;
};

CadReference::CadReference(const std::string& path, double sampleSize, int threads)
    : path_(path), threads_(threadCount(threads)) {
  requireReadable(path);
  const std::string context = "'" + path + "'";
  loadCadFile(path);
  double diagonal = 0.0;
  gmshCall(context, [&] {
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1);
    diagonal = Vec3(x1 - x0, y1 - y0, z1 - z0).norm();
  });
  sampleSize_ = sampleSize > 0.0 ? sampleSize : diagonal / 100.0;
  // The guide mesh only seeds the projections: uniform, as the judge always had it.
  makeInitialMesh(path, sampleSize_, 0.0);
  model_ = gmshCall(context, [] { return extractModel(); });
  for (const CadPatch& p : model_.patches) {
    if (p.triangles.empty()) continue;
    auto patch = std::make_unique<Patch>();
    patch->data = &p;
    patch->surface = gmshCall(context, [&] { return std::make_unique<GmshSurface>(p); });
    patch->surface->decideTrimCrossingsExactly();
    for (const auto& n : p.nodes) {
      patch->points.push_back(n.x);
      patch->box.extend(n.x);
    }
    patch->tree = std::make_unique<TriangleTree>(patch->points, p.triangles);
    patches_.push_back(std::move(patch));
  }
  if (patches_.empty()) throw std::runtime_error(context + ": no meshed surface");
  measureChords();
}

void CadReference::measureChords() {
  // The centroid of a fine triangle deviates from the patch by close to the
  // triangle's largest deviation (8/9 of it on a sphere); 1.5 x plus a floor of
  // rounding makes it a safe bound for the pruning.
  std::atomic<std::size_t> next{0};
  std::vector<double> chord(patches_.size(), 0.0);
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < patches_.size();) {
      const Patch& patch = *patches_[i];
      for (std::size_t t = 0; t < patch.data->triangles.size(); ++t) {
        const auto& tri = patch.data->triangles[t];
        const auto& uv = patch.data->cornerUV[t];
        const Vec3 c = (patch.points[tri[0]] + patch.points[tri[1]] + patch.points[tri[2]]) / 3.0;
        const Vec2 hint = (uv[0] + uv[1] + uv[2]) / 3.0;
        chord[i] = std::max(chord[i], (patch.surface->closestPoint(c, &hint).x - c).norm());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  maxChord_ = 0.0;
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    patches_[i]->chord = 1.5 * chord[i] + 1e-9 * model_.box.diagonal();
    maxChord_ = std::max(maxChord_, patches_[i]->chord);
  }
}

CadReference::~CadReference() = default;

std::size_t CadReference::fineTriangles() const {
  std::size_t n = 0;
  for (const auto& p : patches_) n += p->data->triangles.size();
  return n;
}

SurfacePoint CadReference::closestPoint(const Vec3& p, const Vec2* /*hint*/) const {
  return closest(p, nullptr);
}

SurfacePoint CadReference::closestPointFacing(const Vec3& p, const Vec3& facing) const {
  return closest(p, &facing);
}

std::array<Vec3, 3> CadReference::cornerNormals(const Vec3& a, const Vec3& b, const Vec3& c) const {
  const Vec3 n = (b - a).cross(c - a);
  const Vec3 facing = n.squaredNorm() > 0.0 ? n.normalized() : Vec3::Zero();
  const Vec3 centroid = (a + b + c) / 3.0;
  std::size_t best = 0;
  closest(centroid, n.squaredNorm() > 0.0 ? &facing : nullptr, &best);
  // The centroid alone can pick the wrong patch: a triangle across a fillet
  // narrower than itself has its centroid nearer the face beside it. The patch
  // the triangle lies on is the one nearest its centroid and edge midpoints
  // together, among those that could be (boxes within reach of the triangle).
  const Vec3 probes[] = {centroid, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0};
  const double reach =
      std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()}) +
      (closest(centroid, nullptr).x - centroid).norm() + 2.0 * maxChord_;
  auto project = [](const Patch& patch, const Vec3& x) {
    const TriangleTree::Hit hit = patch.tree->closest(x);
    const auto& uv = patch.data->cornerUV[hit.triangle];
    const Vec2 hint =
        hit.barycentric[0] * uv[0] + hit.barycentric[1] * uv[1] + hit.barycentric[2] * uv[2];
    return patch.surface->closestPoint(x, &hint);
  };
  const std::size_t centroidPatch = best;
  double bestSum = std::numeric_limits<double>::infinity();
  const double tie = 4.0 * kCoincidentTolerance * model_.box.diagonal();
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    const BoundingBox& box = patches_[i]->box;
    if ((box.min - centroid).cwiseMax(centroid - box.max).cwiseMax(0.0).norm() > reach) continue;
    double sum = 0.0;
    for (const Vec3& x : probes) sum += (project(*patches_[i], x).x - x).norm();
    // Within the tie, the patch found for the centroid (facing the triangle) stays.
    if (sum < bestSum - tie || (i == centroidPatch && sum <= bestSum + tie)) {
      bestSum = sum;
      best = i;
    }
  }
  const Patch& patch = *patches_[best];
  std::array<Vec3, 3> normals;
  const Vec3* corners[] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) normals[i] = project(patch, *corners[i]).n;
  return normals;
}

SurfacePoint CadReference::closest(const Vec3& p, const Vec3* facing, std::size_t* patchOut) const {
  // Nearest fine-mesh points per patch (pruned by the patch boxes), then exact
  // projections from them, nearest fine mesh first; a patch whose fine mesh is
  // farther than the best exact distance plus its chord cannot win. The answer
  // is the nearest exact point, and with `facing`, of those within `tie` of it
  // the one whose normal is nearest `facing`; equal ones go to the lower patch.
  // So it depends neither on the order of the patches nor on the threads.
  struct Box {
    double distance;  // lower bound of the patch's distance
    std::size_t patch;
  };
  struct Candidate {
    std::size_t patch;
    double distance;  // fine-mesh distance, then exact distance
    TriangleTree::Hit hit;
    SurfacePoint point;
  };
  thread_local std::vector<Box> order;
  thread_local std::vector<Candidate> hits;
  order.clear();
  hits.clear();
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    const BoundingBox& b = patches_[i]->box;
    order.push_back({(b.min - p).cwiseMax(p - b.max).cwiseMax(0.0).norm(), i});
  }
  const double tie = facing ? kCoincidentTolerance * model_.box.diagonal() : 0.0;
  // Only the few boxes within the bound are ever taken, so they come off a heap:
  // sorting all of block.stp's 533 boxes per query was 80% of its judge's time.
  const auto fartherBox = [](const Box& a, const Box& b) {
    return a.distance > b.distance || (a.distance == b.distance && a.patch > b.patch);
  };
  std::make_heap(order.begin(), order.end(), fartherBox);
  double best = std::numeric_limits<double>::infinity();
  for (auto end = order.end(); end != order.begin(); --end) {
    std::pop_heap(order.begin(), end, fartherBox);
    const Box& c = *(end - 1);
    const double bound = best + 2.0 * maxChord_ + tie;
    if (c.distance > bound) break;
    Candidate h{c.patch, 0.0, patches_[c.patch]->tree->closest(p, bound * bound), {}};
    if (h.hit.triangle < 0) continue;
    h.distance = std::sqrt(h.hit.squaredDistance);
    best = std::min(best, h.distance);
    hits.push_back(h);
  }
  std::sort(hits.begin(), hits.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.patch < b.patch);
  });
  double nearest = std::numeric_limits<double>::infinity();
  std::size_t projected = 0;
  for (Candidate& c : hits) {
    const Patch& patch = *patches_[c.patch];
    if (c.distance - patch.chord > nearest + tie) continue;
    const auto& uv = patch.data->cornerUV[c.hit.triangle];
    const Vec2 hint =
        c.hit.barycentric[0] * uv[0] + c.hit.barycentric[1] * uv[1] + c.hit.barycentric[2] * uv[2];
    c.point = patch.surface->closestPoint(p, &hint);
    c.distance = (c.point.x - p).norm();
    nearest = std::min(nearest, c.distance);
    hits[projected++] = c;
  }
  const Candidate* answer = nullptr;
  for (std::size_t i = 0; i < projected; ++i) {
    const Candidate& c = hits[i];
    if (c.distance > nearest + tie) continue;
    if (!answer) {
      answer = &c;
      continue;
    }
    const double facingC = facing ? c.point.n.dot(*facing) : 0.0;
    const double facingA = facing ? answer->point.n.dot(*facing) : 0.0;
    if (facingC != facingA ? facingC > facingA
                           : (c.distance != answer->distance ? c.distance < answer->distance
                                                             : c.patch < answer->patch))
      answer = &c;
  }
  if (!answer) return SurfacePoint{};
  if (patchOut) *patchOut = answer->patch;
  return answer->point;
}

std::vector<WeightedPoint> CadReference::sample(std::size_t count) const {
  // k^2 sub-triangles per fine triangle, k from its share of the total area.
  struct Job {
    std::size_t patch, triangle;
    int k;
    double area;
    std::size_t first;
  };
  std::vector<Job> jobs;
  double total = 0.0;
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    const auto& pts = patches_[i]->points;
    for (std::size_t t = 0; t < patches_[i]->data->triangles.size(); ++t) {
      const auto& tri = patches_[i]->data->triangles[t];
      const double a = 0.5 * (pts[tri[1]] - pts[tri[0]]).cross(pts[tri[2]] - pts[tri[0]]).norm();
      jobs.push_back({i, t, 1, a, 0});
      total += a;
    }
  }
  std::size_t n = 0;
  for (Job& j : jobs) {
    j.k = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count) * j.area /
                                                           std::max(total, 1e-300)))));
    j.first = n;
    n += static_cast<std::size_t>(j.k * j.k);
  }
  std::vector<WeightedPoint> out(n);
  std::vector<char> onFace(n, 0);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < jobs.size();) {
      const Job& job = jobs[j];
      const Patch& patch = *patches_[job.patch];
      const auto& tri = patch.data->triangles[job.triangle];
      const auto& uv = patch.data->cornerUV[job.triangle];
      const double w = job.area / (job.k * job.k);
      std::size_t slot = job.first;
      for (int a = 0; a < job.k; ++a)
        for (int b = 0; a + b < job.k; ++b)
          for (int up = 0; up < (a + b <= job.k - 2 ? 2 : 1); ++up) {
            const double s = up ? 2.0 / 3.0 : 1.0 / 3.0;
            const double u = (a + s) / job.k, v = (b + s) / job.k;
            const Vec3 x = (1 - u - v) * patch.points[tri[0]] + u * patch.points[tri[1]] +
                           v * patch.points[tri[2]];
            const Vec2 hint = (1 - u - v) * uv[0] + u * uv[1] + v * uv[2];
            const SurfacePoint q = patch.surface->closestPoint(x, &hint);
            onFace[slot] = patch.surface->inside(q.uv);
            out[slot++] = {q.x, w};
          }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads_; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  // The guide mesh's chords cross its trim curves: along a hole they cut into
  // it, and the projections of the samples there land on the untrimmed surface,
  // in the hole, up to the guide's chord error from the face (crankarm.brep:
  // 0.094 from a mesh whose every point was within 0.025 of the face, and more
  // at 128,000 triangles than at 32,000). Only samples on the face count.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (onFace[i]) out[kept++] = out[i];
  out.resize(kept);
  return out;
}

JudgeReference CadReference::reference() const {
  JudgeReference r;
  r.name = path_;
  r.surface = this;
  r.box = model_.box;
  r.parameterHints = false;
  r.sample = [this](std::size_t count) { return sample(count); };
  r.closestFacing = [this](const Vec3& x, const Vec3& facing) {
    return closestPointFacing(x, facing);
  };
  r.cornerNormals = [this](const Vec3& a, const Vec3& b, const Vec3& c) {
    return cornerNormals(a, b, c);
  };
  return r;
}

}  // namespace remesh6d
