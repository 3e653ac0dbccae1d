#include "cad/VolumeMesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cad/CadLoader.hpp"
#include "cad/ChildAttempts.hpp"
#include "cad/FlatTetrahedra.hpp"
#include "cad/GmshSession.hpp"
#include "geometry/Vec.hpp"

namespace remesh6d {

namespace {

// Mesh.MaxIterDelaunay3D: insertion attempts per surface node, plus a floor.
// Gmsh's Delaunay refinement keeps trying to insert points it then rejects next
// to strongly stretched surface triangles, and in 4.8.4 nothing ends that: on
// cylinder_small_fillet.brep 3.9 million attempts in 300 s (with the initial
// mesh of --initial-turn), on m6_screw.step 170,000 attempts for 1,426 nodes in
// 142 s. The meshes that go well take 1-2 attempts per surface node
// (filleted_box.brep: 5,500 for 4,497 nodes, torus.brep 7,000 for 4,192), so 2
// per node and a floor bound the refinement without changing them; what is
// left unrefined stays a valid tetrahedralization of the volume.
constexpr double kInsertionsPerNode = 2.0;
constexpr double kInsertionsFloor = 10000.0;

// Mesh.RandomFactor3D: Gmsh perturbs the points by this factor times the
// model's size while it tetrahedralizes. With its default, 1e-12, boundary
// recovery failed ("Could not recover boundary mesh: error 2") on our meshes of
// pump_carter, mambo_s34 and as1_tu_203 at --relative-size 0.05; the first two
// have no crossing triangles, and TetGen 1.6 recovers pump_carter's (tetgen
// -pY). Presumably the perturbation has to clear the recovery's own tolerances
// on our many exactly coplanar and cocircular points (planes, cylinders). No
// one factor suits every mesh: 1e-8 meshed all three, but after session 16's
// trim test fix pump_carter failed at 1e-8 and 5e-8 and block.stp at 2e-8,
// while 1e-7 meshed every closed model of cad_inputs. Hence a ladder, tried in
// turn. It starts at 1e-7, not at 1e-8: block.stp's volume at 0.05 took 376 s
// at 1e-8 against 305 s at 1e-7 (session 17, another job on the other core),
// and pump_carter fails at 1e-8. The larger factors are for meshes where 1e-7
// fails; Gmsh perturbs only its own copy of the points, and the surface nodes
// come back unmoved (compared on pump_carter at 1e-8).
constexpr double kRandomFactors[] = {1e-7, 1e-6, 1e-5};

constexpr const char* kRandomFactorOption = "Mesh.RandomFactor3D";

std::string scientific(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string describe(const VolumeTry& t) {
  return std::string(kRandomFactorOption) + " " + scientific(t.factor) +
         (t.optimize ? "" : " without Mesh.Optimize");
}

}  // namespace

std::vector<double> defaultVolumeRandomFactors() {
  return {std::begin(kRandomFactors), std::end(kRandomFactors)};
}

// One try of the ladder: a factor, and whether Gmsh's optimizer runs after the
// tetrahedralization. The optimizer itself can fail on a valid one: block.stp at
// --relative-size 0.05 after session 19's curve node slides gave "A deleted
// triangle is a neighbor of a non deleted triangle" in Mesh.Optimize at 1e-7,
// while 1e-6 and 1e-5 failed boundary recovery (as 1e-6 did before the slides);
// at 1e-7 without the optimizer it meshed (299,517 tetrahedra). So when every
// factor fails, the first is tried once more without the optimizer.
std::vector<VolumeTry> volumeLadder(std::vector<double> factors, const GmshNumbers& gmshNumbers) {
  bool fallback = factors.empty();
  if (factors.empty()) factors = defaultVolumeRandomFactors();
  for (const auto& [name, value] : gmshNumbers)
    if (name == kRandomFactorOption) {
      factors = {value};
      fallback = false;
    }
  std::vector<VolumeTry> tries;
  for (const double f : factors) tries.push_back({f, true});
  if (fallback) tries.push_back({factors.front(), false});
  return tries;
}

VolumeRun meshVolumesAndWrite(const std::string& input, const std::vector<int>& volumes,
                              long surfaceNodes, std::vector<double> factors,
                              const GmshNumbers& gmshNumbers, const PlaneEditor& edit,
                              const std::function<void()>& write) {
  const std::vector<VolumeTry> tries = volumeLadder(std::move(factors), gmshNumbers);
  std::vector<double> indices(tries.size());
  for (std::size_t i = 0; i < tries.size(); ++i) indices[i] = static_cast<double>(i);

  const ChildAttempts tried = firstSucceedingChild(indices, [&](double index) {
    const VolumeTry& t = tries[static_cast<std::size_t>(index)];
    gmsh::option::setNumber(
        "Mesh.MaxIterDelaunay3D",
        kInsertionsPerNode * static_cast<double>(surfaceNodes) + kInsertionsFloor);
    gmsh::option::setNumber(kRandomFactorOption, t.factor);
    if (!t.optimize) gmsh::option::setNumber("Mesh.Optimize", 0);
    applyGmshNumbers(gmshNumbers);
    gmshCall("Gmsh", [] { gmsh::model::mesh::generate(3); });
    const TetrahedraCount tetrahedra = countAndMendFlatTetrahedra(volumes, edit);
    const auto start = std::chrono::steady_clock::now();
    try {
      write();
    } catch (const std::exception& e) {
      throw FinalAttemptFailure(e.what());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream result;
    result << tetrahedra.total << ' ' << tetrahedra.flat << ' ' << tetrahedra.mended << ' '
           << seconds;
    result.precision(17);  // positions bit for bit: the parent finds its edges by them
    for (const PlaneEdit& e : tetrahedra.edits)
      result << ' ' << e.surface << ' ' << e.collapse << ' ' << e.a.x() << ' ' << e.a.y() << ' '
             << e.a.z() << ' ' << e.b.x() << ' ' << e.b.y() << ' ' << e.b.z();
    return result.str();
  });

  if (!tried.succeeded) {
    std::string reasons;
    for (const ChildAttempts::Failure& f : tried.failed)
      reasons += (reasons.empty() ? "" : "; ") +
                 describe(tries[static_cast<std::size_t>(f.value)]) + ": " + firstLine(f.reason);
    throw std::runtime_error("'" + input + "': volume meshing failed (" + reasons + ")");
  }
  VolumeRun run;
  std::istringstream result(tried.result);
  result >> run.tetrahedra >> run.flatTetrahedra >> run.mendedTetrahedra >> run.writeSeconds;
  PlaneEdit e;
  while (result >> e.surface >> e.collapse >> e.a.x() >> e.a.y() >> e.a.z() >> e.b.x() >> e.b.y() >>
         e.b.z())
    run.edits.push_back(e);
  const VolumeTry& used = tries[static_cast<std::size_t>(tried.value)];
  run.randomFactor = used.factor;
  run.optimized = used.optimize;
  run.attempts = static_cast<int>(tried.failed.size()) + 1;
  run.how = describe(used) + ", try " + std::to_string(run.attempts);
  return run;
}

}  // namespace remesh6d
