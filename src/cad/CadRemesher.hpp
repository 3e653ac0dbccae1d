// The CAD pipeline: load -> Gmsh's initial mesh -> extract -> curve stage ->
// patch stage (parallel, deterministic) -> stitch back on the model's own
// entities -> [tetrahedra, in a child process that then writes] -> write (.msh
// with the "min 6D angle" view).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cad/BadTriangles.hpp"
#include "cad/CadLoader.hpp"
#include "cad/CornerRepairCounts.hpp"
#include "geometry/Vec.hpp"
#include "remesh/RemeshOptions.hpp"
#include "remesh/RemeshStats.hpp"
#include "report/MeshQuality.hpp"

namespace remesh6d {

struct CadRemeshOptions {
  // L, s, theta_min, I, J, K, ... `remesh.scale` is replaced by the model's h
  // (mean bounding-box dimension of the whole model, Section 4.1).
  RemeshOptions remesh;
  // When remesh.targetLength <= 0: L = relativeSize * diagonal, else L from
  // targetTriangles and the 6D area of the initial mesh. One of the three is needed.
  double relativeSize = 0.0;
  long targetTriangles = 0;
  HealingOptions healing;
  double initialSize = 0.0;                        // Gmsh's initial mesh size; <= 0: diagonal / 20
  double initialTurnDeg = kDefaultInitialTurnDeg;  // its cap per surface (CadLoader.hpp)
  int threads = 0;                                 // 0: std::thread::hardware_concurrency()
  bool volume = false;  // tetrahedra in every volume after the write-back (VolumeMesher)
  // Mesh.RandomFactor3D tried in turn for the volume; empty: VolumeMesher's ladder.
  std::vector<double> volumeRandomFactors;
  int verbosity = 0;  // of Gmsh (see GmshSession)
  // "-setnumber Name value": applied after our own Gmsh options, so they win.
  std::vector<std::pair<std::string, double>> gmshNumbers;
  // Called with one line per stage ("curves: 48 curves, 612 nodes, 0.01 s").
  std::function<void(const std::string&)> progress;
};

struct CadPatchSummary {
  int tag = 0;
  QualitySummary quality;  // triangles, smallest / mean 6D angle, inverted faces, lengths
  bool qualityReached = true;
  double goodFraction = 1.0;  // triangles not forced with smallest 6D angle >= theta_min / 2
  BadTriangles bad;           // the others, by where they are
  RemeshStats stats;
  long curveNodesKept = 0;  // old chain nodes conformChain could not remove
};

struct CadRemeshSummary {
  BoundingBox box;
  RemeshOptions used;  // with L and h filled in
  int points = 0, curves = 0, surfaces = 0, volumes = 0;
  long initialTriangles = 0;
  long triangles = 0, nodes = 0, tetrahedra = 0;
  long flatTetrahedra = 0;          // of zero volume, left in the output (VolumeMesher.hpp)
  long mendedTetrahedra = 0;        // flat ones removed by a flip of the plane edge under them
  double volumeRandomFactor = 0.0;  // the Mesh.RandomFactor3D that meshed (--volume)
  bool volumeOptimized = true;      // false: Gmsh's optimizer was left out (VolumeMesher.cpp)
  int volumeAttempts = 0;           // the tries it took (VolumeMesher.hpp)
  double minAngleDeg = 0.0, meanMinAngleDeg = 0.0;
  std::vector<CadPatchSummary> patches;  // in surface tag order
  std::vector<int> degraded;             // tags of patches below the quality asked
  RemeshStats stats;
  CornerRepairCounts cornerRepair;
  CornerRepairCounts cornerWidening;  // widenNarrowCorners: `splits` are nodes taken off
  CornerRepairCounts strandSplits;    // splitStrandedNeedles
  CurveSlideCounts curveSlides;       // slideCurveNodes
  int threads = 1;
  double loadSeconds = 0, initialMeshSeconds = 0, extractSeconds = 0, curveSeconds = 0,
         patchSeconds = 0, stitchSeconds = 0, volumeSeconds = 0, writeSeconds = 0, totalSeconds = 0;
};

// Runs the whole pipeline from `input` to `output` (format by extension; .msh is
// MSH 4.1 with the view). Uses the live GmshSession or its own. Throws
// std::invalid_argument for bad options and std::runtime_error (one line, naming
// the file) for bad input or a failed stage; no output file is left then.
CadRemeshSummary remeshCadFile(const std::string& input, const std::string& output,
                               const CadRemeshOptions& options);

}  // namespace remesh6d
