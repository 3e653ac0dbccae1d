// --volume: Gmsh's 3D mesher on our surface mesh, tried in a child process per
// Mesh.RandomFactor3D of a short ladder (ChildAttempts.hpp says why a child),
// the child that succeeds writing the output.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cad/FlatTetrahedra.hpp"

namespace remesh6d {

struct VolumeRun {
  long tetrahedra = 0;
  long flatTetrahedra = 0;       // of zero volume, to rounding, left in the output
  long mendedTetrahedra = 0;     // flat ones removed by edits of a plane (FlatTetrahedra.hpp)
  std::vector<PlaneEdit> edits;  // the surface edits that removed them
  double randomFactor = 0.0;     // the Mesh.RandomFactor3D that meshed
  bool optimized = true;         // false: meshed by the last try, without Gmsh's optimizer
  int attempts = 0;              // children started, the successful one included
  double writeSeconds = 0.0;     // of the output, inside the successful child
  std::string how;               // "Mesh.RandomFactor3D 1e-07, try 1", for the progress line
};

// The Mesh.RandomFactor3D tried in turn when none is given (VolumeMesher.cpp says why).
std::vector<double> defaultVolumeRandomFactors();

// One try: a Mesh.RandomFactor3D, and whether Gmsh's optimizer runs after the
// tetrahedralization.
struct VolumeTry {
  double factor = 0.0;
  bool optimize = true;
};

// The tries in turn: `factors` as given; none given, the default ladder and then
// its first factor once more without the optimizer (VolumeMesher.cpp says why);
// a Mesh.RandomFactor3D among the user's `gmshNumbers`, that one alone.
std::vector<VolumeTry> volumeLadder(std::vector<double> factors,
                                    const std::vector<std::pair<std::string, double>>& gmshNumbers);

// Meshes every volume of `volumes` with tetrahedra and then calls `write` (in the
// same child), trying `factors` in turn (empty: the default ladder, and then its
// first factor once more without Mesh.Optimize, whose own failures end some tries).
// `surfaceNodes` sizes Gmsh's Delaunay budget; `gmshNumbers` are the user's
// -setnumber values, applied after ours (a Mesh.RandomFactor3D among them
// replaces the ladder). `edit` mends the flat tetrahedra on planes in the child
// (FlatTetrahedra.hpp); the parent makes `edits` in its own mesh. Throws std::runtime_error
// naming `input` when no factor meshes every volume, with the reason of each try.
VolumeRun meshVolumesAndWrite(const std::string& input, const std::vector<int>& volumes,
                              long surfaceNodes, std::vector<double> factors,
                              const std::vector<std::pair<std::string, double>>& gmshNumbers,
                              const PlaneEditor& edit, const std::function<void()>& write);

}  // namespace remesh6d
