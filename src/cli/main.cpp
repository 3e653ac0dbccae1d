// remesh6d: curvature-adapted anisotropic remeshing of CAD models and analytic
// surfaces by the 6D embedding method.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cad/CadRemesher.hpp"
#include "cad/GmshSession.hpp"
#include "cad/MshWriter.hpp"
#include "cad/TemporaryOutput.hpp"
#include "cli/CommandLine.hpp"
#include "cli/RunSummary.hpp"
#include "geometry/analytic/AnalyticModel.hpp"
#include "judge/cad/StatsCommand.hpp"
#include "pipeline/AnalyticPipeline.hpp"

using namespace remesh6d;

namespace {

constexpr int kSuccess = 0;
constexpr int kDegraded = 1;
constexpr int kFailure = 2;

// The report goes to a temporary file next to it, made before any work so that a
// missing folder fails at once (one line, no mesh written), renamed at the end.
void openReport(std::optional<TemporaryOutput>& report, const CommandLine& cl) {
  if (!cl.report.empty()) report.emplace(cl.report);
}

void commitReport(std::optional<TemporaryOutput>& report, const CommandLine& cl,
                  const RunSummary& s) {
  if (!report) return;
  writeJsonReport(report->path(), cl.report, s);
  report->commit();
}

int runAnalytic(const CommandLine& cl) {
  const AnalyticModel model = makeAnalyticModel(cl.surface);
  TemporaryOutput{cl.output};  // the output's folder is checked before the work
  std::optional<TemporaryOutput> report;
  openReport(report, cl);
  AnalyticRunOptions options;
  options.remesh = cl.remesh;
  options.initial = cl.initial;
  options.initialResolution = cl.initialResolution;
  if (cl.size > 0) options.remesh.targetLength = cl.size;
  if (cl.relativeSize > 0)
    options.remesh.targetLength = cl.relativeSize * model.surface->boundingBox().diagonal();
  options.targetTriangles = cl.targetTriangles;

  AnalyticRunResult run = remeshAnalytic(model, options);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> angles = faceMinAngles(run.mesh, run.used.normalWeight());
  {
    GmshSession session(cl.verbosity >= 3 ? 2 : 0);
    writeTriMesh(run.mesh, angles, "min 6D angle", cl.output);
  }
  const double writeSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  RunSummary s;
  s.input = "surface " + cl.surface;
  s.output = cl.output;
  s.options = run.used;
  s.quality = summarizeQuality(run.mesh, run.used.normalWeight(), run.used.targetLength,
                               model.surface.get(), run.used.inversionAngleDeg);
  s.stats = run.stats;
  s.initialTriangles = run.initialTriangles;
  s.phaseSeconds = {{"initial", run.initialSeconds},
                    {"curves", run.curveSeconds},
                    {"sampling", run.stats.samplingSeconds},
                    {"optimizing", run.stats.optimizingSeconds},
                    {"write", writeSeconds}};
  s.qualityReached = qualityReached(s.quality, angles, run.used.minAngleDeg);
  if (!s.qualityReached) s.degraded.push_back(cl.surface + ": below the quality asked");
  if (cl.verbosity >= 1) printSummary(std::cout, s);
  commitReport(report, cl, s);
  return s.qualityReached ? kSuccess : kDegraded;
}

int runCad(const CommandLine& cl) {
  std::optional<TemporaryOutput> report;
  openReport(report, cl);
  CadRemeshOptions options;
  options.remesh = cl.remesh;
  options.remesh.targetLength = cl.size;
  options.relativeSize = cl.relativeSize;
  options.targetTriangles = cl.targetTriangles;
  options.healing.fixDegenerated = cl.fixDegenerated;
  options.healing.fixSmallEdges = cl.fixSmallEdges;
  options.healing.fixSmallFaces = cl.fixSmallFaces;
  options.healing.sewFaces = cl.sewFaces == "on"    ? HealingOptions::Sew::kOn
                             : cl.sewFaces == "off" ? HealingOptions::Sew::kOff
                                                    : HealingOptions::Sew::kAutomatic;
  options.initialSize = cl.initialSize;
  options.initialTurnDeg = cl.initialTurnDeg;
  options.threads = cl.threads;
  options.volume = cl.volume;
  // Gmsh's own messages only from -v 3: its errors on the projections we retry
  // (e.g. "Inverse surface mapping could not converge") are noise to users.
  options.verbosity = cl.verbosity >= 3 ? 2 : 0;
  options.gmshNumbers = cl.gmshNumbers;
  // Progress per stage on a terminal (or always at -v 2 and more).
  if (cl.verbosity >= 2 || (cl.verbosity >= 1 && isatty(STDOUT_FILENO)))
    options.progress = [](const std::string& line) { std::cout << "Info    : " << line << "\n"; };

  GmshSession session(options.verbosity);
  const CadRemeshSummary r = remeshCadFile(cl.input, cl.output, options);

  RunSummary s;
  s.input = cl.input;
  s.output = cl.output;
  s.options = r.used;
  s.initialTriangles = r.initialTriangles;
  s.stats = r.stats;
  s.cad = true;
  s.cornerSplits = r.cornerRepair.edits;
  s.cornerRounds = r.cornerRepair.rounds;
  s.cornerUndone = r.cornerRepair.undone;
  s.widenedNodes = r.cornerWidening.edits;
  s.widenRounds = r.cornerWidening.rounds;
  s.widenUndone = r.cornerWidening.undone;
  s.strandSplits = r.strandSplits.edits;
  s.strandRounds = r.strandSplits.rounds;
  s.strandUndone = r.strandSplits.undone;
  s.slideNodes = r.curveSlides.nodes;
  s.slidNodes = r.curveSlides.moved;
  s.slideRounds = r.curveSlides.rounds;
  s.lengthPercentiles = false;
  s.tetrahedra = r.tetrahedra;
  s.flatTetrahedra = r.flatTetrahedra;
  s.mendedTetrahedra = r.mendedTetrahedra;
  if (r.flatTetrahedra > 0)
    s.warnings.push_back(std::to_string(r.flatTetrahedra) + " of " + std::to_string(r.tetrahedra) +
                         " tetrahedra are flat (zero volume): Gmsh's boundary recovery left them "
                         "between coplanar surface nodes of the anisotropic mesh, where no edit "
                         "of a plane (an edge flip, a node removal) reaches them; an isotropic "
                         "one (-s 0) avoided them where measured (docs/cad_models.md)");
  s.volumeRandomFactor = r.volumeRandomFactor;
  s.volumeOptimized = r.volumeOptimized;
  s.volumeAttempts = r.volumeAttempts;
  QualitySummary& q = s.quality;
  q.triangles = r.triangles;
  q.vertices = r.nodes;
  q.minAngleDeg = r.minAngleDeg;
  q.meanMinAngleDeg = r.meanMinAngleDeg;
  q.inverted = 0;
  q.lengthMin = 1e300;
  double inRange = 0.0;
  for (const CadPatchSummary& p : r.patches) {
    if (p.bad.atSharpCorners > 0) {
      s.forcedCornerTriangles += p.bad.atSharpCorners;
      s.forcedCornerSurfaces.push_back(p.tag);
    }
    q.inverted += p.quality.inverted;
    q.edges += p.quality.edges;
    q.lengthMin = std::min(q.lengthMin, p.quality.lengthMin);
    q.lengthMax = std::max(q.lengthMax, p.quality.lengthMax);
    inRange += p.quality.lengthFractionInRange * static_cast<double>(p.quality.edges);
  }
  if (q.edges > 0) q.lengthFractionInRange = inRange / static_cast<double>(q.edges);
  s.phaseSeconds = {{"load", r.loadSeconds},       {"initial", r.initialMeshSeconds},
                    {"extract", r.extractSeconds}, {"curves", r.curveSeconds},
                    {"patches", r.patchSeconds},   {"stitch", r.stitchSeconds},
                    {"volume", r.volumeSeconds},   {"write", r.writeSeconds}};
  for (const CadPatchSummary& p : r.patches) {
    if (p.qualityReached) continue;
    char why[256];
    std::snprintf(why, sizeof why,
                  " (%.2f%% of %ld triangles >= %g deg, not counting %ld in CAD corners"
                  " narrower than that; %ld inverted; below: %ld with every corner on a curve,"
                  " %ld inside)",
                  100.0 * p.goodFraction, p.quality.triangles - p.bad.atSharpCorners,
                  0.5 * r.used.minAngleDeg, p.bad.atSharpCorners, p.quality.inverted,
                  p.bad.onCurves, p.bad.inside);
    s.degraded.push_back("surface " + std::to_string(p.tag) + ": below the quality asked" + why);
  }
  // The count is foreseen, not imposed: the curve network, thin faces and the
  // grading around short curves set a least count that a larger L does not
  // lower without leaving faces below the quality asked (docs/method.md).
  const long asked = cl.targetTriangles;
  if (asked > 0 && !(cl.size > 0.0) && !(cl.relativeSize > 0.0) &&
      (2 * r.triangles > 3 * asked || 3 * r.triangles < 2 * asked))
    s.warnings.push_back(std::to_string(r.triangles) + " triangles for --target-triangles " +
                         std::to_string(asked) +
                         ": the model's curves, thin faces and short curves set the count at "
                         "this quality; --size L imposes L");
  s.qualityReached = r.degraded.empty();
  if (cl.verbosity >= 1) printSummary(std::cout, s);
  commitReport(report, cl, s);
  return s.qualityReached ? kSuccess : kDegraded;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "stats") return runStatsCommand(argc, argv);
  try {
    const CommandLine cl = parseCommandLine(argc, argv);
    if (cl.help) {
      std::cout << helpText();
      return kSuccess;
    }
    if (!cl.surface.empty()) return runAnalytic(cl);
    return runCad(cl);
  } catch (const std::exception& e) {
    std::cerr << "Error   : " << e.what() << "\n";
    return kFailure;
  } catch (const std::string& e) {  // what the Gmsh API throws
    std::cerr << "Error   : Gmsh: " << e << "\n";
    return kFailure;
  }
}
