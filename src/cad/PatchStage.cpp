#include "cad/PatchStage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "cad/FoldRetryRounds.hpp"
#include "cad/GmshCurve.hpp"
#include "judge/MeshJudge.hpp"
#include "metric/Metric6D.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {

namespace {

// A trimmed face can touch itself at a vertex (cyl_seam_loop.brep: a hole whose
// two loops meet on the seam at one point): glued along the seam, that vertex
// has two separate fans of triangles, which no half-edge mesh accepts. Each
// extra fan gets its own copy of the vertex (same position, so the stitcher
// maps both back to the one Gmsh node).
void splitPinchedVertices(std::vector<TriMesh::Vertex>& vertices,
                          std::vector<std::array<TriMesh::Index, 3>>& triangles,
                          std::unordered_map<std::size_t, std::vector<TriMesh::Index>>& copies) {
  std::vector<std::vector<std::size_t>> incident(vertices.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (TriMesh::Index v : triangles[f]) incident[static_cast<std::size_t>(v)].push_back(f);
  const std::size_t original = vertices.size();
  for (std::size_t v = 0; v < original; ++v) {
    const auto& faces = incident[v];
    if (faces.size() < 2) continue;
    // Union-find of the faces around v joined by an edge (v, w).
    std::vector<std::size_t> parent(faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto root = [&](std::size_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    std::map<TriMesh::Index, std::size_t> byOther;
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (TriMesh::Index w : triangles[faces[i]]) {
        if (w == static_cast<TriMesh::Index>(v)) continue;
        const auto [it, fresh] = byOther.emplace(w, i);
        if (!fresh) parent[root(i)] = root(it->second);
      }
    std::map<std::size_t, TriMesh::Index> vertexOfGroup;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const std::size_t g = root(i);
      if (!vertexOfGroup.count(g)) {
        if (vertexOfGroup.empty()) {
          vertexOfGroup[g] = static_cast<TriMesh::Index>(v);
        } else {
          vertexOfGroup[g] = static_cast<TriMesh::Index>(vertices.size());
          vertices.push_back(vertices[v]);
          if (vertices[v].tag >= 0)
            copies[static_cast<std::size_t>(vertices[v].tag)].push_back(vertexOfGroup[g]);
        }
      }
      for (TriMesh::Index& corner : triangles[faces[i]])
        if (corner == static_cast<TriMesh::Index>(v)) corner = vertexOfGroup[g];
    }
  }
}

// A curve's first edge at a CAD point may be this many times the finest curve
// edge there: the ratio that halving leaves between the edges along the curve.
constexpr double kNeedleSideRatio = 2.0;

// A stranded needle's curve edge is halved while longer than this many times the
// needle's height on it (PatchJob::strandedNeedleEdges).
constexpr double kStrandSideRatio = 2.0;

// The retry of a patch whose triangles cross: splits may not make faces more
// than the inversion angle less this (80 degrees at the default 90) off the
// surface normal. With the stricter rule on every
// patch of the 20 models (default options), 5 degrees left block.stp 24
// crossing pairs inside patches and fridge_opened 17, 10 left none, 15 left
// fridge_opened 7 (measured).
constexpr double kFoldRetryGuardDeg = 10.0;
// At most this many retries guarded only where triangles crossed, each adding
// the boxes of the crossing triangles the one before left; they stop when none
// are left or no fewer triangles cross than before.
constexpr int kFoldRetryLocalRounds = 3;
// The boxes are the crossing triangles' own bounding boxes, grown only by this
// fraction of their longest edge so that a triangle lying in a coordinate plane
// still has a box that its split midpoints fall in. Grown by the whole longest
// edge the boxes guarded block.stp's long fillet edges again (0.56 off the
// surface), by a quarter of it 0.027 against 0.037 (docs/method.md).
constexpr double kGuardBoxMargin = 1e-6;

// The bounding boxes of the crossing triangles: where a retry guards its splits.
std::vector<GuardBox> boxesAround(const TriangleSoup& soup,
                                  const std::vector<std::array<int, 2>>& pairs) {
  std::set<int> triangles;
  for (const auto& p : pairs) triangles.insert(p.begin(), p.end());
  std::vector<GuardBox> boxes;
  for (const int t : triangles) {
    const Vec3 &a = soup.points[soup.triangles[t][0]], &b = soup.points[soup.triangles[t][1]],
               &c = soup.points[soup.triangles[t][2]];
    const double margin =
        kGuardBoxMargin * std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    boxes.push_back(
        {a.cwiseMin(b).cwiseMin(c).array() - margin, a.cwiseMax(b).cwiseMax(c).array() + margin});
  }
  return boxes;
}

// How a retry of a patch with crossing triangles compares: fewest crossings,
// then fewest edges SAMPLING left over 1.5 L (the guard's unsplit edges, off the
// surface at their middle), then most good triangles.
struct RetryOutcome {
  long crossings, inverted, tooLong;
  double good;  // share of triangles with a smallest 6D angle >= theta_min / 2
  bool betterThan(const RetryOutcome& o) const {
    if (crossings != o.crossings) return crossings < o.crossings;
    if (tooLong != o.tooLong) return tooLong < o.tooLong;
    return good > o.good;
  }
};

// l[i]: the squared 6D side of face f from its vertex i to vertex i + 1.
void squaredSides(const TriMesh& mesh, const Metric6D& metric, TriMesh::Index f, double l[3]) {
  const auto t = mesh.faceVertices(f);
  for (int i = 0; i < 3; ++i)
    l[i] = metric.squaredLength(mesh.position(t[i]), mesh.normal(t[i]),
                                mesh.position(t[(i + 1) % 3]), mesh.normal(t[(i + 1) % 3]));
}

}  // namespace

PatchJob::PatchJob(const CadPatch& patch, const CadModelData& model)
    : patch_(&patch), model_(&model), surface_(std::make_unique<GmshSurface>(patch)) {
  for (const auto& pt : model.points) pointNodes_.insert(pt.node);
}

std::map<int, std::vector<CurveNode>> PatchJob::conform(const CurveTargets& targets) {
  const CadPatch& p = *patch_;
  if (!built_) {
    std::vector<TriMesh::Vertex> vertices;
    vertices.reserve(p.nodes.size());
    std::unordered_map<std::size_t, TriMesh::Index> local;
    for (const auto& n : p.nodes) {
      const SurfacePoint s = surface_->evaluate(n.uv);
      local[n.id] = static_cast<TriMesh::Index>(vertices.size());
      vertices.push_back(
          TriMesh::makeVertex(n.x, s.n, n.uv, n.dim < 2 ? static_cast<int>(n.id) : -1));
    }
    std::vector<std::array<TriMesh::Index, 3>> triangles(p.triangles.begin(), p.triangles.end());
    // Copies of each Gmsh node: more than one where the face pinches at a vertex.
    std::unordered_map<std::size_t, std::vector<TriMesh::Index>> copies;
    for (const auto& [id, v] : local) copies[id].push_back(v);
    splitPinchedVertices(vertices, triangles, copies);
    mesh_.build(std::move(vertices), triangles);

    // Which copy of a node a chain goes through: the one with an edge to its
    // neighbour in the chain.
    std::set<std::pair<TriMesh::Index, TriMesh::Index>> edges;
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        edges.insert({t[k], t[(k + 1) % 3]});
        edges.insert({t[(k + 1) % 3], t[k]});
      }
    for (const auto& c : model_->curves) {
      if (c.degenerate || c.nodes.size() < 2) continue;
      if (std::find(p.curves.begin(), p.curves.end(), c.tag) == p.curves.end()) continue;
      std::vector<TriMesh::Index> chain;
      bool complete = true;
      for (std::size_t id : c.nodes)
        if (!copies.count(id)) complete = false;
      // A curve only touching the patch at a point has no chain here.
      if (!complete) continue;
      for (std::size_t i = 0; i < c.nodes.size(); ++i) {
        const auto& mine = copies[c.nodes[i]];
        TriMesh::Index pick = mine[0];
        if (mine.size() > 1) {
          const std::size_t j = i + 1 < c.nodes.size() ? i + 1 : i - 1;
          for (TriMesh::Index candidate : mine)
            for (TriMesh::Index other : copies[c.nodes[j]])
              if (edges.count({candidate, other})) pick = candidate;
        }
        chain.push_back(pick);
      }
      chains_[c.tag] = chain;
      chainT_[c.tag] = c.t;
    }
    built_ = true;
  }

  std::map<int, std::vector<CurveNode>> kept;
  for (auto& [tag, chain] : chains_) {
    const auto target = targets.find(tag);
    if (target == targets.end()) continue;
    const std::vector<double>& oldT = chainT_[tag];
    std::unordered_map<TriMesh::Index, double> tOfOld;
    for (std::size_t i = 0; i < chain.size(); ++i) tOfOld.emplace(chain[i], oldT[i]);
    std::vector<TriMesh::Index> next = conformChain(mesh_, *surface_, chain, oldT, target->second);

    // t of each new chain vertex: a target node (same position) or a kept old one.
    std::vector<double> nextT;
    for (std::size_t i = 0; i < next.size(); ++i) {
      const Vec3& x = mesh_.position(next[i]);
      double t = 0.0;
      bool found = false;
      for (const auto& n : target->second)
        if (n.x == x) {
          t = n.t;
          found = true;
          break;
        }
      // A closed curve's end vertex is its start: take the t of its position in the chain.
      if (found && i + 1 == next.size() && next.size() > 1 && next.front() == next.back())
        t = target->second.back().t;
      if (!found) {
        const auto old = tOfOld.find(next[i]);
        t = old != tOfOld.end() ? old->second
                                : parameterOn(tag, x, nextT.empty() ? nullptr : &nextT.back());
        kept[tag].push_back(CurveNode{x, t});
      }
      nextT.push_back(t);
    }
    chain = std::move(next);
    chainT_[tag] = std::move(nextT);
  }
  return kept;
}

double PatchJob::parameterOn(int tag, const Vec3& x, const double* hint) const {
  const auto curve = std::find_if(model_->curves.begin(), model_->curves.end(),
                                  [&](const CadCurve& c) { return c.tag == tag; });
  if (curve == model_->curves.end()) return hint ? *hint : 0.0;
  return GmshCurve(*curve).closestPoint(x, hint).t;
}

RemeshStats PatchJob::remesh(const RemeshOptions& options) {
  // CAD points stay: they are corners of the patch (conformChain locked the
  // chains; a pole or an isolated point has no chain).
  for (TriMesh::Index v = 0; v < mesh_.vertexSlots(); ++v)
    if (mesh_.vertexAlive(v) && isCadPoint(v)) mesh_.lockVertex(v);
  // conformChain split the coarse initial boundary edges at the curve nodes:
  // each split edge left a fan from the opposite vertex, and where one still
  // folded (the walk in conformChain could not clear it) FLIPEDGES on every
  // edge first turns the fans into a triangulation of the curve nodes. Only
  // then: on the small fillet of cylinder_small_fillet the extra pass lowers
  // the share of good triangles from 94% to 85% (measured).
  std::map<int, std::vector<Vec3>> chainX;
  for (const auto& [tag, chain] : chains_)
    for (const TriMesh::Index v : chain) chainX[tag].push_back(mesh_.position(v));
  RemeshStats stats;
  const QualitySummary start = summarizeQuality(mesh_, options.normalWeight(), options.targetLength,
                                                surface_.get(), options.inversionAngleDeg);
  if (start.inverted > 0) stats = flipAllEdges(mesh_, *surface_, options);
  stats += remeshUncrossed(options);
  findChains(chainX);
  return stats;
}

RemeshStats PatchJob::remeshUncrossed(const RemeshOptions& options) {
  // A split across a small fillet may stand its new faces almost across the
  // surface (up to the 90-degree test), and their neighbours then fold over
  // them: triangles that cross each other inside one patch, which the normal
  // test does not see and Gmsh's volume mesher rejects (block.stp's torus
  // fillets of radius 0.5: 37 crossing pairs). Such a patch is remeshed again
  // from the same start mesh with the split rule kFoldRetryGuardDeg stricter:
  // first only within the bounding boxes of the crossing triangles (growing by
  // the crossings each retry leaves), then on the whole patch. Of the results
  // with no more inverted faces than the first, the best RetryOutcome is kept.
  // The stricter rule on every patch of the 20 models left 106 of them below
  // the quality asked instead of 101, and on a whole patch it leaves edges
  // along a fillet unsplit: block.stp's surface 326 ended 0.54 off the surface,
  // 0.04 with the boxes (docs/method.md).
  const TriMesh startMesh = mesh_;
  RemeshStats result = remeshPatch(mesh_, *surface_, options);
  const TriangleSoup soup = soupOf(mesh_);
  const std::vector<std::array<int, 2>> pairs = crossingPairs(soup);
  if (!pairs.empty()) {
    const auto outcome = [&](long crossings) {
      std::vector<double> angles;
      const QualitySummary q = summarizeQuality(mesh_, options.normalWeight(), options.targetLength,
                                                surface_.get(), options.inversionAngleDeg, &angles);
      return RetryOutcome{crossings, q.inverted, q.edgesTooLong,
                          goodShare(angles, options.minAngleDeg)};
    };
    const RetryOutcome first = outcome(static_cast<long>(pairs.size()));
    RetryOutcome best = first;
    TriMesh kept = std::move(mesh_);  // each retry starts from startMesh
    // Returns the boxes of the triangles that still cross in its result; none
    // as well when it threw.
    const auto retry = [&](const std::vector<GuardBox>& boxes) {
      RemeshOptions guarded = options;
      guarded.splitGuardDeg = kFoldRetryGuardDeg;
      guarded.splitGuardBoxes = boxes;
      mesh_ = startMesh;
      try {
        const RemeshStats stats = remeshPatch(mesh_, *surface_, guarded);
        const TriangleSoup retried = soupOf(mesh_);
        const std::vector<std::array<int, 2>> left = crossingPairs(retried);
        const RetryOutcome o = outcome(static_cast<long>(left.size()));
        if (o.inverted <= first.inverted && o.betterThan(best)) {
          std::swap(kept, mesh_);  // no copy, and nothing that throws between the three
          best = o;
          result = stats;
        }
        return boxesAround(retried, left);
      } catch (...) {  // a failed Gmsh query (a std::string) or any other: the result before stands
        return std::vector<GuardBox>{};
      }
    };
    runFoldRetryRounds(boxesAround(soup, pairs), kFoldRetryLocalRounds, retry);
    mesh_ = std::move(kept);
    result.foldRetries = 1;
  }
  return result;
}

void PatchJob::findChains(const std::map<int, std::vector<Vec3>>& positions) {
  std::map<std::array<double, 3>, std::vector<TriMesh::Index>> at;
  for (TriMesh::Index v = 0; v < mesh_.vertexSlots(); ++v)
    if (mesh_.vertexAlive(v) && mesh_.isLocked(v)) {
      const Vec3& x = mesh_.position(v);
      at[{x[0], x[1], x[2]}].push_back(v);
    }
  for (auto& [tag, chain] : chains_) {
    const std::vector<Vec3>& xs = positions.at(tag);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto found = at.find({xs[i][0], xs[i][1], xs[i][2]});
      if (found == at.end())
        throw std::runtime_error("surface " + std::to_string(patch_->tag) + ": a node of curve " +
                                 std::to_string(tag) + " left its chain while remeshing");
      chain[i] = found->second.front();
    }
    // A pinched vertex has copies at one place: the one joined to its chain
    // neighbour (the next one for the first node, as when the chains were built).
    const auto joined = [&](TriMesh::Index a, TriMesh::Index b) {
      return mesh_.findHalfedge(a, b) != TriMesh::kInvalid ||
             mesh_.findHalfedge(b, a) != TriMesh::kInvalid;
    };
    for (std::size_t i = 0; i < chain.size() && chain.size() > 1; ++i) {
      const auto& copies = at.at({xs[i][0], xs[i][1], xs[i][2]});
      if (copies.size() < 2) continue;
      const TriMesh::Index neighbour = i > 0 ? chain[i - 1] : chain[1];
      for (const TriMesh::Index c : copies)
        if (joined(neighbour, c)) chain[i] = c;
    }
  }
}

bool PatchJob::conformsTo(const CurveTargets& targets, const std::set<int>& curves) const {
  for (const auto& [tag, chain] : chains_) {
    if (!curves.count(tag)) continue;
    const auto target = targets.find(tag);
    if (target == targets.end()) continue;
    if (target->second.size() != chain.size()) return false;
    for (std::size_t i = 0; i < chain.size(); ++i)
      if (mesh_.position(chain[i]) != target->second[i].x) return false;
  }
  return true;
}

PatchJob::BadKind PatchJob::badKind(TriMesh::Index f, const Metric6D& metric, double badCos,
                                    int* corner) const {
  const auto t = mesh_.faceVertices(f);
  double l[3];  // l[i]: squared 6D side from t[i] to t[i + 1], opposite t[i + 2]
  squaredSides(mesh_, metric, f, l);
  if (Metric6D::minAngleCosineFromSquares(l[0], l[1], l[2]) <= badCos) return BadKind::kGood;
  // The smallest angle is at the corner opposite the shortest side; forced
  // when that corner is a CAD point between two curve edges of the patch.
  const int shortest = l[0] <= l[1] && l[0] <= l[2] ? 0 : (l[1] <= l[2] ? 1 : 2);
  const int c = (shortest + 2) % 3;
  if (corner) *corner = c;
  const TriMesh::Index out = 3 * f + c, in = TriMesh::prev(out);
  if (isCadPoint(t[c]) && mesh_.isLockedEdge(out) && mesh_.isLockedEdge(in) &&
      cornerCosine(t[c], t[(c + 1) % 3], t[(c + 2) % 3], metric) > badCos)
    return BadKind::kAtSharpCorner;
  if (mesh_.isLocked(t[0]) && mesh_.isLocked(t[1]) && mesh_.isLocked(t[2]))
    return BadKind::kOnCurves;
  return BadKind::kInside;
}

std::vector<CoarseBall> PatchJob::foldedCorners(double hmin) const {
  std::vector<CoarseBall> out;
  for (const CadPatch::Node& node : patch_->nodes) {
    if (node.dim != 0) continue;
    // 0 is a pole or an apex: the zero normal of a conical point handles those.
    const double sine = surface_->derivativeSine(node.uv);
    if (sine > 0 && sine < kFoldedSine) out.push_back(CoarseBall{node.x, 2.0 * hmin, hmin});
  }
  return out;
}

BadTriangles PatchJob::badTriangles(const RemeshOptions& options) const {
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  BadTriangles bad;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    switch (badKind(f, metric, badCos, nullptr)) {
      case BadKind::kGood:
        break;
      case BadKind::kAtSharpCorner:
        ++bad.atSharpCorners;
        break;
      case BadKind::kOnCurves:
        ++bad.onCurves;
        break;
      case BadKind::kInside:
        ++bad.inside;
        break;
    }
  }
  return bad;
}

double PatchJob::cornerCosine(TriMesh::Index point, TriMesh::Index a, TriMesh::Index b,
                              const Metric6D& metric) const {
  // A point of the curve along the chain edge point-v, at a thousandth of the
  // edge's parameter span from the point: chords that short turn with the
  // tangents (a chord of a whole edge can close a corner of 16 degrees to 14).
  const auto nearPoint = [&](TriMesh::Index v, Vec3& x, Vec3& n) {
    for (const auto& [tag, chain] : chains_) {
      const std::vector<double>& ts = chainT_.at(tag);
      const std::size_t last = chain.size() - 1;
      double tp = 0.0, tv = 0.0;
      if (chain.size() > 1 && chain[0] == point && chain[1] == v) {
        tp = ts[0];
        tv = ts[1];
      } else if (chain.size() > 1 && chain[last] == point && chain[last - 1] == v) {
        tp = ts[last];
        tv = ts[last - 1];
      } else {
        continue;
      }
      x = GmshCurve::pointAt(tag, tp + 1e-3 * (tv - tp));
      const Vec2 hint = surface_->blendParameters(mesh_.vertex(point).uv, mesh_.vertex(v).uv, 1e-3);
      n = surface_->closestPoint(x, &hint).n;
      return true;
    }
    return false;
  };
  // Unknown (no chain ends there, a curve missing): a straight corner, so that
  // the triangle counts against its patch; the triangle's own sides would be
  // the chords this measure is there to replace.
  constexpr double kUnknown = -1.0;
  Vec3 xa, na, xb, nb;
  if (!nearPoint(a, xa, na) || !nearPoint(b, xb, nb)) return kUnknown;
  const Vec3 &xp = mesh_.position(point), &np = mesh_.normal(point);
  const double pa = metric.squaredLength(xp, np, xa, na), pb = metric.squaredLength(xp, np, xb, nb);
  const double ab = metric.squaredLength(xa, na, xb, nb);
  if (!(pa > 0 && pb > 0)) return kUnknown;
  // At a conical point (zero normal) the lifts are taken along each side, ab
  // keeps the normals' jump while pa and pb do not, and the cosine falls below
  // -1: such a corner has no 6D angle to force, it is never excused.
  return std::clamp((pa + pb - ab) / (2.0 * std::sqrt(pa * pb)), -1.0, 1.0);
}

std::map<std::pair<TriMesh::Index, TriMesh::Index>, PatchJob::ChainEdge> PatchJob::chainEdges()
    const {
  std::map<std::pair<TriMesh::Index, TriMesh::Index>, ChainEdge> edges;
  for (const auto& [tag, chain] : chains_)
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      edges[{chain[k], chain[k + 1]}] = ChainEdge{tag, k};
      edges[{chain[k + 1], chain[k]}] = ChainEdge{tag, k};
    }
  return edges;
}

CurveEdgeSplit PatchJob::splitOf(const ChainEdge& e) const {
  const auto& chain = chains_.at(e.curve);
  const auto& ts = chainT_.at(e.curve);
  return CurveEdgeSplit{e.curve, ts[e.k], ts[e.k + 1], mesh_.position(chain[e.k]),
                        mesh_.position(chain[e.k + 1])};
}

std::vector<CurveEdgeSplit> PatchJob::needleCurveEdges(const RemeshOptions& options) const {
  const auto chainEdgeOf = chainEdges();
  const Metric6D metric(options.normalWeight());
  // Per corner: its shortest chain edge (6D).
  std::unordered_map<TriMesh::Index, double> finestChainEdge;
  for (const auto& [tag, chain] : chains_)
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const TriMesh::Index a = chain[k], b = chain[k + 1];
      const double len =
          metric.length(mesh_.position(a), mesh_.normal(a), mesh_.position(b), mesh_.normal(b));
      for (const TriMesh::Index v : {a, b})
        if (isCadPoint(v)) {
          const auto [it, fresh] = finestChainEdge.emplace(v, len);
          if (!fresh) it->second = std::min(it->second, len);
        }
    }
  const double badCos = options.badAngleCosine();
  const double shortest = std::max(options.minEdgeLength, 1e-9 * options.targetLength);
  std::vector<CurveEdgeSplit> out;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    const auto t = mesh_.faceVertices(f);
    double l[3];
    squaredSides(mesh_, metric, f, l);
    if (Metric6D::minAngleCosineFromSquares(l[0], l[1], l[2]) <= badCos) continue;
    for (int i = 0; i < 3; ++i) {
      const double side = std::sqrt(l[i]);
      if (side < 2.0 * shortest) continue;  // both halves stay above the shortest edge
      // Only a curve's first edge at a CAD point, against a finer curve there:
      // along a strip narrower than the floor, which the curve stage chose not
      // to follow, every edge would be split round after round (fridge_opened:
      // +64% triangles), and at a cusp (two tangent curves) at every scale.
      const TriMesh::Index a = t[i], b = t[(i + 1) % 3];
      bool mismatch = false;
      for (const TriMesh::Index corner : {a, b}) {
        if (!isCadPoint(corner)) continue;
        const auto finest = finestChainEdge.find(corner);
        mismatch |= finest != finestChainEdge.end() && side > kNeedleSideRatio * finest->second;
      }
      if (!mismatch) continue;
      const auto e = chainEdgeOf.find({t[i], t[(i + 1) % 3]});
      if (e != chainEdgeOf.end()) out.push_back(splitOf(e->second));
    }
  }
  return out;
}

std::vector<CurveEdgeSplit> PatchJob::strandedNeedleEdges(const RemeshOptions& options) const {
  if (!belowQualityAsked(options)) return {};
  const auto chainEdgeOf = chainEdges();
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  const double shortest = std::max(options.minEdgeLength, 1e-9 * options.targetLength);
  std::vector<CurveEdgeSplit> out;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f) || badKind(f, metric, badCos, nullptr) != BadKind::kOnCurves) continue;
    const auto t = mesh_.faceVertices(f);
    double l[3];
    squaredSides(mesh_, metric, f, l);
    // Heron, from the squared sides: 16 A^2.
    const double area16 =
        2.0 * (l[0] * l[1] + l[1] * l[2] + l[2] * l[0]) - (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    int longest = -1;
    for (int i = 0; i < 3; ++i)
      if (chainEdgeOf.count({t[i], t[(i + 1) % 3]}) && (longest < 0 || l[i] > l[longest]))
        longest = i;
    if (longest < 0) continue;
    const double side = std::sqrt(l[longest]);
    if (side < 2.0 * shortest) continue;  // both halves stay above the shortest edge
    // The height over that side: 2 A / side. A zigzag across a strip of width w
    // has no angle below 26 degrees while its curve edges are at most 2 w.
    const double height = 0.5 * std::sqrt(std::max(0.0, area16)) / side;
    if (side <= kStrandSideRatio * height) continue;
    out.push_back(splitOf(chainEdgeOf.at({t[longest], t[(longest + 1) % 3]})));
  }
  return out;
}

std::vector<CurveNodeAt> PatchJob::narrowCornerNodes(const RemeshOptions& options) const {
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  // One pass: the patch's verdict (its angles as faceMinAngles measures them,
  // the forced corners set aside), the triangles at narrow CAD corners, and the
  // nodes of the other bad triangles whose corners are all curve nodes: where
  // the strip between the corner's two curves goes on narrower than its curve
  // edges are long.
  std::vector<std::pair<TriMesh::Index, int>> corners;
  std::unordered_set<TriMesh::Index> inStrip;
  long good = 0, total = 0;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    const auto t = mesh_.faceVertices(f);
    const double angle =
        metric.minAngle(mesh_.position(t[0]), mesh_.normal(t[0]), mesh_.position(t[1]),
                        mesh_.normal(t[1]), mesh_.position(t[2]), mesh_.normal(t[2])) /
        kDegree;
    ++total;
    if (angle >= 0.5 * options.minAngleDeg) ++good;
    int corner = 0;
    const BadKind kind = badKind(f, metric, badCos, &corner);
    if (kind == BadKind::kAtSharpCorner) corners.emplace_back(f, corner);
    if (kind != BadKind::kOnCurves) continue;
    for (const TriMesh::Index v : t) inStrip.insert(v);
  }
  if (anglesReached(good, total, static_cast<long>(corners.size()))) return {};
  // The chain whose first (or last) edge is point-v, when v is not its other
  // end and the edge left without v is no longer (6D, this patch's normals)
  // than the curve stage lets an edge be: the deviation from the surface stays
  // what it is elsewhere (without this bound t20_data's Hausdorff distance
  // rose 3.3 times, at its cusps).
  const double longest = kLongEdge * options.targetLength;
  const auto firstEdgeChain = [&](TriMesh::Index point, TriMesh::Index v) {
    for (const auto& [tag, chain] : chains_) {
      const std::size_t n = chain.size();
      if (n < 3) continue;
      TriMesh::Index next = TriMesh::kInvalid;
      if (chain[0] == point && chain[1] == v) next = chain[2];
      if (chain[n - 1] == point && chain[n - 2] == v) next = chain[n - 3];
      if (next == TriMesh::kInvalid) continue;
      const double merged = metric.length(mesh_.position(point), mesh_.normal(point),
                                          mesh_.position(next), mesh_.normal(next));
      return merged <= longest ? tag : -1;
    }
    return -1;
  };
  std::vector<CurveNodeAt> out;
  for (const auto& [f, c] : corners) {
    const auto t = mesh_.faceVertices(f);
    const TriMesh::Index point = t[c], a = t[(c + 1) % 3], b = t[(c + 2) % 3];
    if (!inStrip.count(a) && !inStrip.count(b)) continue;
    for (const TriMesh::Index v : {a, b}) {
      const int tag = isCadPoint(v) ? -1 : firstEdgeChain(point, v);
      if (tag >= 0) out.push_back(CurveNodeAt{tag, mesh_.position(v)});
    }
  }
  return out;
}

bool PatchJob::belowQualityAsked(const RemeshOptions& options) const {
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  long good = 0, total = 0, forced = 0;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    ++total;
    const BadKind kind = badKind(f, metric, badCos, nullptr);
    if (kind == BadKind::kGood) ++good;
    if (kind == BadKind::kAtSharpCorner) ++forced;
  }
  return !anglesReached(good, total, forced);
}

std::vector<CurveNodeAt> PatchJob::strandedCurveNodes(const RemeshOptions& options) const {
  if (!belowQualityAsked(options)) return {};
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  std::vector<TriMesh::Index> stranded;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f)
    if (mesh_.faceAlive(f) && badKind(f, metric, badCos, nullptr) == BadKind::kOnCurves)
      for (const TriMesh::Index v : mesh_.faceVertices(f))
        if (!isCadPoint(v)) stranded.push_back(v);
  if (stranded.empty()) return {};
  std::sort(stranded.begin(), stranded.end());
  stranded.erase(std::unique(stranded.begin(), stranded.end()), stranded.end());
  std::vector<CurveNodeAt> out;
  for (const auto& [tag, chain] : chains_)
    for (const TriMesh::Index v : chain)
      if (std::binary_search(stranded.begin(), stranded.end(), v))
        out.push_back(CurveNodeAt{tag, mesh_.position(v)});
  return out;
}

std::vector<TriMesh::Index> PatchJob::sharpCornerPoints(const RemeshOptions& options) const {
  const Metric6D metric(options.normalWeight());
  const double badCos = options.badAngleCosine();
  std::vector<TriMesh::Index> points;
  for (TriMesh::Index f = 0; f < mesh_.faceSlots(); ++f) {
    if (!mesh_.faceAlive(f)) continue;
    int corner = 0;
    if (badKind(f, metric, badCos, &corner) == BadKind::kAtSharpCorner)
      points.push_back(mesh_.faceVertices(f)[corner]);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

TriMesh::Index PatchJob::chainVertexAt(int curve, const Vec3& x) const {
  const auto chain = chains_.find(curve);
  if (chain == chains_.end()) return TriMesh::kInvalid;
  for (const TriMesh::Index v : chain->second)
    if (mesh_.position(v) == x) return mesh_.isBoundaryVertex(v) ? v : TriMesh::kInvalid;
  return TriMesh::kInvalid;
}

void PatchJob::slideChainVertex(int curve, TriMesh::Index v, const CurveNode& to,
                                const SurfacePoint& q) {
  const std::vector<TriMesh::Index>& chain = chains_.at(curve);
  std::vector<double>& ts = chainT_.at(curve);
  for (std::size_t i = 0; i < chain.size(); ++i)
    if (chain[i] == v) ts[i] = to.t;
  mesh_.move(v, to.x, q.n, q.uv);
}

}  // namespace remesh6d
