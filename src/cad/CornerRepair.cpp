#include "cad/CornerRepair.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>

#include "cad/CurveNodeSlide.hpp"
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
  bool below = false;  // below the quality asked (measured with `bad`)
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
  // With fewerBad: a patch may get more bad triangles as long as it stays at
  // the quality asked (the new curve nodes of a strip land on its neighbours).
  bool neighboursMayGainBad = false;
  // Verdicts per group of patches joined by the curves a round edited, not
  // for the whole round.
  bool groupwise = false;
  // After the rerun, before the verdicts: what else may mend the patches
  // along the curves edited (and only those curves).
  std::function<void(const std::set<int>& edited)> polish;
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
        f.below = jobs[i]->belowQualityAsked(options);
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
  // Groupwise, a round can keep some groups and undo others: the frozen curves
  // end it, within as many rounds in all as the whole-round kinds allow.
  for (int round = 0;
       counts.rounds < kCornerRepairRounds &&
       (kind.groupwise ? round < 2 * kCornerRepairRounds : counts.undone < kCornerRepairRounds);
       ++round) {
    std::vector<std::vector<Edit>> found(jobs.size());
    parallelFor(jobs.size(), threads, [&](std::size_t i) { found[i] = kind.find(i); });
    const CurveTargets before = targets;
    std::map<int, long> editsOn;  // per curve edited
    for (const auto& list : found)
      for (const Edit& e : list)
        if (!frozen.count(e.curve) && kind.apply(e, targets)) ++editsOn[e.curve];
    if (editsOn.empty()) break;
    std::set<int> edited;
    for (const auto& [curve, n] : editsOn) edited.insert(curve);
    std::vector<std::size_t> rerunPatches;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (std::any_of(edited.begin(), edited.end(), [&](int c) { return jobs[i]->hasChain(c); }))
        rerunPatches.push_back(i);
    // The verdicts: the whole round, or each group of patches joined by the
    // curves edited (kind.groupwise), so that a fold far away does not undo a
    // strip that got better.
    std::vector<std::size_t> group(rerunPatches.size(), 0);
    if (kind.groupwise) {
      std::iota(group.begin(), group.end(), std::size_t{0});
      const std::function<std::size_t(std::size_t)> root = [&](std::size_t w) {
        return group[w] == w ? w : group[w] = root(group[w]);
      };
      for (const int c : edited) {
        std::size_t first = rerunPatches.size();
        for (std::size_t w = 0; w < rerunPatches.size(); ++w) {
          if (!jobs[rerunPatches[w]]->hasChain(c)) continue;
          if (first == rerunPatches.size())
            first = root(w);
          else
            group[root(w)] = first;
        }
      }
      for (std::size_t w = 0; w < group.size(); ++w) group[w] = root(w);
    }
    std::vector<PatchJob::Saved> saved(rerunPatches.size());
    parallelFor(rerunPatches.size(), threads, [&](std::size_t w) {
      saved[w] = jobs[rerunPatches[w]]->save();
      if (measured[rerunPatches[w]].inverted < 0)
        measured[rerunPatches[w]] = measure(rerunPatches[w]);
    });
    const std::vector<RemeshStats> statsBefore = stats;
    const std::vector<long> keptBefore = kept;
    // A group is undone when it folds a patch, when one of its patches kept a
    // node that does not conform to the targets, or when its bad triangles are
    // not fewer (kind.fewerBad); the round, when a patch kept a node that
    // changes a curve no one edited (its other patch would not follow: a
    // crack), or when it throws. The curves of the patches involved are edited
    // no more.
    std::vector<char> bad(rerunPatches.size(), 0);
    std::vector<PatchMeasure> after(rerunPatches.size());
    bool failed = false;
    std::set<std::size_t> failedGroups, notFewer;
    try {
      rerun(rerunPatches);
      if (kind.polish) kind.polish(edited);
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
      std::map<std::size_t, std::pair<long, long>> badOf;  // per group: before, after
      for (std::size_t w = 0; w < rerunPatches.size(); ++w) {
        const PatchMeasure& was = measured[rerunPatches[w]];
        if (kind.fewerBad) {
          badOf[group[w]].first += was.bad;
          badOf[group[w]].second += after[w].bad;
          if (after[w].bad > was.bad &&
              !(kind.neighboursMayGainBad && !was.below && !after[w].below))
            bad[w] = 1;
        }
        if (bad[w]) failedGroups.insert(group[w]);
      }
      for (const auto& [g, counted] : badOf)
        if (counted.second >= counted.first) {
          failedGroups.insert(g);
          notFewer.insert(g);
        }
    } catch (const std::exception&) {
      failed = true;
    }
    if (failed)
      for (const std::size_t g : group) failedGroups.insert(g);
    // In a group undone only for a patch that folds or has more bad triangles,
    // only that patch's curves are frozen: the others may try again without it.
    std::set<std::size_t> flaggedGroups;
    for (std::size_t w = 0; w < rerunPatches.size(); ++w)
      if (bad[w] && !notFewer.count(group[w])) flaggedGroups.insert(group[w]);
    bool keptAny = false;
    std::set<int> undoneCurves;
    for (std::size_t w = 0; w < rerunPatches.size(); ++w) {
      const std::size_t i = rerunPatches[w];
      if (!failedGroups.count(group[w])) {
        measured[i] = after[w];
        keptAny = true;
        continue;
      }
      // A patch of a failed group: its curves are edited no more, and every
      // edited curve it has is restored (all of them are in its group).
      if (bad[w] || failed || !flaggedGroups.count(group[w]))
        for (const int c : jobs[i]->patch().curves) frozen.insert(c);
      for (const int c : jobs[i]->patch().curves)
        if (edited.count(c)) undoneCurves.insert(c);
      jobs[i]->restore(std::move(saved[w]));
      stats[i] = statsBefore[i];
      kept[i] = keptBefore[i];
    }
    if (failed)
      targets = before;
    else
      for (const int c : undoneCurves) targets[c] = before.at(c);
    for (const auto& [curve, n] : editsOn)
      if (!undoneCurves.count(curve)) counts.edits += n;
    if (keptAny) ++counts.rounds;
    if (!failedGroups.empty()) ++counts.undone;
  }
}

// Splits a curve edge of the targets at the curve's point nearest its middle;
// false when the edge is no longer one of the targets.
std::function<bool(const CurveEdgeSplit&, CurveTargets&)> curveEdgeSplitter(
    const CadModelData& model) {
  std::map<int, const CadCurve*> curveByTag;
  for (const CadCurve& c : model.curves) curveByTag[c.tag] = &c;
  return [curveByTag](const CurveEdgeSplit& e, CurveTargets& t) {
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
}

}  // namespace

CornerRepairCounts repairCornerNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun) {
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
  needles.apply = curveEdgeSplitter(model);
  runRounds(needles, jobs, targets, options, threads, stats, kept, rerun, counts);
  return counts;
}

CornerRepairCounts splitStrandedNeedles(
    std::vector<std::unique_ptr<PatchJob>>& jobs, CurveTargets& targets, const CadModelData& model,
    const RemeshOptions& options, int threads, std::vector<RemeshStats>& stats,
    std::vector<long>& kept, const std::function<void(const std::vector<std::size_t>&)>& rerun) {
  CornerRepairCounts counts;
  RepairKind<CurveEdgeSplit> strands;
  // The new nodes land on the patches on the curve's other side too: a round is
  // kept only when it leaves fewer bad triangles, and none more in any patch
  // but those that stay at the quality asked.
  strands.fewerBad = true;
  strands.neighboursMayGainBad = true;
  strands.groupwise = true;
  // Halved edges across a strip face each other as often as not: the slides
  // stagger them before the count (not counted in the slides' own counts, since
  // a group may be undone after them).
  strands.polish = [&](const std::set<int>& edited) {
    gmshCall("the curve node slides", [&] { slideCurveNodes(jobs, targets, options, &edited); });
  };
  strands.find = [&](std::size_t i) {
    return gmshCall("surface " + std::to_string(jobs[i]->patch().tag),
                    [&] { return jobs[i]->strandedNeedleEdges(options); });
  };
  strands.apply = curveEdgeSplitter(model);
  runRounds(strands, jobs, targets, options, threads, stats, kept, rerun, counts);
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
