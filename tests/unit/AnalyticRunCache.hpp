// Remeshes of the analytic models shared by the end-to-end and anisotropy tests: each
// (model, s, N or L, initial mesh) is run once per test process.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "geometry/analytic/AnalyticModel.hpp"
#include "pipeline/AnalyticPipeline.hpp"

namespace remesh6d::testing {

struct CachedRun {
  AnalyticModel model;
  AnalyticRunResult result;
  double seconds = 0.0;
};

// targetTriangles > 0 picks L from the initial 6D area; else targetLength is L.
inline const CachedRun& cachedRun(const std::string& name, double s, long targetTriangles,
                                  double targetLength = 0.0,
                                  InitialMeshKind initial = InitialMeshKind::Automatic) {
  static std::map<std::string, std::unique_ptr<CachedRun>> cache;
  std::ostringstream key;
  key << name << " s=" << s << " N=" << targetTriangles << " L=" << targetLength
      << " init=" << static_cast<int>(initial);
  auto& slot = cache[key.str()];
  if (!slot) {
    auto run = std::make_unique<CachedRun>();
    run->model = makeAnalyticModel(name);
    AnalyticRunOptions o;
    o.remesh.anisotropy = s;
    o.remesh.targetLength = targetLength;
    o.targetTriangles = targetTriangles;
    o.initial = initial;
    const auto start = std::chrono::steady_clock::now();
    run->result = remeshAnalytic(run->model, o);
    run->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    slot = std::move(run);
  }
  return *slot;
}

}  // namespace remesh6d::testing
