#include "cad/PatchStage.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace remesh6d {

PatchJob::PatchJob(const CadPatch& patch, const CadModelData& model)
    : patch_(&patch), model_(&model), surface_(std::make_unique<GmshSurface>(patch)) {}

std::map<int, std::vector<CurveNode>> PatchJob::conform(const CurveTargets& targets) {
  const CadPatch& p = *patch_;
  if (!built_) {
    std::vector<TriMesh::Vertex> vertices;
    vertices.reserve(p.nodes.size());
    std::unordered_map<std::size_t, TriMesh::Index> local;
    for (const auto& n : p.nodes) {
      const SurfacePoint s = surface_->evaluate(n.uv);
      local[n.id] = static_cast<TriMesh::Index>(vertices.size());
      vertices.push_back(TriMesh::makeVertex(n.x, s.n, n.uv, n.dim < 2 ? static_cast<int>(n.id) : -1));
    }
    std::vector<std::array<TriMesh::Index, 3>> triangles(p.triangles.begin(), p.triangles.end());
    mesh_.build(std::move(vertices), triangles);
    for (const auto& c : model_->curves) {
      if (c.degenerate || c.nodes.size() < 2) continue;
      if (std::find(p.curves.begin(), p.curves.end(), c.tag) == p.curves.end()) continue;
      std::vector<TriMesh::Index> chain;
      for (std::size_t id : c.nodes) {
        const auto it = local.find(id);
        if (it == local.end()) break;
        chain.push_back(it->second);
      }
      // A curve only touching the patch at a point has no chain here.
      if (chain.size() != c.nodes.size()) continue;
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
        t = tOfOld.count(next[i]) ? tOfOld[next[i]] : 0.0;
        kept[tag].push_back(CurveNode{x, t});
      }
      nextT.push_back(t);
    }
    chain = std::move(next);
    chainT_[tag] = std::move(nextT);
  }
  return kept;
}

RemeshStats PatchJob::remesh(const RemeshOptions& options) {
  // CAD points stay: they are corners of the patch (conformChain locked the
  // chains; a pole or an isolated point has no chain).
  std::unordered_set<std::size_t> pointNodes;
  for (const auto& pt : model_->points) pointNodes.insert(pt.node);
  for (TriMesh::Index v = 0; v < mesh_.vertexSlots(); ++v)
    if (mesh_.vertexAlive(v) && mesh_.vertex(v).tag >= 0 &&
        pointNodes.count(static_cast<std::size_t>(mesh_.vertex(v).tag)))
      mesh_.lockVertex(v);
  return remeshPatch(mesh_, *surface_, options);
}

}  // namespace remesh6d
