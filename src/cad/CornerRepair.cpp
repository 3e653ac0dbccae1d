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

// What a round must not add to a patch: inverted triangles, crossing pairs
// (folds); and, for RepairKind::fewerBad, its triangles below theta_min / 2 not
// at a narrow CAD corner.
struct PatchMeasure {
  long inverted = -1, crossings = -1;  // -1: not measured yet
  long bad = 0;
  bool foldsMore(const PatchMeasure& o) const {
    return inverted > o.inverted || crossings > o.crossings;
  }
};

// What one kind of repair does in a round: `find` runs per patch (in
// parallel), `apply` edits the targets for one finding and says whether it
// did; `fewerBad`: a round must also leave fewer bad triangles in the patches
// it reruns (none more in any), not only no new folds.
template <class Edit>
struct RepairKind {
  std::function<std::vector<Edit>(std::size_t)> find;
  std::function<bool(const Edit&, CurveTargets&)> apply;
  bool fewerBad = false;
};

// The rounds of a repair, each kept or undone whole (repairCornerNeedles).
template <class Edit>
void runRounds(const RepairKind<Edit>& kind, std::vector<std::unique_ptr<PatchJob>>& jobs,
               CurveTargets& targets, const RemeshOptions& options, int threads,
               std::vector<RemeshStats>& stats, std::vector<long>& kept,
               const std::function<void(const std::vector<std::size_t>&)>& rerun,
               CornerRepairCounts& counts) {
  const auto measure = [&](std::size_t i) {
    PatchMeasure f;
    f.inverted = gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
      if (kind.fewerBad) {
        const BadTriangles b = jobs[i]->badTriangles(options);  // queries the CAD curves
        f.bad = b.onCurves + b.inside;
      }
      return summarizeQuality(jobs[i]->mesh(), options.normalWeight(), options.targetLength,
                              &jobs[i]->surface(), options.inversionAngleDeg)
          .inverted;
    });
    f.crossings = countSelfIntersections(soupOf(jobs[i]->mesh()));
    return f;
  };
  std::set<int> frozen;
  std::vector<PatchMeasure> measured(jobs.size());  // each patch as its last kept round left it
  while (counts.rounds < kCornerRepairRounds && counts.undone < kCornerRepairRounds) {
    std::vector<std::vector<Edit>> found(jobs.size());
    parallelFor(jobs.size(), threads, [&](std::size_t i) { found[i] = kind.find(i); });
    const CurveTargets before = targets;
    std::set<int> edited;
    long edits = 0;
    for (const auto& list : found)
      for (const Edit& e : list) {
        if (frozen.count(e.curve) || !kind.apply(e, targets)) continue;
        edited.insert(e.curve);
        ++edits;
      }
    if (edited.empty()) break;
    std::vector<std::size_t> rerunPatches;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (std::any_of(edited.begin(), edited.end(), [&](int c) { return jobs[i]->hasChain(c); }))
        rerunPatches.push_back(i);
    std::vector<PatchJob::Saved> saved(rerunPatches.size());
    parallelFor(rerunPatches.size(), threads, [&](std::size_t w) {
      saved[w] = jobs[rerunPatches[w]]->save();
      if (measured[rerunPatches[w]].inverted < 0)
        measured[rerunPatches[w]] = measure(rerunPatches[w]);
    });
    const std::vector<RemeshStats> statsBefore = stats;
    const std::vector<long> keptBefore = kept;
    // A round is undone when it folds a patch, when a patch kept a node that
    // changes a curve no one edited (its other patch would not follow: a crack),
    // or when it throws; the curves of the patches involved are edited no more.
    std::vector<char> bad(rerunPatches.size(), 0);
    std::vector<PatchMeasure> after(rerunPatches.size());
    bool failed = false;
    try {
      rerun(rerunPatches);
      parallelFor(rerunPatches.size(), threads, [&](std::size_t w) {
        const std::size_t i = rerunPatches[w];
        after[w] = measure(i);
        bad[w] = after[w].foldsMore(measured[i]) || !jobs[i]->conformsTo(targets, edited);
      });
      const auto same = [](const std::vector<CurveNode>& a, const std::vector<CurveNode>& b) {
        return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                          [](const CurveNode& p, const CurveNode& q) { return p.x == q.x; });
      };
      for (const auto& [tag, nodes] : targets)
        if (!edited.count(tag) && !same(nodes, before.at(tag))) failed = true;
      if (kind.fewerBad) {
        long badBefore = 0, badAfter = 0;
        for (std::size_t w = 0; w < rerunPatches.size(); ++w) {
          badBefore += measured[rerunPatches[w]].bad;
          badAfter += after[w].bad;
          if (after[w].bad > measured[rerunPatches[w]].bad) bad[w] = 1;
        }
        if (badAfter >= badBefore) failed = true;
      }
    } catch (const std::exception&) {
      failed = true;
    }
    if (!failed && std::none_of(bad.begin(), bad.end(), [](char b) { return b != 0; })) {
      for (std::size_t w = 0; w < rerunPatches.size(); ++w) measured[rerunPatches[w]] = after[w];
      counts.edits += edits;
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
}

}  // namespace

CornerRepairCounts repairCornerNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun) {
  std::map<int, const CadCurve*> curveByTag;
  for (const CadCurve& c : model.curves) curveByTag[c.tag] = &c;
  CornerRepairCounts counts;
  RepairKind<CurveEdgeSplit> needles;
  // The angles alone: a patch's inverted triangles are no needle to split.
  // Triangles forced by a narrow CAD corner are not set aside here, as they
  // are in the patch's verdict: the rounds, and so the meshes, stay those
  // measured before that rule (session 12); needleCurveEdges only splits a
  // first edge longer than twice the finest at its point anyway.
  needles.find = [&](std::size_t i) {
    const auto angles = faceMinAngles(jobs[i]->mesh(), options.normalWeight());
    if (qualityReached(QualitySummary{}, angles, options.minAngleDeg))
      return std::vector<CurveEdgeSplit>{};
    return jobs[i]->needleCurveEdges(options);
  };
  needles.apply = [&](const CurveEdgeSplit& e, CurveTargets& t) {
    const auto curve = t.find(e.curve);
    if (curve == t.end() || curve->second.size() < 2) return false;
    std::vector<CurveNode>& target = curve->second;
    const double hint = 0.5 * (e.t0 + e.t1);
    const auto at = std::upper_bound(target.begin() + 1, target.end() - 1, hint,
                                     [](double v, const CurveNode& m) { return v < m.t; });
    // Only an edge of the current targets, once (both patches along a
    // curve may report it; the positions also check a closed curve's last edge).
    if ((at - 1)->x != e.x0 || at->x != e.x1) return false;
    const CurvePoint mid = gmshCall("curve " + std::to_string(e.curve), [&] {
      return GmshCurve(*curveByTag.at(e.curve)).closestPoint(0.5 * (e.x0 + e.x1), &hint);
    });
    if (!(mid.t > e.t0 && mid.t < e.t1)) return false;
    target.insert(at, CurveNode{mid.x, mid.t});
    return true;
  };
  runRounds(needles, jobs, targets, options, threads, stats, kept, rerun, counts);
  return counts;
}

CornerRepairCounts widenNarrowCorners(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun) {
  CornerRepairCounts counts;
  RepairKind<CurveNodeAt> corners;
  corners.fewerBad = true;
  // Only on patches below the quality asked, as the needle splits: a patch that
  // reaches it keeps its curves (narrowCornerNodes finds none there).
  corners.find = [&](std::size_t i) {
    return gmshCall("surface " + std::to_string(jobs[i]->patch().tag),
                    [&] { return jobs[i]->narrowCornerNodes(options); });
  };
  corners.apply = [](const CurveNodeAt& d, CurveTargets& t) {
    const auto curve = t.find(d.curve);
    if (curve == t.end() || curve->second.size() < 3) return false;
    std::vector<CurveNode>& target = curve->second;
    // Once (both patches along the curve may report it), never an end.
    const auto at = std::find_if(target.begin() + 1, target.end() - 1,
                                 [&](const CurveNode& n) { return n.x == d.x; });
    if (at == target.end() - 1) return false;
    target.erase(at);
    return true;
  };
  runRounds(corners, jobs, targets, options, threads, stats, kept, rerun, counts);
  return counts;
}

}  // namespace remesh6d
