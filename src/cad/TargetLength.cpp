#include "cad/TargetLength.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "cad/TriangleEstimate.hpp"
#include "metric/Metric6D.hpp"

namespace remesh6d {

double targetLengthForCount(const std::vector<std::unique_ptr<PatchJob>>& jobs,
                            const std::vector<std::unique_ptr<PatchClearance>>& clearances,
                            const RemeshOptions& used, long targetTriangles, int threads) {
  // n equilateral 6D triangles of side L cover the 6D area: A6 = n sqrt(3)/4 L^2,
  // where the local target is L; thin faces and short curves make it smaller
  // there, which TriangleEstimate foresees.
  const Metric6D metric(used.normalWeight());
  std::vector<std::vector<PatchClearance::Sample>> samples(jobs.size());
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    samples[i] = gmshCall("surface " + std::to_string(jobs[i]->patch().tag),
                          [&] { return clearances[i]->samples(); });
  });
  // A curve is spaced as its narrowest and its 6D-longest side need.
  struct Along {
    double clearance, step, length;
  };
  std::map<std::pair<int, int>, Along> along;
  for (const auto& list : samples)
    for (const auto& s : list) {
      const auto [it, fresh] = along.emplace(std::make_pair(s.curve, s.index),
                                             Along{s.clearance, s.step, s.curveLength});
      if (fresh) continue;
      it->second.clearance = std::min(it->second.clearance, s.clearance);
      it->second.step = std::max(it->second.step, s.step);
      it->second.length = std::max(it->second.length, s.curveLength);
    }
  std::vector<TriangleEstimate::Patch> patches(jobs.size());
  double area6 = 0.0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const CadPatch& p = jobs[i]->patch();
    for (std::size_t f = 0; f < p.triangles.size(); ++f) {
      const auto& tri = p.triangles[f];
      TriangleEstimate::Triangle e;
      for (int k = 0; k < 3; ++k) {
        e.x[k] = p.nodes[tri[k]].x;
        e.n[k] = jobs[i]->surface().evaluate(p.cornerUV[f][k]).n;
      }
      e.area6 = metric.area(e.x[0], e.n[0], e.x[1], e.n[1], e.x[2], e.n[2]);
      area6 += e.area6;
      patches[i].triangles.push_back(e);
    }
    for (const auto& s : samples[i]) {
      const Along& a = along.at({s.curve, s.index});
      patches[i].sources.push_back(
          TriangleEstimate::Source{s.x, s.n, a.clearance, s.step, a.step, a.length});
    }
  }
  const double n = static_cast<double>(targetTriangles);
  const double plain = std::sqrt(area6 / (n * std::sqrt(3.0) / 4.0));
  const TriangleEstimate estimate(std::move(patches), used);
  return estimate.targetLengthFor(n, plain);
}

}  // namespace remesh6d
