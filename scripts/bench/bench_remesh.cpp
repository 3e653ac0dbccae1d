// Benchmark of the whole analytic remesh (initial mesh, curve stage, SAMPLING,
// OPTIMIZING) on one core: wall time, output triangles per second, peak memory per
// output triangle and time per phase. One configuration per process, so that the
// peak resident size (VmHWM) belongs to that run alone.
//   bench_remesh SURFACE TRIANGLES [ANISOTROPY]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "pipeline/AnalyticPipeline.hpp"

using namespace remesh6d;

namespace {
long peakResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      long kb = 0;
      status >> kb;
      return kb * 1024;
    }
    status.ignore(1 << 20, '\n');
  }
  return -1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_remesh SURFACE TRIANGLES [ANISOTROPY]\n");
    return 2;
  }
  const AnalyticModel model = makeAnalyticModel(argv[1]);
  AnalyticRunOptions options;
  options.targetTriangles = std::atol(argv[2]);
  options.remesh.anisotropy = argc > 3 ? std::atof(argv[3]) : 1.0;
  const long baseline = peakResidentBytes();
  const auto start = std::chrono::steady_clock::now();
  const AnalyticRunResult run = remeshAnalytic(model, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long triangles = run.mesh.numFaces();
  const long peak = peakResidentBytes();
  std::printf(
      "%-4s s=%-4g target %8ld | %8ld triangles | wall %7.3f s | %8.0f tri/s | peak %6.1f MB = "
      "%5.0f B/tri (%5.0f above start) | initial %.3f curves %.3f sampling %.3f optimizing %.3f "
      "| flips %ld splits %ld collapses %ld moves %ld\n",
      argv[1], options.remesh.anisotropy, options.targetTriangles, triangles, wall,
      static_cast<double>(triangles) / wall, static_cast<double>(peak) / 1e6,
      static_cast<double>(peak) / static_cast<double>(triangles),
      static_cast<double>(peak - baseline) / static_cast<double>(triangles), run.initialSeconds,
      run.curveSeconds, run.stats.samplingSeconds, run.stats.optimizingSeconds,
      static_cast<long>(run.stats.flips), static_cast<long>(run.stats.splits),
      static_cast<long>(run.stats.collapses), static_cast<long>(run.stats.moves));
  return 0;
}
