#include "cad/CornerRepair.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "judge/MeshJudge.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {

CornerRepairCounts repairCornerNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    const std::function<void(const std::vector<std::size_t>&)>& rerun) {
  std::map<int, const CadCurve*> curveByTag;
  for (const CadCurve& c : model.curves) curveByTag[c.tag] = &c;
  // Inverted triangles and crossing pairs: what a round must not add to a patch.
  const auto folds = [&](std::size_t i) {
    const long inverted = gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
      return summarizeQuality(jobs[i]->mesh(), options.normalWeight(), options.targetLength,
                              &jobs[i]->surface(), options.inversionAngleDeg)
          .inverted;
    });
    return inverted + meshTopology(soupOf(jobs[i]->mesh())).selfIntersections;
  };
  CornerRepairCounts counts;
  std::set<int> frozen;
  std::vector<long> foldsOf(jobs.size(), -1);  // per patch, once measured
  for (int repair = 0; repair < kCornerRepairRounds; ++repair) {
    std::vector<std::vector<CurveEdgeSplit>> found(jobs.size());
    parallelFor(jobs.size(), threads, [&](std::size_t i) {
      const auto q = faceMinAngles(jobs[i]->mesh(), options.normalWeight());
      if (!qualityReached(QualitySummary{}, q, options.minAngleDeg))
        found[i] = jobs[i]->needleCurveEdges(options);
    });
    const CurveTargets before = targets;
    std::set<int> split;
    long splits = 0;
    for (const auto& list : found)
      for (const CurveEdgeSplit& e : list) {
        if (frozen.count(e.curve)) continue;
        auto& target = targets[e.curve];
        const double hint = 0.5 * (e.t0 + e.t1);
        const auto at = std::upper_bound(target.begin() + 1, target.end() - 1, hint,
                                         [](double v, const CurveNode& m) { return v < m.t; });
        // Only an edge of the current targets, once.
        if ((at - 1)->x != e.x0 || at->x != e.x1) continue;
        const CurvePoint mid = gmshCall("curve " + std::to_string(e.curve), [&] {
          return GmshCurve(*curveByTag.at(e.curve)).closestPoint(0.5 * (e.x0 + e.x1), &hint);
        });
        if (!(mid.t > e.t0 && mid.t < e.t1)) continue;
        target.insert(at, CurveNode{mid.x, mid.t});
        split.insert(e.curve);
        ++splits;
      }
    if (split.empty()) break;
    std::vector<std::size_t> again;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (std::any_of(split.begin(), split.end(), [&](int c) { return jobs[i]->hasChain(c); }))
        again.push_back(i);
    std::vector<PatchJob::Saved> saved(again.size());
    parallelFor(again.size(), threads, [&](std::size_t w) {
      saved[w] = jobs[again[w]]->save();
      if (foldsOf[again[w]] < 0) foldsOf[again[w]] = folds(again[w]);
    });
    const std::vector<RemeshStats> statsBefore = stats;
    rerun(again);
    std::vector<long> after(again.size());
    parallelFor(again.size(), threads, [&](std::size_t w) { after[w] = folds(again[w]); });
    std::vector<char> folded(again.size(), 0);
    for (std::size_t w = 0; w < again.size(); ++w) folded[w] = after[w] > foldsOf[again[w]];
    if (std::none_of(folded.begin(), folded.end(), [](char f) { return f != 0; })) {
      for (std::size_t w = 0; w < again.size(); ++w) foldsOf[again[w]] = after[w];
      counts.splits += splits;
      ++counts.rounds;
      continue;
    }
    ++counts.undone;
    for (std::size_t w = 0; w < again.size(); ++w) {
      if (folded[w])
        for (const int c : jobs[again[w]]->patch().curves) frozen.insert(c);
      jobs[again[w]]->restore(std::move(saved[w]));
    }
    targets = before;
    stats = statsBefore;
  }
  return counts;
}

}  // namespace remesh6d
