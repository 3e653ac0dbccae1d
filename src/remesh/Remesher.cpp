#include "remesh/Remesher.hpp"

#include <chrono>
#include <stdexcept>

#include "remesh/PatchRemesher.hpp"

namespace remesh6d {

namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void validate(const RemeshOptions& options) {
  if (!(options.targetLength > 0.0)) throw std::invalid_argument("target length must be > 0");
  if (!(options.anisotropy >= 0.0)) throw std::invalid_argument("anisotropy must be >= 0");
  if (!(options.minAngleDeg > 0.0 && options.minAngleDeg < 60.0))
    throw std::invalid_argument("minimum angle must be in (0, 60) degrees");
}
}  // namespace

RemeshStats remeshPatch(TriMesh& mesh, const Surface& surface, const RemeshOptions& options) {
  validate(options);

  PatchRemesher remesher(mesh, surface, options);
  auto start = std::chrono::steady_clock::now();
  remesher.sampling();
  const double sampling = secondsSince(start);
  start = std::chrono::steady_clock::now();
  remesher.optimizing();
  RemeshStats stats = remesher.stats();
  stats.samplingSeconds = sampling;
  stats.optimizingSeconds = secondsSince(start);
  mesh.compact();
  return stats;
}

RemeshStats rescueCountingBad(TriMesh& mesh, const Surface& surface, const RemeshOptions& options) {
  PatchRemesher remesher(mesh, surface, options);
  remesher.rescueCountingBad();
  return remesher.stats();
}

RemeshStats flipAllEdges(TriMesh& mesh, const Surface& surface, const RemeshOptions& options) {
  PatchRemesher remesher(mesh, surface, options);
  remesher.flipAllEdges();
  return remesher.stats();
}

}  // namespace remesh6d
