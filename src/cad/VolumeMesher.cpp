#include "cad/VolumeMesher.hpp"

#include <gmsh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "cad/CadLoader.hpp"
#include "cad/ChildAttempts.hpp"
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

struct TetrahedraCount {
  long total = 0, flat = 0;
};

// Every volume has tetrahedra: Gmsh can print its error and return without
// throwing, and a volume left empty is a failure too. Counts the flat ones,
// which Gmsh's optimizer leaves where boundary recovery put them between
// coplanar surface nodes (docs/cad_models.md, *Session 17*).
TetrahedraCount countTetrahedra(const std::vector<int>& volumes) {
  std::vector<std::size_t> nodeTags;
  std::vector<double> xyz, parametric;
  gmsh::model::mesh::getNodes(nodeTags, xyz, parametric, -1, -1, true, false);
  std::unordered_map<std::size_t, std::size_t> index;
  index.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i) index.emplace(nodeTags[i], i);
  const auto at = [&](std::size_t tag) {
    const std::size_t i = index.at(tag);
    return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  };

  TetrahedraCount count;
  for (const int volume : volumes) {
    // Fresh arrays each time: Gmsh 4.8.4 takes a filled one for a preallocation.
    std::vector<std::size_t> tets, tetNodes;
    gmsh::model::mesh::getElementsByType(4, tets, tetNodes, volume);
    if (tets.empty()) {
      std::string last;
      gmsh::logger::getLastError(last);
      throw std::runtime_error("no tetrahedra in volume " + std::to_string(volume) +
                               (last.empty() ? "" : " (" + firstLine(last) + ")"));
    }
    count.total += static_cast<long>(tets.size());
    for (std::size_t k = 0; k + 3 < tetNodes.size(); k += 4) {
      if (isFlatTetrahedron(at(tetNodes[k]), at(tetNodes[k + 1]), at(tetNodes[k + 2]),
                            at(tetNodes[k + 3])))
        ++count.flat;
    }
  }
  return count;
}

}  // namespace

bool isFlatTetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Below this times its longest edge cubed (0.118 for the regular tetrahedron),
  // a volume is rounding.
  constexpr double kFlatVolume = 1e-12;
  const double longest = std::max({(b - a).norm(), (c - a).norm(), (d - a).norm(), (c - b).norm(),
                                   (d - b).norm(), (d - c).norm()});
  return std::abs((b - a).cross(c - a).dot(d - a)) / 6.0 <=
         kFlatVolume * longest * longest * longest;
}

std::vector<double> defaultVolumeRandomFactors() {
  return {std::begin(kRandomFactors), std::end(kRandomFactors)};
}

VolumeRun meshVolumesAndWrite(const std::string& input, const std::vector<int>& volumes,
                              long surfaceNodes, std::vector<double> factors,
                              const GmshNumbers& gmshNumbers, const std::function<void()>& write) {
  if (factors.empty()) factors = defaultVolumeRandomFactors();
  for (const auto& [name, value] : gmshNumbers)
    if (name == kRandomFactorOption) factors = {value};

  const ChildAttempts tried = firstSucceedingChild(factors, [&](double factor) {
    gmsh::option::setNumber(
        "Mesh.MaxIterDelaunay3D",
        kInsertionsPerNode * static_cast<double>(surfaceNodes) + kInsertionsFloor);
    gmsh::option::setNumber(kRandomFactorOption, factor);
    applyGmshNumbers(gmshNumbers);
    gmshCall("Gmsh", [] { gmsh::model::mesh::generate(3); });
    const TetrahedraCount tetrahedra = countTetrahedra(volumes);
    const auto start = std::chrono::steady_clock::now();
    try {
      write();
    } catch (const std::exception& e) {
      throw FinalAttemptFailure(e.what());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::to_string(tetrahedra.total) + " " + std::to_string(tetrahedra.flat) + " " +
           std::to_string(seconds);
  });

  if (!tried.succeeded) {
    std::string reasons;
    for (const ChildAttempts::Failure& f : tried.failed)
      reasons += (reasons.empty() ? "" : "; ") + std::string(kRandomFactorOption) + " " +
                 scientific(f.value) + ": " + firstLine(f.reason);
    throw std::runtime_error("'" + input + "': volume meshing failed (" + reasons + ")");
  }
  VolumeRun run;
  std::sscanf(tried.result.c_str(), "%ld %ld %lf", &run.tetrahedra, &run.flatTetrahedra,
              &run.writeSeconds);
  run.randomFactor = tried.value;
  run.attempts = static_cast<int>(tried.failed.size()) + 1;
  run.how = std::string(kRandomFactorOption) + " " + scientific(run.randomFactor) + ", try " +
            std::to_string(run.attempts);
  return run;
}

}  // namespace remesh6d
