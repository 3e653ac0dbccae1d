#include "cad/CurveGrading.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "metric/Metric6D.hpp"

namespace remesh6d {

namespace {

// A curve node as seen from one patch along its curve: its normal there.
struct SideNode {
  int surface;
  Vec3 x, n;
  double size;
  double stretch = 1.0;  // 6D length over 3D length of the curve here, this side's normals
};

}  // namespace

std::map<int, GradedSizes> curveGrading(const CadModelData& model,
                                        const std::map<int, const PatchJob*>& jobs,
                                        const std::vector<std::vector<CurveNode>>& resampled,
                                        const RemeshOptions& options, int threads) {
  const Metric6D metric(options.normalWeight());
  const double shortLength = kShortEdge * options.targetLength;  // SizeField's rule
  const double floor = options.sizeFloor();
  const double none = std::numeric_limits<double>::infinity();
  // Per curve: its nodes once per side, side after side; the first pass's
  // short edges set their ends' sizes (a short CAD curve, a narrow strip).
  std::vector<std::vector<SideNode>> perCurve(model.curves.size());
  parallelFor(model.curves.size(), threads, [&](std::size_t i) {
    const CadCurve& c = model.curves[i];
    const std::vector<CurveNode>& nodes = resampled[i];
    if (nodes.size() < 2) return;
    gmshCall("curve " + std::to_string(c.tag), [&] {
      const GmshCurve curve(c);
      for (int s : c.surfaces) {
        const auto job = jobs.find(s);
        if (job == jobs.end()) continue;
        const GmshCurveSide side(c.tag, s, job->second->patch().normalSign);
        const std::size_t first = perCurve[i].size();
        for (const CurveNode& node : nodes) {
          CurvePoint p = curve.evaluate(node.t);
          p.x = node.x;
          perCurve[i].push_back(SideNode{s, node.x, side.normalAt(p), none});
        }
        SideNode* at = &perCurve[i][first];
        for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
          // Into a conical point the 6D length is not the spacing (SizeField).
          if (at[k].n.squaredNorm() == 0.0 || at[k + 1].n.squaredNorm() == 0.0) continue;
          const double l = metric.length(at[k].x, at[k].n, at[k + 1].x, at[k + 1].n);
          const double l3 = (at[k + 1].x - at[k].x).norm();
          if (l3 > 0.0) at[k].stretch = at[k + 1].stretch = l / l3;
          if (l >= shortLength) continue;
          const double size = std::max(l, floor);
          at[k].size = std::min(at[k].size, size);
          at[k + 1].size = std::min(at[k + 1].size, size);
        }
      }
      return 0;
    });
  });

  // One step further than each patch's own short edges: a node takes the size
  // graded in every patch along its curve, so that a plane's side curves,
  // refined by the cylinder beside it, refine the plane's other curves too
  // (pump_carter's face 48). Not the fixed point over the whole curve network
  // (Dijkstra through the patches): sizes from every short curve then spread
  // over the model, as1_tu_203 went from 55k to 512k triangles.
  std::map<int, GradedSizes> own;
  for (const auto& list : perCurve)
    for (const SideNode& s : list)
      if (s.size < none)
        own.try_emplace(s.surface, options.normalWeight()).first->second.add(s.x, s.n, s.size);
  for (std::size_t i = 0; i < perCurve.size(); ++i) {
    std::vector<SideNode>& list = perCurve[i];
    const std::size_t n = resampled[i].size();
    if (n == 0 || list.size() <= n) continue;
    for (SideNode& s : list)
      if (const auto it = own.find(s.surface); it != own.end())
        s.size = it->second.sizeAt(s.x, s.n, std::min(s.size, options.targetLength));
    // A size is a 6D length with one side's normals: along the curve, the other
    // side measures it longer or shorter by the ratio of their stretches (a
    // circle between a plane and a small cylinder is 3D-short for the plane).
    for (std::size_t k = 0; k < n; ++k) {
      double least = none;  // the least 3D length along the curve
      for (std::size_t e = k; e < list.size(); e += n)
        least = std::min(least, list[e].size / list[e].stretch);
      for (std::size_t e = k; e < list.size(); e += n)
        list[e].size = std::min(list[e].size, least * list[e].stretch);
    }
  }
  std::map<int, GradedSizes> graded;
  for (const auto& list : perCurve)
    for (const SideNode& s : list)
      if (s.size < options.targetLength)
        graded.try_emplace(s.surface, options.normalWeight()).first->second.add(s.x, s.n, s.size);
  return graded;
}

}  // namespace remesh6d
