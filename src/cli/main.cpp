// remesh6d: curvature-adapted anisotropic remeshing of CAD models and analytic
// surfaces by the 6D embedding method.
#include <chrono>
#include <iostream>
#include <stdexcept>

#include "cad/GmshSession.hpp"
#include "cad/MshWriter.hpp"
#include "cli/CommandLine.hpp"
#include "cli/RunSummary.hpp"
#include "geometry/analytic/AnalyticModel.hpp"
#include "pipeline/AnalyticPipeline.hpp"

using namespace remesh6d;

namespace {

constexpr int kSuccess = 0;
constexpr int kDegraded = 1;
constexpr int kFailure = 2;

int runAnalytic(const CommandLine& cl) {
  const AnalyticModel model = makeAnalyticModel(cl.surface);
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
  if (!s.qualityReached) s.degraded.push_back(cl.surface);
  if (cl.verbosity >= 1) printSummary(std::cout, s);
  if (!cl.report.empty()) writeJsonReport(cl.report, s);
  return s.qualityReached ? kSuccess : kDegraded;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const CommandLine cl = parseCommandLine(argc, argv);
    if (cl.help) {
      std::cout << helpText();
      return kSuccess;
    }
    if (!cl.surface.empty()) return runAnalytic(cl);
    throw std::runtime_error(cl.input + ": CAD input is not wired in yet");
  } catch (const std::exception& e) {
    std::cerr << "Error   : " << e.what() << "\n";
    return kFailure;
  }
}
