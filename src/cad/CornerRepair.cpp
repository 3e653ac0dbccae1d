#include "cad/CornerRepair.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "judge/MeshJudge.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {

namespace {

// What a round must not add to a patch: inverted triangles, crossing pairs.
struct Folds {
  long inverted = -1, crossings = -1;  // -1: not measured yet
  bool worseThan(const Folds& o) const { return inverted > o.inverted || crossings > o.crossings; }
};

}  // namespace

CornerRepairCounts repairCornerNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun) {
  std::map<int, const CadCurve*> curveByTag;
  for (const CadCurve& c : model.curves) curveByTag[c.tag] = &c;
  const auto measure = [&](std::size_t i) {
    Folds f;
    f.inverted = gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
      return summarizeQuality(jobs[i]->mesh(), options.normalWeight(), options.targetLength,
                              &jobs[i]->surface(), options.inversionAngleDeg)
          .inverted;
    });
    f.crossings = countSelfIntersections(soupOf(jobs[i]->mesh()));
    return f;
  };
  CornerRepairCounts counts;
  std::set<int> frozen;
  std::vector<Folds> foldsOf(jobs.size());
  while (counts.rounds < kCornerRepairRounds && counts.undone < kCornerRepairRounds) {
    // The angles alone: a patch's inverted triangles are no needle to split.
    // Triangles forced by a narrow CAD corner are not set aside here, as they
    // are in the patch's verdict: the rounds, and so the meshes, stay those
    // measured before that rule (session 12); needleCurveEdges only splits a
    // first edge longer than twice the finest at its point anyway.
    std::vector<std::vector<CurveEdgeSplit>> found(jobs.size());
    parallelFor(jobs.size(), threads, [&](std::size_t i) {
      const auto angles = faceMinAngles(jobs[i]->mesh(), options.normalWeight());
      if (!qualityReached(QualitySummary{}, angles, options.minAngleDeg))
        found[i] = jobs[i]->needleCurveEdges(options);
    });
    const CurveTargets before = targets;
    std::set<int> split;
    long splits = 0;
    for (const auto& list : found)
      for (const CurveEdgeSplit& e : list) {
        const auto curve = targets.find(e.curve);
        if (frozen.count(e.curve) || curve == targets.end() || curve->second.size() < 2) continue;
        std::vector<CurveNode>& target = curve->second;
        const double hint = 0.5 * (e.t0 + e.t1);
        const auto at = std::upper_bound(target.begin() + 1, target.end() - 1, hint,
                                         [](double v, const CurveNode& m) { return v < m.t; });
        // Only an edge of the current targets, once (both patches along a
        // curve may report it; the positions also check a closed curve's last edge).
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
    std::vector<std::size_t> rerunPatches;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (std::any_of(split.begin(), split.end(), [&](int c) { return jobs[i]->hasChain(c); }))
        rerunPatches.push_back(i);
    std::vector<PatchJob::Saved> saved(rerunPatches.size());
    parallelFor(rerunPatches.size(), threads, [&](std::size_t w) {
      saved[w] = jobs[rerunPatches[w]]->save();
      if (foldsOf[rerunPatches[w]].inverted < 0)
        foldsOf[rerunPatches[w]] = measure(rerunPatches[w]);
    });
    const std::vector<RemeshStats> statsBefore = stats;
    const std::vector<long> keptBefore = kept;
    // A round is undone when it folds a patch, when a patch kept a node that
    // changes a curve no one split (its other patch would not follow: a crack),
    // or when it throws; the curves of the patches involved are split no more.
    std::vector<char> bad(rerunPatches.size(), 0);
    std::vector<Folds> after(rerunPatches.size());
    bool failed = false;
    try {
      rerun(rerunPatches);
      parallelFor(rerunPatches.size(), threads, [&](std::size_t w) {
        const std::size_t i = rerunPatches[w];
        after[w] = measure(i);
        bad[w] = after[w].worseThan(foldsOf[i]) || !jobs[i]->conformsTo(targets, split);
      });
      const auto same = [](const std::vector<CurveNode>& a, const std::vector<CurveNode>& b) {
        return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                          [](const CurveNode& p, const CurveNode& q) { return p.x == q.x; });
      };
      for (const auto& [tag, nodes] : targets)
        if (!split.count(tag) && !same(nodes, before.at(tag))) failed = true;
    } catch (const std::exception&) {
      failed = true;
    }
    if (!failed && std::none_of(bad.begin(), bad.end(), [](char b) { return b != 0; })) {
      for (std::size_t w = 0; w < rerunPatches.size(); ++w) foldsOf[rerunPatches[w]] = after[w];
      counts.splits += splits;
      ++counts.rounds;
      continue;
    }
    ++counts.undone;
    for (std::size_t w = 0; w < rerunPatches.size(); ++w) {
      if (bad[w] || failed)
        for (const int c : jobs[rerunPatches[w]]->patch().curves) frozen.insert(c);
      jobs[rerunPatches[w]]->restore(std::move(saved[w]));
    }
    targets = before;
    stats = statsBefore;
    kept = keptBefore;
  }
  return counts;
}

}  // namespace remesh6d
