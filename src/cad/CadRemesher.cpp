#include "cad/CadRemesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cad/CadExtraction.hpp"
#include "cad/CornerRepair.hpp"
#include "cad/CurveNodeSlide.hpp"
#include "cad/CurvePasses.hpp"
#include "cad/GmshSession.hpp"
#include "cad/ParallelFor.hpp"
#include "cad/PatchClearance.hpp"
#include "cad/PatchStage.hpp"
#include "cad/PlaneEdits.hpp"
#include "cad/Stitcher.hpp"
#include "cad/TargetLength.hpp"
#include "cad/TemporaryOutput.hpp"
#include "cad/VolumeMesher.hpp"

namespace remesh6d {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string fixed(double v, int digits = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// A patch's plain data for the write-back, and its quality against the quality
// asked: after the patch stage, and again after the edits of the volume's mend.
void collectPatch(PatchJob& job, const RemeshOptions& used, const RemeshStats& stats, long kept,
                  StitchPatch& sp, CadPatchSummary& ps) {
  TriMesh& mesh = job.mesh();
  sp = StitchPatch{};
  sp.tag = job.patch().tag;
  std::vector<long> index(static_cast<std::size_t>(mesh.vertexSlots()), 0);
  for (TriMesh::Index v = 0; v < mesh.vertexSlots(); ++v) {
    if (!mesh.vertexAlive(v)) continue;
    if (mesh.isLocked(v)) {
      index[static_cast<std::size_t>(v)] = -static_cast<long>(sp.boundaryX.size()) - 1;
      sp.boundaryX.push_back(mesh.position(v));
    } else {
      index[static_cast<std::size_t>(v)] = static_cast<long>(sp.interiorX.size());
      sp.interiorX.push_back(mesh.position(v));
      sp.interiorUV.push_back(mesh.vertex(v).uv);
    }
  }
  for (TriMesh::Index f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto c = mesh.faceVertices(f);
    sp.triangles.push_back({index[static_cast<std::size_t>(c[0])],
                            index[static_cast<std::size_t>(c[1])],
                            index[static_cast<std::size_t>(c[2])]});
  }
  ps.tag = sp.tag;
  ps.stats = stats;
  // A patch counts once, whether the corner repair remeshed it again or not.
  ps.stats.foldRetries = std::min<std::int64_t>(1, ps.stats.foldRetries);
  ps.curveNodesKept = kept;
  ps.quality = gmshCall("surface " + std::to_string(sp.tag), [&] {
    // badTriangles queries the CAD curves at the patch's corners.
    ps.bad = job.badTriangles(used);
    return summarizeQuality(mesh, used.normalWeight(), used.targetLength, &job.surface(),
                            used.inversionAngleDeg, &sp.faceValues);  // the written view
  });
  ps.qualityReached =
      qualityReached(ps.quality, sp.faceValues, used.minAngleDeg, ps.bad.atSharpCorners);
  ps.goodFraction = goodShare(sp.faceValues, used.minAngleDeg, ps.bad.atSharpCorners);
}

// The model's triangles, angles and patches below the quality asked, from its patches'.
void addUpPatches(CadRemeshSummary& summary) {
  double angleSum = 0.0;
  summary.minAngleDeg = 180.0;
  summary.triangles = 0;
  summary.stats = RemeshStats{};
  summary.degraded.clear();
  for (const CadPatchSummary& ps : summary.patches) {
    summary.stats += ps.stats;
    summary.triangles += ps.quality.triangles;
    angleSum += ps.quality.meanMinAngleDeg * static_cast<double>(ps.quality.triangles);
    if (ps.quality.triangles > 0)
      summary.minAngleDeg = std::min(summary.minAngleDeg, ps.quality.minAngleDeg);
    if (!ps.qualityReached) summary.degraded.push_back(ps.tag);
  }
  summary.meanMinAngleDeg =
      summary.triangles ? angleSum / static_cast<double>(summary.triangles) : 0.0;
}

}  // namespace

CadRemeshSummary remeshCadFile(const std::string& input, const std::string& output,
                               const CadRemeshOptions& options) {
  const auto start = Clock::now();
  const RemeshOptions& ro = options.remesh;
  if (!(ro.anisotropy >= 0.0) || !std::isfinite(ro.anisotropy))
    throw std::invalid_argument("--anisotropy must be >= 0 (got " + std::to_string(ro.anisotropy) +
                                ")");
  if (ro.targetLength < 0.0 || !std::isfinite(ro.targetLength) ||
      (ro.targetLength == 0.0 && !(options.relativeSize > 0.0) && options.targetTriangles <= 0))
    throw std::invalid_argument("--size must be > 0 (or give a relative size or a triangle count)");
  auto report = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };

  std::unique_ptr<GmshSession> ownSession;
  if (!GmshSession::active()) ownSession = std::make_unique<GmshSession>(options.verbosity);
  TemporaryOutput out(output);  // fails now, not after the work, when the folder is missing

  CadRemeshSummary summary;
  auto t = Clock::now();
  loadCadFile(input, options.healing, options.gmshNumbers);
  summary.loadSeconds = since(t);
  t = Clock::now();
  makeInitialMesh(input, options.initialSize, options.initialTurnDeg, options.gmshNumbers);
  summary.initialMeshSeconds = since(t);
  t = Clock::now();
  const CadModelData model = gmshCall("'" + input + "'", [] { return extractModel(); });
  summary.extractSeconds = since(t);
  summary.box = model.box;
  summary.points = static_cast<int>(model.points.size());
  summary.curves = static_cast<int>(model.curves.size());
  summary.surfaces = static_cast<int>(model.patches.size());
  summary.volumes = static_cast<int>(model.volumes.size());
  for (const auto& p : model.patches)
    summary.initialTriangles += static_cast<long>(p.triangles.size());
  report("load: " + std::to_string(summary.surfaces) + " surfaces, " +
         std::to_string(summary.curves) + " curves, " + std::to_string(summary.points) +
         " points, " + std::to_string(summary.volumes) + " volumes; initial mesh " +
         std::to_string(summary.initialTriangles) + " triangles (" +
         fixed(summary.loadSeconds + summary.initialMeshSeconds + summary.extractSeconds) + " s)");

  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  summary.threads = threads;

  // Building a surface samples its trim curves and classifies its uv grid
  // (15 ms a face on block.stp's 533): in parallel, with the same read-only Gmsh
  // queries the patch stage makes from its threads; each job is built alone.
  std::vector<std::unique_ptr<PatchJob>> jobs(model.patches.size());
  parallelFor(model.patches.size(), threads, [&](std::size_t i) {
    jobs[i] = gmshCall("surface " + std::to_string(model.patches[i].tag),
                       [&] { return std::make_unique<PatchJob>(model.patches[i], model); });
  });
  std::map<int, const PatchJob*> jobByTag;
  for (const auto& job : jobs) jobByTag[job->patch().tag] = job.get();

  RemeshOptions used = ro;
  used.scale = model.box.meanDimension();
  if (used.minEdgeLength <= 0.0) used.minEdgeLength = 1e-5 * model.box.diagonal();
  // Where a parametrization folds at a CAD point, the normal turns faster the
  // closer to the point, and the 6D edges never get short: MMG's default hmin
  // (a thousandth of the model's size) there, in the curve stage and the patches.
  for (const auto& job : jobs) {
    const auto balls = gmshCall("surface " + std::to_string(job->patch().tag), [&] {
      return job->foldedCorners(kFoldedCornerHmin * model.box.diagonal());
    });
    used.coarseBalls.insert(used.coarseBalls.end(), balls.begin(), balls.end());
  }
  if (used.targetLength <= 0.0 && options.relativeSize > 0.0)
    used.targetLength = options.relativeSize * model.box.diagonal();
  // Clearances depend on h s only: the L choice below foresees them.
  t = Clock::now();
  std::vector<std::unique_ptr<PatchClearance>> clearances(jobs.size());
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    clearances[i] = gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
      return std::make_unique<PatchClearance>(jobs[i]->patch(), model, jobs[i]->surface(),
                                              used.normalWeight());
    });
  });
  std::map<int, const PatchClearance*> clearanceByTag;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    clearanceByTag[jobs[i]->patch().tag] = clearances[i].get();
  const double clearanceSeconds = since(t);
  if (used.targetLength <= 0.0)
    used.targetLength =
        targetLengthForCount(jobs, clearances, used, options.targetTriangles, threads);
  if (!(used.targetLength > 0.0)) throw std::invalid_argument("--size must be > 0");
  summary.used = used;

  // ---- curve stage: every curve once, its length the max over its patches ----
  t = Clock::now();
  CurveTargets targets = resampleModelCurves(model, jobByTag, clearanceByTag, used);
  {
    long curveNodes = 0;
    for (const auto& [tag, nodes] : targets) curveNodes += static_cast<long>(nodes.size());
    summary.curveSeconds = since(t) + clearanceSeconds;
    report("curves: " + std::to_string(targets.size()) + " curves resampled, " +
           std::to_string(curveNodes) + " nodes (" + fixed(summary.curveSeconds) + " s)");
  }

  // ---- patch stage ----
  t = Clock::now();
  std::vector<long> kept(jobs.size(), 0);
  // Conforms the patches `which` (indices into jobs) to the targets.
  const auto conformAll = [&](const std::vector<std::size_t>& which) {
    for (int round = 0; round < 4; ++round) {
      std::vector<std::map<int, std::vector<CurveNode>>> extras(which.size());
      parallelFor(which.size(), threads, [&](std::size_t w) {
        const std::size_t i = which[w];
        extras[w] = gmshCall("surface " + std::to_string(jobs[i]->patch().tag),
                             [&] { return jobs[i]->conform(targets); });
      });
      // A chain node a patch could not remove goes onto the curve for every patch
      // sharing it: conformity first, the curve's spacing second.
      bool changed = false;
      for (std::size_t w = 0; w < which.size(); ++w)
        for (const auto& [curve, nodes] : extras[w]) {
          const std::size_t i = which[w];
          auto& target = targets[curve];
          for (const CurveNode& n : nodes) {
            if (std::any_of(target.begin(), target.end(),
                            [&](const CurveNode& m) { return m.x == n.x; }))
              continue;
            // A target node a hair away from the kept one (a resampled node next
            // to an old node) would become a second Gmsh node at the same place:
            // the kept node takes its place instead.
            const auto near =
                std::find_if(target.begin() + 1, target.end() - 1, [&](const CurveNode& m) {
                  return (m.x - n.x).norm() <= 1e-9 * model.box.diagonal();
                });
            if (near != target.end() - 1) {
              *near = n;
              kept[i] += 1;
              changed = true;
              continue;
            }
            const auto at = std::upper_bound(target.begin() + 1, target.end() - 1, n.t,
                                             [](double v, const CurveNode& m) { return v < m.t; });
            target.insert(at, n);
            kept[i] += 1;
            changed = true;
          }
        }
      if (!changed) break;
    }
  };
  std::vector<std::size_t> all(jobs.size());
  std::iota(all.begin(), all.end(), 0);
  conformAll(all);

  std::vector<RemeshStats> stats(jobs.size());
  const auto remeshAll = [&](const std::vector<std::size_t>& which) {
    parallelFor(which.size(), threads, [&](std::size_t w) {
      const std::size_t i = which[w];
      stats[i] += gmshCall("surface " + std::to_string(jobs[i]->patch().tag),
                           [&] { return jobs[i]->remesh(used); });
    });
  };
  remeshAll(all);
  summary.cornerRepair =
      repairCornerNeedles(jobs, targets, model, used, threads, stats, kept, [&](const auto& which) {
        conformAll(which);
        remeshAll(which);
      });
  summary.cornerWidening =
      widenNarrowCorners(jobs, targets, used, threads, stats, kept, [&](const auto& which) {
        conformAll(which);
        remeshAll(which);
      });
  summary.curveSlides =
      gmshCall("the curve node slides", [&] { return slideCurveNodes(jobs, targets, used); });
  // The halved edges' new nodes: a strip (a patch below the quality asked)
  // takes them into its mesh as it is, with FLIPEDGES after, since remeshing a
  // strip narrower than its size field fills it with interior needles (hammer's
  // face 9: 7 bad triangles -> 61); the patches on the curves' other sides are
  // remeshed, since the nodes left as they come make fans of needles there.
  summary.strandSplits = splitStrandedNeedles(
      jobs, targets, model, used, threads, stats, kept, [&](const auto& which) {
        std::vector<char> strip(which.size());
        parallelFor(which.size(), threads, [&](std::size_t w) {
          strip[w] = gmshCall("surface " + std::to_string(jobs[which[w]]->patch().tag),
                              [&] { return jobs[which[w]]->belowQualityAsked(used); });
        });
        conformAll(which);
        std::vector<std::size_t> others;
        for (std::size_t w = 0; w < which.size(); ++w)
          if (!strip[w]) others.push_back(which[w]);
        remeshAll(others);
        parallelFor(which.size(), threads, [&](std::size_t w) {
          const std::size_t i = which[w];
          if (!strip[w]) return;
          stats[i] += gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
            return flipAllEdges(jobs[i]->mesh(), jobs[i]->surface(), used);
          });
        });
      });
  // Last, where the quality asked is still missed: the rescue counting bad triangles.
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    gmshCall("surface " + std::to_string(jobs[i]->patch().tag), [&] {
      if (jobs[i]->belowQualityAsked(used))
        stats[i] += rescueCountingBad(jobs[i]->mesh(), jobs[i]->surface(), used);
    });
  });
  const CornerRepairCounts& repair = summary.cornerRepair;
  const CornerRepairCounts& widened = summary.cornerWidening;
  summary.patchSeconds = since(t);

  // ---- per-patch results and quality (no Gmsh writes yet) ----
  std::vector<StitchPatch> stitched(jobs.size());
  summary.patches.resize(jobs.size());
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    collectPatch(*jobs[i], used, stats[i], kept[i], stitched[i], summary.patches[i]);
  });
  addUpPatches(summary);
  report("patches: " + std::to_string(jobs.size()) + " surfaces, " +
         std::to_string(summary.triangles) + " triangles, smallest / mean 6D angle " +
         fixed(summary.minAngleDeg, 1) + " / " + fixed(summary.meanMinAngleDeg, 1) + " deg, " +
         std::to_string(summary.degraded.size()) + " below the quality asked (" +
         fixed(summary.patchSeconds) + " s on " + std::to_string(threads) + " threads)" +
         (repair.edits + repair.undone > 0
              ? "; corner repair: " + std::to_string(repair.edits) + " curve edges split in " +
                    std::to_string(repair.rounds) + " rounds, " + std::to_string(repair.undone) +
                    " undone"
              : "") +
         (widened.edits + widened.undone > 0
              ? "; narrow corners: " + std::to_string(widened.edits) +
                    " curve nodes taken off in " + std::to_string(widened.rounds) + " rounds, " +
                    std::to_string(widened.undone) + " undone"
              : "") +
         (summary.strandSplits.edits > 0
              ? "; stranded needles: " + std::to_string(summary.strandSplits.edits) +
                    " curve edges halved in " + std::to_string(summary.strandSplits.rounds) +
                    " rounds"
              : "") +
         (summary.curveSlides.moved > 0
              ? "; curve nodes slid: " + std::to_string(summary.curveSlides.moved) + " of " +
                    std::to_string(summary.curveSlides.nodes)
              : ""));

  // ---- stitch, volume, write ----
  t = Clock::now();
  const StitchResult written = gmshCall("cannot write the mesh back on '" + input + "'",
                                        [&] { return stitch(model, targets, stitched); });
  summary.nodes = written.nodes;
  summary.stitchSeconds = since(t);
  if (written.unresolved > 0)
    throw std::runtime_error("'" + input + "': " + std::to_string(written.unresolved) +
                             " patch boundary nodes match no curve node (non-conforming patches)");

  const auto writeOutput = [&] {
    gmshCall("cannot write '" + output + "'", [&] {
      gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
      gmsh::option::setNumber("Mesh.Binary", 0);
      applyGmshNumbers(options.gmshNumbers);
      gmsh::write(out.path());
      if (lowerExtension(output) == ".msh") {
        std::string modelName;
        gmsh::model::getCurrent(modelName);
        const int view = gmsh::view::add("min 6D angle");
        const TriangleValues values = valuesOnModelTriangles(stitched);
        std::vector<std::vector<double>> data;
        data.reserve(values.values.size());
        for (double v : values.values) data.push_back({v});
        gmsh::view::addModelData(view, 0, modelName, "ElementData", values.tags, data, 0.0, 1);
        gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
        gmsh::option::setNumber("PostProcessing.SaveInterpolationMatrices", 0);
        gmsh::view::write(view, out.path(), true);
        gmsh::view::remove(view);
      }
    });
  };

  // The volume's mend of flat tetrahedra on planes: edits of our patch meshes,
  // in the child that meshed (which writes) and then the same in the parent, so
  // that the report is of the mesh written.
  std::vector<TriMesh*> meshes;
  std::vector<int> tags;
  for (const auto& job : jobs) {
    meshes.push_back(&job->mesh());
    tags.push_back(job->patch().tag);
  }
  const PlaneEditor editUnderFlatTetrahedra = [&](const std::vector<PlaneEdit>& edits) {
    std::vector<char> touched;
    const std::vector<char> made = applyPlaneEdits(meshes, tags, edits, touched);
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (touched[i])
        collectPatch(*jobs[i], used, stats[i], kept[i], stitched[i], summary.patches[i]);
    addUpPatches(summary);
    return made;
  };

  t = Clock::now();
  if (options.volume && !model.volumes.empty()) {
    // The tetrahedra stay in the child that wrote them; only their count comes back.
    const VolumeRun volume =
        meshVolumesAndWrite(input, model.volumes, written.nodes, options.volumeRandomFactors,
                            options.gmshNumbers, editUnderFlatTetrahedra, writeOutput);
    if (!volume.edits.empty()) {
      const std::vector<char> again = editUnderFlatTetrahedra(volume.edits);
      if (std::count(again.begin(), again.end(), 1) != static_cast<long>(again.size()))
        throw std::logic_error("the volume's surface edits did not repeat in the parent");
      summary.nodes -= std::count_if(volume.edits.begin(), volume.edits.end(),
                                     [](const PlaneEdit& e) { return e.collapse; });
    }
    summary.tetrahedra = volume.tetrahedra;
    summary.flatTetrahedra = volume.flatTetrahedra;
    summary.mendedTetrahedra = volume.mendedTetrahedra;
    summary.volumeRandomFactor = volume.randomFactor;
    summary.volumeOptimized = volume.optimized;
    summary.volumeAttempts = volume.attempts;
    summary.writeSeconds = volume.writeSeconds;
    summary.volumeSeconds = since(t) - volume.writeSeconds;
    report("volume: " + std::to_string(summary.tetrahedra) + " tetrahedra, " +
           std::to_string(summary.flatTetrahedra) + " flat, " +
           std::to_string(summary.mendedTetrahedra) + " flat ones removed by " +
           std::to_string(volume.edits.size()) + " edits of planes (" +
           fixed(summary.volumeSeconds) + " s; " + volume.how + ")");
  } else {
    writeOutput();
    summary.writeSeconds = since(t);
  }
  out.commit();
  summary.totalSeconds = since(start);
  report("write: " + output + " (" + fixed(summary.writeSeconds) + " s); total " +
         fixed(summary.totalSeconds) + " s");
  return summary;
}

}  // namespace remesh6d
