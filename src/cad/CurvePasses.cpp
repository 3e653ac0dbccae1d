#include "cad/CurvePasses.hpp"

#include <memory>
#include <string>
#include <utility>

#include "cad/CurveGrading.hpp"
#include "cad/GmshCurve.hpp"
#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "remesh/ConormalSide.hpp"

namespace remesh6d {

CurveTargets resampleModelCurves(const CadModelData& model,
                                 const std::map<int, const PatchJob*>& jobByTag,
                                 const std::map<int, const PatchClearance*>& clearanceByTag,
                                 const RemeshOptions& used) {
  CurveTargets targets;
  // The curve stage and its grading run on one thread. In one fresh-clone CI
  // run (28c142e) block.stp's mesh on two threads differed from one thread's,
  // from 1e-11 in the nodes of curve 445 on; three runs by hand did not repeat
  // it. Presumably the order matters: a curve's sides query the faces along
  // it, which the threads of other curves query too. The patch stage stays
  // parallel: each patch queries its own face.
  constexpr int kCurveThreads = 1;
  // One pass over every curve: Gmsh's nodes (`from` empty) or an earlier
  // pass's, with the graded sizes of each patch if any.
  const auto resampleAll = [&](const std::vector<std::vector<CurveNode>>& from,
                               const std::map<int, GradedSizes>* graded) {
    std::vector<std::vector<CurveNode>> resampled(model.curves.size());
    parallelFor(model.curves.size(), kCurveThreads, [&](std::size_t i) {
      const CadCurve& c = model.curves[i];
      if (c.degenerate || c.nodes.size() < 2) return;
      std::vector<CurveNode> nodes;
      if (from.empty())
        for (std::size_t k = 0; k < c.nodes.size(); ++k) nodes.push_back(CurveNode{c.x[k], c.t[k]});
      else
        nodes = from[i];
      std::vector<std::unique_ptr<GmshCurveSide>> sides;
      std::vector<const CurveSide*> sidePtrs;
      for (int s : c.surfaces)
        if (const auto it = jobByTag.find(s); it != jobByTag.end()) {
          const GradedSizes* g = nullptr;
          if (graded)
            if (const auto gt = graded->find(s); gt != graded->end() && !gt->second.empty())
              g = &gt->second;
          sides.push_back(std::make_unique<GmshCurveSide>(c.tag, s, it->second->patch().normalSign,
                                                          clearanceByTag.at(s), g));
          sidePtrs.push_back(sides.back().get());
        }
      std::unique_ptr<ConormalSide> wall;
      if (c.border && sidePtrs.size() == 1) {
        wall = std::make_unique<ConormalSide>(*sidePtrs.front());
        sidePtrs.push_back(wall.get());
      }
      // A free curve (no surface) keeps Gmsh's nodes: no normal to measure with.
      if (sidePtrs.empty()) {
        resampled[i] = std::move(nodes);
        return;
      }
      const GmshCurve curve(c);
      resampled[i] = gmshCall("curve " + std::to_string(c.tag),
                              [&] { return resampleCurve(curve, sidePtrs, nodes, used); });
    });
    return resampled;
  };
  std::vector<std::vector<CurveNode>> resampled = resampleAll({}, nullptr);
  // Second pass: each patch's short curve edges grade its other curves. A
  // curve spaced by its own clearance alone (as1_tu_203: a square's sides at
  // 7, around a hole spaced at 1.5 whose grading fills the square) has
  // locked edges far longer than the patch's sizes beside them, and the
  // triangles on them are needles.
  const std::map<int, GradedSizes> graded =
      curveGrading(model, jobByTag, resampled, used, kCurveThreads);
  resampled = resampleAll(resampled, &graded);
  // Two nodes at one place would be two Gmsh nodes at one place (gmsh -check:
  // "Vertex already exists"): drop the inner one of any zero-length edge.
  const double tiny = 1e-12 * model.box.diagonal();
  for (auto& nodes : resampled)
    for (std::size_t k = 1; k + 1 < nodes.size();) {
      if ((nodes[k].x - nodes[k - 1].x).norm() <= tiny ||
          (nodes[k].x - nodes[k + 1].x).norm() <= tiny)
        nodes.erase(nodes.begin() + static_cast<std::ptrdiff_t>(k));
      else
        ++k;
    }
  for (std::size_t i = 0; i < model.curves.size(); ++i)
    if (!resampled[i].empty()) targets[model.curves[i].tag] = std::move(resampled[i]);
  return targets;
}

}  // namespace remesh6d
