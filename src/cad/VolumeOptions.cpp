#include "cad/VolumeOptions.hpp"

#include <gmsh.h>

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
// pump_carter, mambo_s34 and as1_tu_203 at --relative-size 0.05. The first two
// have no crossing triangles, and TetGen 1.6 recovers pump_carter's (tetgen
// -pY). 1e-10 and 7e-10 still failed on pump_carter; 1e-8 meshed all
// three. Presumably the perturbation has to clear the recovery's own
// tolerances on our many exactly coplanar and cocircular points (planes,
// cylinders); at 1e-8 of the size it moves no point visibly, and the surface
// nodes come back unmoved (compared on pump_carter). After session 16's trim
// test fix pump_carter failed again at 1e-8 and 5e-8, and block.stp at 2e-8;
// 1e-7 meshed every closed model of cad_inputs at 0.05 (block.stp in 205 s
// instead of 53). Gmsh cannot try again in the same process: a failed
// generate(3) leaves its mesh lock set, and the next one returns at once.
constexpr double kRandomFactor = 1e-7;

}  // namespace

void setVolumeMeshingOptions(long surfaceNodes) {
  gmsh::option::setNumber(
      "Mesh.MaxIterDelaunay3D",
      kInsertionsPerNode * static_cast<double>(surfaceNodes) + kInsertionsFloor);
  gmsh::option::setNumber("Mesh.RandomFactor3D", kRandomFactor);
}

}  // namespace remesh6d
